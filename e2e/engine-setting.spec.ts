// The page's "Physics engine" setting (src/app/model/engine-choice.ts): a default Evolve runs on
// the default build; another build chosen in the page (Rapier's deterministic one) evolves a
// small run whose stored file names that build's engine id, replays bit for bit in the page and
// in the CLI (Node), plays live from the replay and from the live view (a reset builds the next
// world in the same play worker), and resumes on its own build whatever the setting says. Waits follow the page's hook and test ids, never the clock.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { DEFAULT_ENGINE_PACKAGE, ENGINE_BUILDS } from '../src/sim/engines.ts';
import { readGolden } from '../tests/fixtures/golden-cases.ts';
import { startRun, tempDir, waitIdle, watchConsole } from './helpers.ts';
import { cli, replayCandidate, runRows } from './runs-helpers.ts';

const OTHER = ENGINE_BUILDS.find((b) => b.package !== DEFAULT_ENGINE_PACKAGE)!.package;
/** The engine ids the builds report (the golden vectors record them, and Node checks those). */
const OTHER_ID = readGolden(OTHER).engine;
const DEFAULT_ID = readGolden(DEFAULT_ENGINE_PACKAGE).engine;
/** A Rapier build's chunk: what a worker fetches to start the default engine. */
const RAPIER_CHUNK = /\/assets\/rapier-[^/]*\.js$/;
const P = 'window.__ragdollPlay';

/** Every URL the page and its workers request. */
function watchRequests(page: Page): string[] {
  const urls: string[] = [];
  page.on('request', (r) => urls.push(r.url()));
  return urls;
}

function engineSelect(page: Page) {
  return page.getByLabel('Physics engine', { exact: true });
}

/** Play mode is running a session that has simulated more than `seconds` (the page's play hook). */
async function playRunning(page: Page, seconds: number): Promise<void> {
  await page.waitForFunction(`${P}?.open && ${P}.running && ${P}.time > ${seconds}`, undefined, {
    timeout: 90_000,
    polling: 100,
  });
  await expect(page.getByTestId('play-error')).toBeHidden();
}

/** Reset (a fresh world in the same worker), then leave play mode. */
async function resetAndLeave(page: Page): Promise<void> {
  const before = (await page.evaluate(`${P}.resets`)) as number;
  await page.getByTestId('play-reset').click();
  await page.waitForFunction(`${P}.resets === ${before + 1} && ${P}.running && ${P}.step > 30`, undefined, {
    timeout: 90_000,
    polling: 100,
  });
  await expect(page.getByTestId('play-error')).toBeHidden();
  await page.getByTestId('play-leave').click();
  await page.waitForFunction(`!${P}.open`, undefined, { polling: 100 });
}

test('the setting lists every build, the default first; a default Evolve runs on the default', async ({ page }) => {
  test.setTimeout(180_000);
  const errors = watchConsole(page);
  const urls = watchRequests(page);
  await page.goto('./');
  const select = engineSelect(page);
  await expect(select).toHaveValue(DEFAULT_ENGINE_PACKAGE);
  const options = await select
    .locator('option')
    .evaluateAll((os) => os.map((o) => ({ value: (o as HTMLOptionElement).value, text: o.textContent })));
  expect(options.map((o) => o.value)).toEqual(ENGINE_BUILDS.map((b) => b.package));
  expect(options.find((o) => o.value === OTHER)!.text).toContain('opt-in');

  await startRun(page, {
    population: 4,
    elitism: 1,
    generations: 1,
    episodeSeconds: 1,
    seed: 2,
    workers: 2,
    speed: 'Max',
  });
  await waitIdle(page);
  expect(await page.evaluate(() => window.__ragdoll!.run!.engine)).toBe(DEFAULT_ID);
  // The workers fetched a Rapier chunk (loaded on demand, not with the page).
  expect(urls.filter((u) => RAPIER_CHUNK.test(u)).length).toBeGreaterThan(0);
  expect(errors).toEqual([]);
});

test('another build chosen in the page: evolve, stop, the stored run names it, replays bit for bit, plays live, resumes on it', async ({
  page,
}) => {
  test.setTimeout(420_000);
  const dir = tempDir('engine-setting');
  const errors = watchConsole(page);
  await page.goto('./');
  await engineSelect(page).selectOption(OTHER);
  // More generations than the test waits for (the walk preset stops early only at fitness 1, out of
  // reach of 1 s episodes): the run is still going when Stop is pressed, however fast it went.
  const GENERATIONS = 200;
  await startRun(page, {
    population: 4,
    elitism: 1,
    generations: GENERATIONS,
    episodeSeconds: 1,
    seed: 3,
    workers: 2,
    speed: 'Max',
  });
  await page.waitForFunction(() => (window.__ragdoll?.records.length ?? 0) >= 2, undefined, {
    timeout: 180_000,
    polling: 100,
  });
  await page.getByRole('button', { name: 'Stop', exact: true }).click();
  await waitIdle(page);
  const run = await page.evaluate(() => ({
    engine: window.__ragdoll!.run!.engine,
    status: window.__ragdoll!.run!.status,
    generations: window.__ragdoll!.run!.generations.length,
  }));
  expect(run.engine).toBe(OTHER_ID);
  expect(run.status).toBe('stopped');
  expect(run.generations).toBeGreaterThanOrEqual(2);
  expect(run.generations).toBeLessThan(GENERATIONS);

  // The stored run (the library's export is the stored file) names the chosen build, and Node replays it to its bits.
  const row = runRows(page).first();
  await expect(row.getByTestId('run-generations')).toHaveText(String(run.generations));
  const download = page.waitForEvent('download');
  await row.getByRole('button', { name: 'Export' }).click();
  const file = join(dir, 'other-run.json');
  await (await download).saveAs(file);
  const stored = JSON.parse(readFileSync(file, 'utf8'));
  expect(stored.engine).toBe(OTHER_ID);
  expect(stored.generations).toHaveLength(run.generations);
  const r = cli(['--replay', file, '--generation', '1', '--candidate', '0']);
  expect(r.stdout + r.stderr).toContain('match: bit-for-bit');
  expect(r.code).toBe(0);

  // The run's details say which build made it.
  await row.getByRole('button', { name: 'Open' }).click();
  await expect(page.getByTestId('run-detail')).toContainText(`, ${OTHER_ID}`);

  // The page's replay re-simulates on the run's own build: reproduced.
  const verdict = await replayCandidate(page, 1, 0);
  expect(verdict.badge).toContain('reproduced bit-for-bit');
  expect(verdict.replayed).toBe(verdict.recorded);

  // Play mode from the replay, on the run's engine, with a reset (the next world in the same worker).
  await expect(page.getByTestId('play-toggle')).toBeEnabled();
  await page.getByTestId('play-toggle').click();
  await playRunning(page, 1);
  await resetAndLeave(page);
  await expect(page.getByTestId('replay-view')).toBeVisible();
  await page.locator('.replay-close').click();
  await expect(page.getByTestId('replay-view')).toBeHidden();

  // Play mode from the live view: the stopped run's shown candidate.
  const live = page.getByTestId('live-play-toggle');
  await expect(live).toBeEnabled();
  await live.click();
  await playRunning(page, 1);
  await resetAndLeave(page);

  // Resume with the setting back on the default: the run goes on on its own build (the workers' build must
  // be the run's, or prepareResume refuses), and the form shows it.
  await engineSelect(page).selectOption(DEFAULT_ENGINE_PACKAGE);
  await row.getByRole('button', { name: 'Resume' }).click();
  await page.waitForFunction(
    (n) => window.__ragdoll?.state === 'running' && (window.__ragdoll.records.length ?? 0) >= n,
    run.generations + 1,
    { timeout: 180_000, polling: 100 },
  );
  await expect(engineSelect(page)).toHaveValue(OTHER);
  await page.getByRole('button', { name: 'Stop', exact: true }).click();
  await waitIdle(page);
  const resumed = await page.evaluate(() => ({
    engine: window.__ragdoll!.run!.engine,
    status: window.__ragdoll!.run!.status,
    generations: window.__ragdoll!.run!.generations.length,
  }));
  expect(resumed.engine).toBe(OTHER_ID);
  expect(resumed.status).toBe('stopped');
  expect(resumed.generations).toBeGreaterThan(run.generations);
  await expect(row.getByTestId('run-generations')).toHaveText(String(resumed.generations));
  expect(errors).toEqual([]);
});
