/**
 * `npx tsx bench/page.ts [walker|rate] [--runs N]`: the page's first-minute figures in headless
 * Chromium (software WebGL), on the production build served by `vite preview`, as a user gets it.
 * - walker: "Watch a walker" on a fresh page (a new browser context each time: empty IndexedDB),
 *   and again after Evolve, 20 s, Stop: ms from the click to the first walker frame drawn and to
 *   the bit-for-bit verdict on screen. Median of N (default 5). Targets: <= 1000 ms and <= 8000 ms.
 * - rate: evaluations per second of the default run at Max with the 3D view on (adaptive frame
 *   rate) and hidden (the page's "hide the 3D view" toggle), 40 s each. Target: on >= 70 % of hidden.
 * Timestamps are taken in the page (performance.now() at the click, at the first frame, at the
 * badge change), so polling from here adds nothing to them.
 */
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { createServer } from 'node:net';
import { loadavg } from 'node:os';
import { chromium, type Browser, type Page } from '@playwright/test';
import { median } from './stats.ts';

const ROOT = new URL('..', import.meta.url).pathname;
const CHROMIUM = process.env.CHROMIUM_PATH || '/usr/bin/chromium';
const ARGS = ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'];

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const s = createServer().listen(0, '127.0.0.1', () => {
      const a = s.address();
      s.close(() => (typeof a === 'object' && a ? resolve(a.port) : reject(new Error('no free port'))));
    });
  });
}

async function serve(): Promise<{ url: string; proc: ChildProcess }> {
  if (!process.argv.includes('--no-build')) {
    const b = spawnSync('npx', ['vite', 'build', '--logLevel', 'error'], { cwd: ROOT, encoding: 'utf8' });
    if (b.status !== 0) throw new Error(`vite build failed: ${b.stderr || b.stdout}`);
  }
  const port = await freePort();
  const proc = spawn('npx', ['vite', 'preview', '--port', String(port), '--strictPort', '--host', '127.0.0.1'], { cwd: ROOT, stdio: 'ignore', detached: true });
  const url = `http://127.0.0.1:${port}/`;
  for (let i = 0; i < 100; i++) {
    try { if ((await fetch(url)).ok) return { url, proc }; } catch { /* not up yet */ }
    await new Promise((r) => setTimeout(r, 200));
  }
  process.kill(-proc.pid!);
  throw new Error(`vite preview did not answer at ${url}`);
}

/** Clicks "Watch a walker" and returns ms to the first walker frame and to the verdict (page clock). */
async function watch(page: Page): Promise<{ frameMs: number; verdictMs: number; badge: string }> {
  await page.evaluate(() => {
    const w = window as unknown as { __t: Record<string, number> };
    w.__t = {};
    document.getElementById('watch-walker')!.addEventListener('click', () => { w.__t.click = performance.now(); }, { capture: true, once: true });
    new MutationObserver(() => {
      const b = document.querySelector<HTMLElement>('[data-testid="replay-badge"]');
      if (b && /reproduced|diverged|error/.test(b.dataset.state ?? '') && !w.__t.verdict) w.__t.verdict = performance.now();
    }).observe(document.body, { subtree: true, attributes: true, attributeFilter: ['data-state'], childList: true });
  });
  await page.getByTestId('watch-walker').click();
  await page.waitForFunction(() => (window as unknown as { __t: Record<string, number> }).__t.verdict, null, { timeout: 120_000, polling: 200 });
  await page.waitForFunction(() => document.querySelector<HTMLElement>('.replay-canvas')?.dataset.poseFrameAt, null, { timeout: 120_000, polling: 200 });
  const t: Record<string, number> = await page.evaluate(() => ({ ...(window as unknown as { __t: Record<string, number> }).__t, frame: Number(document.querySelector<HTMLElement>('.replay-canvas')!.dataset.poseFrameAt) }));
  const badge = (await page.getByTestId('replay-badge').textContent()) ?? '';
  return { frameMs: t.frame - t.click, verdictMs: t.verdict - t.click, badge };
}

async function fresh(browser: Browser, url: string): Promise<Page> {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const page = await ctx.newPage();
  await page.goto(url);
  await page.getByRole('button', { name: 'Evolve', exact: true }).waitFor();
  return page;
}

async function walkerRows(browser: Browser, url: string, runs: number): Promise<void> {
  for (const afterEvolve of [false, true]) {
    const rows: Array<{ frameMs: number; verdictMs: number; badge: string }> = [];
    for (let i = 0; i < runs; i++) {
      const page = await fresh(browser, url);
      if (afterEvolve) {
        await page.getByRole('button', { name: 'Evolve', exact: true }).click();
        await page.waitForTimeout(20_000);
        await page.getByRole('button', { name: 'Stop', exact: true }).click();
      }
      rows.push(await watch(page));
      await page.context().close();
    }
    const f = rows.map((r) => Math.round(r.frameMs)), v = rows.map((r) => Math.round(r.verdictMs));
    console.log(`${afterEvolve ? 'after Evolve, 20 s, Stop' : 'fresh page'}: first frame ${f.join(', ')} ms (median ${median(f)}); verdict ${v.join(', ')} ms (median ${median(v)}); ${rows.map((r) => r.badge.includes('reproduced') ? 'reproduced' : r.badge).join(', ')}`);
  }
}

async function rateRows(browser: Browser, url: string): Promise<void> {
  for (const hidden of [false, true]) {
    const page = await fresh(browser, url);
    await page.getByLabel('Max', { exact: true }).check();
    if (hidden) await page.getByTestId('hide-view').check();
    await page.getByRole('button', { name: 'Evolve', exact: true }).click();
    await page.waitForFunction(() => window.__ragdoll?.state === 'running');
    await page.waitForTimeout(5_000);
    const n0 = await page.evaluate(() => (window.__ragdoll as unknown as { evaluations: number }).evaluations);
    const t0 = Date.now();
    await page.waitForTimeout(40_000);
    const n1 = await page.evaluate(() => (window.__ragdoll as unknown as { evaluations: number }).evaluations);
    const fps = await page.evaluate(() => window.__ragdoll!.fps);
    console.log(`view ${hidden ? 'hidden' : 'on (adaptive)'}: ${((n1 - n0) / ((Date.now() - t0) / 1000)).toFixed(2)} evaluations/s, ${fps.toFixed(1)} fps at the end`);
    await page.context().close();
  }
}

const what = process.argv[2] ?? 'walker';
const runsAt = process.argv.indexOf('--runs');
const runs = runsAt > 0 ? Number(process.argv[runsAt + 1]) : 5;
const { url, proc } = await serve();
const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
try {
  console.log(`load average before: ${loadavg().map((x) => x.toFixed(2)).join(' ')}`);
  if (what === 'walker') await walkerRows(browser, url, runs);
  else if (what === 'rate') await rateRows(browser, url);
  else throw new Error(`unknown section "${what}" (walker, rate)`);
  console.log(`load average after: ${loadavg().map((x) => x.toFixed(2)).join(' ')}`);
} finally {
  await browser.close();
  process.kill(-proc.pid!);
}
