/**
 * `npm run bench browser`: evaluations per second through the page's own worker pool in headless
 * Chromium (Playwright) and Firefox ESR (puppeteer-core over WebDriver BiDi), next to the Node
 * pool on the same genomes, for 1 and N workers, per engine build (each family's first by default:
 * Rapier SIMD; BENCH_ENGINES=<build or family>,... names others); per worker as a ratio to Node's pool on the
 * same build, and each build's rate against Rapier SIMD's in the same environment. Builds the page
 * with Vite and serves dist/ with `vite preview`, as the e2e tests do. The task is the page's
 * reach task with the torque encoding (5 s episodes). The page is opened with ?fps=10, the frame
 * cap it applies at Max speed on a software renderer, so its idle view costs what it costs while
 * evolving at Max. Target: Chromium >= 0.9x Node per worker. A second Chromium row opens the page
 * at 1 fps: the difference is what the page's own view costs the workers. BENCH_BROWSERS=Chromium
 * (a comma list of row names) runs only those rows.
 */
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { availableParallelism, loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from '@playwright/test';
import puppeteer from 'puppeteer-core';
import { randomGenome } from '../src/core/control/encodings.ts';
import { ENGINE_BUILDS, chooseEngine } from '../src/sim/engines.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import { measuredCommit, shortName } from './physics.ts';
import { median } from './stats.ts';

const ROOT = new URL('..', import.meta.url).pathname;
const CHROMIUM = process.env.CHROMIUM_PATH || '/usr/bin/chromium';
const FIREFOX = process.env.FIREFOX_PATH || '/usr/bin/firefox-esr';
const PASSES = 3;

type Items = Array<{ task: TaskConfig; genome: number[] }>;
/** Evaluations per second for 1 and N workers (median pass), per engine build (package name). */
type Rates = Record<string, { one: number; many: number }>;
interface Row {
  rates: Rates;
  version?: string;
}

/** The builds timed: BENCH_ENGINES (builds or families), else the default build and every other family's first. */
function benchEngines(): string[] {
  const named = process.env.BENCH_ENGINES?.split(',').filter(Boolean);
  if (named) return [...new Set(named.map(chooseEngine))];
  const families = [...new Set(ENGINE_BUILDS.map((b) => b.family))];
  return families.map(chooseEngine);
}

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const s = createServer().listen(0, '127.0.0.1', () => {
      const a = s.address();
      s.close(() => (typeof a === 'object' && a ? resolve(a.port) : reject(new Error('no free port'))));
    });
  });
}

/**
 * Builds the page into a directory of its own and serves it: a build of dist/ by anything else
 * while the bench runs (the e2e tests build it) would replace the chunks the page loads on
 * demand under the open page.
 */
async function serve(): Promise<{ url: string; proc: ChildProcess; outDir: string }> {
  const outDir = mkdtempSync(join(tmpdir(), 'bench-browser-dist-'));
  const b = spawnSync('npx', ['vite', 'build', '--logLevel', 'error', '--outDir', outDir, '--emptyOutDir'], {
    cwd: ROOT,
    encoding: 'utf8',
  });
  if (b.status !== 0) throw new Error(`vite build failed: ${b.stderr || b.stdout}`);
  const port = await freePort();
  const proc = spawn(
    'npx',
    ['vite', 'preview', '--outDir', outDir, '--port', String(port), '--strictPort', '--host', '127.0.0.1'],
    { cwd: ROOT, stdio: 'ignore', detached: true },
  );
  const url = `http://127.0.0.1:${port}/`;
  for (let i = 0; i < 100; i++) {
    try {
      if ((await fetch(url)).ok) return { url, proc, outDir };
    } catch {
      /* not up yet */
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  process.kill(-proc.pid!);
  throw new Error(`vite preview did not answer at ${url}`);
}

// Runs in the page (serialised as source: it may use only its argument and the page's globals).
const inPage = ([items, workers, passes, engine]: readonly [Items, number, number, string]) =>
  window
    .__ragdoll!.evaluateInWorkers(items, { workers, passes, engine })
    .then((r) => ({ passMs: r.passMs, engines: r.engines }));

/** One page's rates for every build, 1 worker then n, checking the workers ran the build asked for. */
async function pageRates(
  run: (args: readonly [Items, number, number, string]) => Promise<{ passMs: number[]; engines: string[] }>,
  items: Items,
  n: number,
  engines: string[],
): Promise<Rates> {
  const rates: Rates = {};
  for (const engine of engines) {
    const got = [];
    for (const size of [1, n]) {
      const r = await run([items, size, PASSES + 1, engine] as const);
      const wrong = r.engines.find((id) => !id.startsWith(`${engine}@`));
      if (wrong) throw new Error(`the page's workers ran ${wrong}, not ${engine}`);
      got.push(rate(items.length, r.passMs));
    }
    rates[engine] = { one: got[0], many: got[1] };
  }
  return rates;
}

const rate = (n: number, passMs: number[]) => n / (median(passMs.slice(1)) / 1000);

async function nodeRow(items: Items, task: TaskConfig, n: number, engines: string[]): Promise<Row> {
  const rates: Rates = {};
  for (const engine of engines) rates[engine] = await nodeRates(items, task, n, engine);
  return { rates };
}

async function nodeRates(
  items: Items,
  task: TaskConfig,
  n: number,
  engine: string,
): Promise<{ one: number; many: number }> {
  const genomes = items.map((x) => Float32Array.from(x.genome));
  const out: number[] = [];
  for (const size of [1, n]) {
    const pool = createNodePool(size, { engine });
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

async function chromiumRow(url: string, items: Items, n: number, engines: string[], fps = 10): Promise<Row> {
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--no-first-run'],
  });
  try {
    const page = await browser.newPage();
    await page.goto(`${url}?fps=${fps}`);
    await page.waitForFunction(() => window.__ragdoll !== undefined);
    const rates = await pageRates((a) => page.evaluate(inPage, a), items, n, engines);
    return { rates, version: `Chromium ${browser.version()}${fps !== 10 ? ` (page at ${fps} fps)` : ''}` };
  } finally {
    await browser.close();
  }
}

async function firefoxRow(url: string, items: Items, n: number, engines: string[]): Promise<Row> {
  const browser = await puppeteer.launch({
    browser: 'firefox',
    executablePath: FIREFOX,
    headless: true,
    protocol: 'webDriverBiDi',
  });
  try {
    const page = await browser.newPage();
    await page.goto(`${url}?fps=10`, { waitUntil: 'load' });
    await page.waitForFunction(() => window.__ragdoll !== undefined);
    const rates = await pageRates((a) => page.evaluate(inPage, a), items, n, engines);
    return { rates, version: await browser.version() };
  } finally {
    await browser.close();
  }
}

export async function benchBrowser(genomeCount = 16): Promise<void> {
  const load = loadavg()[0];
  const commit = measuredCommit();
  const n = Math.max(2, availableParallelism());
  const engines = benchEngines();
  // endOnFall off: random torque genomes fall within half a second, and episodes that short would
  // time the pool's per-call overhead rather than the physics.
  const task = resolveTask({ preset: 'reach', episodeSeconds: 5, endOnFall: false, encoding: { name: 'torque' } });
  const rng = Rng.from(1, 'bench-browser');
  const items: Items = Array.from({ length: genomeCount }, () => ({
    task,
    genome: Array.from(randomGenome(task, rng)),
  }));
  const rows: Record<string, Row | { error: string }> = {};
  // Node's pool before and after the browsers, and the browsers compared with the mean of the
  // two: the browser rows take minutes, over which the machine's load drifts.
  const nodeBefore = await nodeRow(items, task, n, engines);
  const { url, proc, outDir } = await serve();
  try {
    // The second Chromium row idles the page's own view (1 frame a second): what the page's
    // rendering (software WebGL on these machines) takes from the workers on 2 cores.
    const idleChromium = (u: string, it: Items, k: number, e: string[]) => chromiumRow(u, it, k, e, 1);
    const only = process.env.BENCH_BROWSERS?.split(',');
    for (const [name, path, run] of [
      ['Chromium', CHROMIUM, chromiumRow],
      ['Chromium idle view', CHROMIUM, idleChromium],
      ['Firefox', FIREFOX, firefoxRow],
    ] as const) {
      if (only && !only.includes(name)) continue;
      if (!existsSync(path)) {
        rows[name] = { error: `not found at ${path}` };
        continue;
      }
      try {
        rows[name] = await run(url, items, n, engines);
      } catch (e) {
        rows[name] = { error: String(e instanceof Error ? e.message : e).split('\n')[0] };
      }
    }
  } finally {
    process.kill(-proc.pid!);
    rmSync(outDir, { recursive: true, force: true });
  }
  const nodeAfter = await nodeRow(items, task, n, engines);
  const mean = (a: number, b: number) => (a + b) / 2;
  const node: Row = {
    rates: Object.fromEntries(
      engines.map((e) => [
        e,
        {
          one: mean(nodeBefore.rates[e].one, nodeAfter.rates[e].one),
          many: mean(nodeBefore.rates[e].many, nodeAfter.rates[e].many),
        },
      ]),
    ),
    version: `Node ${process.version} (mean of before and after)`,
  };
  console.log(
    `\nBrowser pool: ${genomeCount} episodes of ${task.episodeSeconds} s (${task.preset}, ${task.encoding.name}) through each environment's worker pool, per engine build, median of ${PASSES} passes after one warm-up; commit ${commit}; load average before: ${load.toFixed(1)}, after: ${loadavg()[0].toFixed(1)} on ${availableParallelism()} cores`,
  );
  const table: Record<string, Record<string, string>> = {};
  const all: Array<[string, Row | { error: string }]> = [
    ['Node before', { ...nodeBefore, version: 'Node, before the browsers' }],
    ['Node after', { ...nodeAfter, version: 'Node, after the browsers' }],
    ['Node', node],
    ...Object.entries(rows),
  ];
  const base = engines[0];
  for (const [name, r] of all) {
    if ('error' in r) {
      table[name] = { '1 worker eval/s': `n/a: ${r.error}` };
      continue;
    }
    for (const e of engines) {
      const v = r.rates[e];
      table[`${r.version ?? name}, ${shortName(e)}`] = {
        '1 worker eval/s': v.one.toFixed(2),
        [`${n} workers eval/s`]: v.many.toFixed(2),
        scaling: `${(v.many / v.one).toFixed(2)}x`,
        'per worker vs Node (1 worker)': `${(v.one / node.rates[e].one).toFixed(2)}x`,
        [`per worker vs Node (${n} workers)`]: `${(v.many / node.rates[e].many).toFixed(2)}x`,
        [`vs ${shortName(base)} here (1 worker)`]: `${(v.one / r.rates[base].one).toFixed(2)}x`,
      };
    }
  }
  console.table(table);
  console.log(
    `  (per worker vs Node: against Node's pool on the same build, the mean of its rows before and after the browsers; the last column: the build's rate against ${shortName(base)}'s in the same environment)`,
  );
}
