// Cross-engine determinism for every engine build the project creates or replays runs with:
// the golden cases of genome seed 1 (every encoding x preset and every example, from
// tests/fixtures/golden-cases.ts; seed 2 only doubles the time), evaluated in the page's own Web Workers
// in Chromium (Playwright) and Firefox ESR (puppeteer-core, as firefox-replay.spec.ts), must give
// exactly the committed vectors in tests/golden/<build>.json, which Node reproduces in
// tests/golden.test.ts: same state hash, same fitness bits, same step count. Every build runs
// on 2 workers (the cases split between two WASM instances); the default build also on 1, where
// one instance builds and frees every case's world in turn (where state left behind by one world
// would show). The other builds' 1-worker passes are left out for CI's time: measured at load
// 4-7, a pass of one build took 9-19 s a browser.
import { existsSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { FIREFOX, launchFirefox } from './firefox-helpers.ts';
import { DEFAULT_ENGINE_PACKAGE, ENGINE_BUILDS } from '../src/sim/engines.ts';
import { CASES, caseGenome, caseLabel, caseTask, readGolden } from '../tests/fixtures/golden-cases.ts';
import type { TaskConfig } from '../src/core/task.ts';

const PICKED = CASES.map((c, i) => ({ c, i })).filter(({ c }) => 'genomeSeed' in c && c.genomeSeed === 1);
const ITEMS: Array<{ task: TaskConfig; genome: number[] }> = PICKED.map(({ c }) => {
  const task = caseTask(c);
  return { task, genome: Array.from(caseGenome(c, task)) };
});

/** Every build on 2 workers; the default build also on 1. */
const PASSES = ENGINE_BUILDS.flatMap((b) =>
  (b.package === DEFAULT_ENGINE_PACKAGE ? [2, 1] : [2]).map((workers) => ({ pkg: b.package, workers })),
);

type Evaluate = (
  items: typeof ITEMS,
  engine: string,
  workers: number,
) => Promise<{ engines: string[]; results: Array<{ stateHash: string; fitness: number; steps: number }> }>;

// Runs in the page (serialised as source: it may use only its argument and the page's globals).
const inPage = ([items, engine, workers]: readonly [typeof ITEMS, string, number]) =>
  window.__ragdoll!.evaluateInWorkers(items, { workers, engine }).then((r) => ({
    engines: r.engines,
    results: r.results.map((x) => ({ stateHash: x.stateHash, fitness: x.fitness, steps: x.steps })),
  }));

async function checkBuilds(evaluate: Evaluate): Promise<void> {
  for (const { pkg, workers } of PASSES) {
    const golden = readGolden(pkg);
    const t0 = Date.now();
    const got = await evaluate(ITEMS, pkg, workers);
    // Wall time of each pass, for the spec's cost in CI (reported, never asserted).
    console.log(
      `${test.info().title.split(':')[0]}: ${pkg} on ${workers} worker${workers === 1 ? '' : 's'}, ${((Date.now() - t0) / 1000).toFixed(1)} s`,
    );
    expect(got.engines, `${pkg} on ${workers} workers`).toEqual(new Array(workers).fill(golden.engine));
    // Fitness compared as exact bits (toBe on numbers is Object.is).
    const vectors = PICKED.map(({ i }) => golden.vectors[i]);
    const label = `${pkg} on ${workers} workers`;
    const want = vectors.map((v) => `${caseLabel(v)}: ${v.stateHash} ${v.fitness} ${v.steps}`);
    const have = got.results.map((r, k) => `${caseLabel(PICKED[k].c)}: ${r.stateHash} ${r.fitness} ${r.steps}`);
    expect(have, label).toEqual(want);
    got.results.forEach((r, k) => expect(r.fitness, `${label}: ${have[k]}`).toBe(vectors[k].fitness));
  }
}

async function openPage(page: Page): Promise<void> {
  await page.goto('./');
  await page.waitForFunction(() => window.__ragdoll !== undefined);
}

test('Chromium: the page workers reproduce the golden vectors of every engine build', async ({ page }) => {
  test.setTimeout(240_000);
  await openPage(page);
  await checkBuilds((items, engine, workers) => page.evaluate(inPage, [items, engine, workers] as const));
});

test('Firefox: the page workers reproduce the golden vectors of every engine build', async ({ baseURL }) => {
  test.skip(!existsSync(FIREFOX), `Firefox not found at ${FIREFOX} (install firefox-esr, or set FIREFOX_PATH)`);
  test.setTimeout(300_000);
  const browser = await launchFirefox();
  try {
    const page = await browser.newPage();
    await page.goto(baseURL!, { waitUntil: 'load' });
    await page.waitForFunction(() => window.__ragdoll !== undefined);
    test.info().annotations.push({ type: 'firefox', description: await browser.version() });
    await checkBuilds((items, engine, workers) => page.evaluate(inPage, [items, engine, workers] as const));
  } finally {
    await browser.close();
  }
});
