// A second browser engine: the same candidate of a headless run, re-simulated in Node (CLI),
// in Chromium (Playwright) and in Firefox ESR (puppeteer-core over WebDriver BiDi; Playwright
// cannot drive a stock Firefox), must give the same fitness and trajectory hash, bit for bit.
import { existsSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import puppeteer, { type Page as PPage } from 'puppeteer-core';
import { tempDir } from './helpers.ts';
import { cli, headlessRun, importFile, replayCandidate } from './runs-helpers.ts';

const FIREFOX = process.env.FIREFOX_PATH || '/usr/bin/firefox-esr';
const G = 1, C = 2;

interface Verdict { state: string; badge: string; recorded: string; replayed: string; hash: string }

async function firefoxReplay(baseURL: string, fileName: string, text: string): Promise<Verdict & { version: string }> {
  const browser = await puppeteer.launch({ browser: 'firefox', executablePath: FIREFOX, headless: true, protocol: 'webDriverBiDi' });
  try {
    const version = await browser.version();
    const page: PPage = await browser.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(baseURL, { waitUntil: 'load' });
    await page.waitForSelector('[data-testid="import-run"]');
    // The file input, fed the way a file picker does (a File in input.files, then "change").
    await page.evaluate((name, body) => {
      const input = document.querySelector<HTMLInputElement>('[data-testid="import-run"]')!;
      const dt = new DataTransfer();
      dt.items.add(new File([body], name, { type: 'application/json' }));
      input.files = dt.files;
      input.dispatchEvent(new Event('change', { bubbles: true }));
    }, fileName, text);
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="run-row"]').length === 1, { timeout: 60_000 });
    await page.evaluate(() => {
      const b = Array.from(document.querySelectorAll<HTMLButtonElement>('[data-testid="run-row"] button')).find((x) => x.textContent === 'Replay');
      b!.click();
    });
    await page.waitForSelector('[data-testid="replay-candidate"] option');
    await page.select('[data-testid="replay-generation"]', String(G));
    await page.select('[data-testid="replay-candidate"]', String(C));
    await page.waitForFunction(() => {
      const s = document.querySelector<HTMLElement>('[data-testid="replay-badge"]')?.dataset.state;
      const c = document.querySelector<HTMLSelectElement>('[data-testid="replay-candidate"]')?.value;
      return c === '2' && (s === 'reproduced' || s === 'diverged' || s === 'error');
    }, { timeout: 120_000, polling: 200 });
    const v = await page.evaluate(() => {
      const t = (id: string) => document.querySelector(`[data-testid="${id}"]`)?.textContent ?? '';
      return { state: document.querySelector<HTMLElement>('[data-testid="replay-badge"]')!.dataset.state ?? '', badge: t('replay-badge'), recorded: t('recorded-fitness'), replayed: t('replayed-fitness'), hash: t('replayed-hash') };
    });
    if (errors.length) throw new Error(`Firefox page errors: ${errors.join('; ')}`);
    return { ...v, version };
  } finally {
    await browser.close();
  }
}

// Each strategy: the browsers rebuild generation G from the log with their own JS engine, so a
// GA operator or a CMA-ES update that rounded differently would fail the genome-hash check there.
for (const strategy of ['ga', 'cma-es']) test(`${strategy}: Firefox, Chromium and Node replay the same candidate to the same bits`, async ({ page, baseURL }) => {
  test.skip(!existsSync(FIREFOX), `Firefox not found at ${FIREFOX} (install firefox-esr, or set FIREFOX_PATH)`);
  test.setTimeout(300_000);
  const { file, text, run } = headlessRun(tempDir(`firefox-${strategy}`), 'engines', ['--strategy', strategy]);
  const recorded = (run.generations[G].fitness[C] as number).toPrecision(17);

  // Node: the CLI re-simulates from the file.
  const r = cli(['--replay', file, '--generation', String(G), '--candidate', String(C)]);
  expect(r.code, r.stdout + r.stderr).toBe(0);
  const m = /recomputed: fitness (\S+) stateHash (\S+)/.exec(r.stdout);
  expect(m).not.toBeNull();
  const node = { fitness: Number(m![1]).toPrecision(17), hash: m![2] };

  // Chromium.
  await page.goto('./');
  await importFile(page, file);
  const chromium = await replayCandidate(page, G, C);
  const chromiumHash = (await page.getByTestId('replayed-hash').textContent()) ?? '';

  // Firefox.
  const firefox = await firefoxReplay(baseURL!, 'engines.json', text);
  expect(run.config.ga.strategy).toBe(strategy);
  test.info().annotations.push({ type: 'firefox', description: `${firefox.version}: ${firefox.badge} (${firefox.replayed})` });

  expect(node.fitness).toBe(recorded);
  expect(chromium.replayed).toBe(recorded);
  expect(firefox.state).toBe('reproduced');
  expect(firefox.badge).toContain('reproduced bit-for-bit');
  expect(firefox.recorded).toBe(recorded);
  expect(firefox.replayed).toBe(recorded);
  expect(firefox.replayed).toBe(chromium.replayed);
  expect(firefox.hash).toBe(node.hash);
  expect(chromiumHash).toBe(node.hash);
});
