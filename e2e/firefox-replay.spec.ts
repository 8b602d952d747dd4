// A second browser engine: the same candidate of a headless run, re-simulated in Node (CLI),
// in Chromium (Playwright) and in Firefox ESR (puppeteer-core over WebDriver BiDi; Playwright
// cannot drive a stock Firefox), must give the same fitness and trajectory hash, bit for bit.
import { existsSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { tempDir } from './helpers.ts';
import { cli, headlessRun, importFile, replayCandidate } from './runs-helpers.ts';
import { FIREFOX, firefoxReplay } from './firefox-helpers.ts';

const G = 1,
  C = 2;

// Each strategy: the browsers rebuild generation G from the log with their own JS engine, so a
// GA operator or a CMA-ES update that rounded differently would fail the genome-hash check there.
for (const strategy of ['ga', 'cma-es'])
  test(`${strategy}: Firefox, Chromium and Node replay the same candidate to the same bits`, async ({
    page,
    baseURL,
  }) => {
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
    const firefox = await firefoxReplay(baseURL!, 'engines.json', text, G, C);
    expect(run.config.ga.strategy).toBe(strategy);
    test
      .info()
      .annotations.push({ type: 'firefox', description: `${firefox.version}: ${firefox.badge} (${firefox.replayed})` });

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
