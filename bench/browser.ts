/**
 * `npm run bench browser`: evaluations per second through the page's own worker pool in headless
 * Chromium (Playwright) and Firefox ESR (puppeteer-core over WebDriver BiDi), next to the Node
 * pool on the same genomes, for 1 and N workers; per worker as a ratio to Node's. Builds the page
 * with Vite and serves dist/ with `vite preview`, as the e2e tests do. The task is the page's
 * reach task with the torque encoding (5 s episodes). The page is opened with ?fps=10, the frame
 * cap it applies at Max speed on a software renderer, so its idle view costs what it costs while
 * evolving at Max. Target: Chromium >= 0.9x Node per worker. A second Chromium row opens the page
 * at 1 fps: the difference is what the page's own view costs the workers. BENCH_BROWSERS=Chromium
 * (a comma list of row names) runs only those rows.
 */
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { existsSync } from 'node:fs';
import { createServer } from 'node:net';
import { availableParallelism, loadavg } from 'node:os';
import { chromium } from '@playwright/test';
import puppeteer from 'puppeteer-core';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import { median } from './stats.ts';

const ROOT = new URL('..', import.meta.url).pathname;
const CHROMIUM = process.env.CHROMIUM_PATH || '/usr/bin/chromium';
const FIREFOX = process.env.FIREFOX_PATH || '/usr/bin/firefox-esr';
const PASSES = 3;

type Items = Array<{ task: TaskConfig; genome: number[] }>;
/** Evaluations per second for 1 and N workers (median pass). */
interface Row { one: number; many: number; version?: string }

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const s = createServer().listen(0, '127.0.0.1', () => {
      const a = s.address();
      s.close(() => (typeof a === 'object' && a ? resolve(a.port) : reject(new Error('no free port'))));
    });
  });
}

async function serve(): Promise<{ url: string; proc: ChildProcess }> {
  const b = spawnSync('npx', ['vite', 'build', '--logLevel', 'error'], { cwd: ROOT, encoding: 'utf8' });
  if (b.status !== 0) throw new Error(`vite build failed: ${b.stderr || b.stdout}`);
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

// Runs in the page (serialised as source: it may use only its argument and the page's globals).
const inPage = ([items, workers, passes]: readonly [Items, number, number]) =>
  window.__ragdoll!.evaluateInWorkers(items, { workers, passes }).then((r) => r.passMs);

const rate = (n: number, passMs: number[]) => n / (median(passMs.slice(1)) / 1000);

async function nodeRow(items: Items, task: TaskConfig, n: number): Promise<Row> {
  const genomes = items.map((x) => Float32Array.from(x.genome));
  const out: number[] = [];
  for (const size of [1, n]) {
    const pool = createNodePool(size);
    try {
      await pool.warmUp();
      const passMs: number[] = [];
      for (let p = 0; p < PASSES + 1; p++) {
        const t0 = performance.now();
        await pool.evaluate(task, genomes);
        passMs.push(performance.now() - t0);
      }
      out.push(rate(items.length, passMs));
    } finally {
      await pool.close();
    }
  }
  return { one: out[0], many: out[1] };
}

async function chromiumRow(url: string, items: Items, n: number, fps = 10): Promise<Row> {
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--no-first-run'] });
  try {
    const page = await browser.newPage();
    await page.goto(`${url}?fps=${fps}`);
    await page.waitForFunction(() => window.__ragdoll !== undefined);
    const one = await page.evaluate(inPage, [items, 1, PASSES + 1] as const);
    const many = await page.evaluate(inPage, [items, n, PASSES + 1] as const);
    return { one: rate(items.length, one), many: rate(items.length, many), version: `Chromium ${browser.version()}${fps !== 10 ? ` (page at ${fps} fps)` : ''}` };
  } finally {
    await browser.close();
  }
}

async function firefoxRow(url: string, items: Items, n: number): Promise<Row> {
  const browser = await puppeteer.launch({ browser: 'firefox', executablePath: FIREFOX, headless: true, protocol: 'webDriverBiDi' });
  try {
    const page = await browser.newPage();
    await page.goto(`${url}?fps=10`, { waitUntil: 'load' });
    await page.waitForFunction(() => window.__ragdoll !== undefined);
    const one = await page.evaluate(inPage, [items, 1, PASSES + 1] as const);
    const many = await page.evaluate(inPage, [items, n, PASSES + 1] as const);
    return { one: rate(items.length, one), many: rate(items.length, many), version: await browser.version() };
  } finally {
    await browser.close();
  }
}

export async function benchBrowser(genomeCount = 16): Promise<void> {
  const load = loadavg()[0];
  const n = Math.max(2, availableParallelism());
  // endOnFall off: random torque genomes fall within half a second, and episodes that short would
  // time the pool's per-call overhead rather than the physics.
  const task = resolveTask({ preset: 'reach', episodeSeconds: 5, endOnFall: false, encoding: { name: 'torque' } });
  const rng = Rng.from(1, 'bench-browser');
  const items: Items = Array.from({ length: genomeCount }, () => ({ task, genome: Array.from(randomGenome(task, rng)) }));
  const rows: Record<string, Row | { error: string }> = {};
  rows.Node = await nodeRow(items, task, n);
  const { url, proc } = await serve();
  try {
    // The second Chromium row idles the page's own view (1 frame a second): what the page's
    // rendering (software WebGL on these machines) takes from the workers on 2 cores.
    const idleChromium = (u: string, it: Items, k: number) => chromiumRow(u, it, k, 1);
    const only = process.env.BENCH_BROWSERS?.split(',');
    for (const [name, path, run] of [['Chromium', CHROMIUM, chromiumRow], ['Chromium idle view', CHROMIUM, idleChromium], ['Firefox', FIREFOX, firefoxRow]] as const) {
      if (only && !only.includes(name)) continue;
      if (!existsSync(path)) { rows[name] = { error: `not found at ${path}` }; continue; }
      try { rows[name] = await run(url, items, n); } catch (e) { rows[name] = { error: String(e instanceof Error ? e.message : e).split('\n')[0] }; }
    }
  } finally {
    process.kill(-proc.pid!);
  }
  const node = rows.Node as Row;
  console.log(`\nBrowser pool: ${genomeCount} episodes of ${task.episodeSeconds} s (${task.preset}, ${task.encoding.name}) through each environment's worker pool, median of ${PASSES} passes after one warm-up; load average before: ${load.toFixed(1)} on ${availableParallelism()} cores`);
  const table: Record<string, Record<string, string>> = {};
  for (const [name, r] of Object.entries(rows)) {
    if ('error' in r) { table[name] = { '1 worker eval/s': `n/a: ${r.error}` }; continue; }
    table[r.version ?? name] = {
      '1 worker eval/s': r.one.toFixed(2),
      [`${n} workers eval/s`]: r.many.toFixed(2),
      scaling: `${(r.many / r.one).toFixed(2)}x`,
      'per worker vs Node (1 worker)': `${(r.one / node.one).toFixed(2)}x`,
      [`per worker vs Node (${n} workers)`]: `${(r.many / node.many).toFixed(2)}x`,
    };
  }
  console.table(table);
}
