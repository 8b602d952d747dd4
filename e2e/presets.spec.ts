// Choosing a task preset fills the form with what `npm run headless -- --task <preset>` runs
// (resolveRunConfig, the CLI's own resolution), and "Reset to preset" puts it back after an edit.
// Then every preset's page run equals its headless run, generation by generation: the same
// config, genomes (hashes), trajectories and fitness of every candidate, best and mean bit for
// bit, on a small budget (islands and scenarios included).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { PRESET_NAMES } from '../src/core/task.ts';
import { setField, startRun, tempDir, waitIdle, watchConsole } from './helpers.ts';
import { cli } from './runs-helpers.ts';

test('every task preset sets the task and GA fields to its headless run; Reset to preset restores them', async ({
  page,
}) => {
  await page.goto('./');
  const field = (label: string) => page.getByLabel(label, { exact: true });
  for (const preset of PRESET_NAMES) {
    const c = resolveRunConfig({ task: { preset } });
    await field('Task').selectOption(preset);
    await expect(field('Population'), preset).toHaveValue(String(c.ga.population));
    await expect(field('Generations'), preset).toHaveValue(String(c.ga.generations));
    await expect(field('Episode (s)'), preset).toHaveValue(String(c.task.episodeSeconds));
    await expect(field('Strategy'), preset).toHaveValue(c.ga.strategy);
    if (c.ga.strategy === 'ga') await expect(field('Elitism'), preset).toHaveValue(String(c.ga.elitism));
  }
  const last = PRESET_NAMES[PRESET_NAMES.length - 1];
  const c = resolveRunConfig({ task: { preset: last } });
  await field('Population').fill('7');
  await field('Population').blur();
  await page.getByRole('button', { name: 'Reset to preset' }).click();
  await expect(field('Population')).toHaveValue(String(c.ga.population));
});

/**
 * The small budget of a preset's comparison: 2 generations of 8 (where the preset has islands,
 * two bred candidates per island beside its elites, and a migration after every generation),
 * 2 s episodes (a scenario's own length stays), seed 4. Everything else is the preset's own:
 * terms, encoding, scenarios, start genome, operators.
 *
 * The page shows the preset's elitism and island count in their fields and keeps them when the
 * population is edited, while `--population N` alone lets the CLI fit them to N (at most a
 * quarter of an island as elites, at least 8 per island): the CLI is given them explicitly, as
 * the page's fields hold them, so both run the experiment the page shows.
 */
function budget(preset: string): {
  population: number;
  generations: number;
  episodeSeconds: number;
  seed: number;
  elitism: number;
  islands: number;
  migrateEvery: number | null;
} {
  const { islands, elitism } = resolveRunConfig({ task: { preset } }).ga;
  const population = islands.count > 1 ? islands.count * (elitism + 2) : 8;
  return {
    population,
    generations: 2,
    episodeSeconds: 2,
    seed: 4,
    elitism,
    islands: islands.count,
    migrateEvery: islands.count > 1 ? 1 : null,
  };
}

interface Gen {
  index: number;
  fitness: number[];
  stateHash: string[];
  genomeHash: string;
  stats: { best: number; mean: number; min: number; bestIndex: number };
}

function headless(preset: string): { config: unknown; seed: number; generations: Gen[] } {
  const b = budget(preset);
  const out = join(tempDir(`preset-${preset}`), 'run.json');
  const ga =
    resolveRunConfig({ task: { preset } }).ga.strategy === 'ga'
      ? ['--elitism', String(b.elitism), '--islands', String(b.islands)]
      : [];
  const r = cli([
    '--task',
    preset,
    '--population',
    String(b.population),
    '--generations',
    String(b.generations),
    '--episode-seconds',
    String(b.episodeSeconds),
    ...ga,
    ...(b.migrateEvery === null ? [] : ['--migrate-every', String(b.migrateEvery)]),
    '--seed',
    String(b.seed),
    '--workers',
    '2',
    '--out',
    out,
    '--quiet',
  ]);
  if (r.code !== 0)
    throw new Error(`npm run headless -- --task ${preset} failed (${r.code}):\n${r.stdout}\n${r.stderr}`);
  return JSON.parse(readFileSync(out, 'utf8'));
}

async function pageRun(page: Page, preset: string): Promise<{ config: unknown; generations: Gen[] }> {
  const b = budget(preset);
  await page.getByLabel('Task', { exact: true }).selectOption(preset);
  if (b.migrateEvery !== null) await setField(page, 'Migrate every', String(b.migrateEvery));
  // Not drawn: the workers get the CPU (the results do not depend on it).
  await page.getByTestId('hide-view').check();
  await startRun(page, {
    population: b.population,
    generations: b.generations,
    episodeSeconds: b.episodeSeconds,
    seed: b.seed,
    workers: 2,
    speed: 'Max',
  });
  await waitIdle(page, 300_000);
  return page.evaluate(() => {
    const run = window.__ragdoll!.run!;
    return {
      config: run.config,
      generations: run.generations.map((g) => ({
        index: g.index,
        fitness: g.fitness,
        stateHash: g.stateHash,
        genomeHash: g.genomeHash,
        stats: { best: g.stats.best, mean: g.stats.mean, min: g.stats.min, bestIndex: g.stats.bestIndex },
      })),
    };
  });
}

for (const preset of PRESET_NAMES) {
  test(`${preset}: the page's run equals npm run headless -- --task ${preset}, generation by generation`, async ({
    page,
  }) => {
    test.setTimeout(420_000);
    const reference = headless(preset);
    const b = budget(preset);
    expect(reference.generations, 'the CLI ran the whole budget').toHaveLength(b.generations);
    const errors = watchConsole(page);
    await page.goto('./');
    const got = await pageRun(page, preset);
    expect(got.config, 'the page and the CLI must run the same experiment').toEqual(reference.config);
    expect(got.generations).toHaveLength(reference.generations.length);
    got.generations.forEach((g, i) => {
      const want = reference.generations[i];
      const at = `${preset}, generation ${i}`;
      expect(g.genomeHash, `${at}: genomes`).toBe(want.genomeHash);
      // toEqual and toBe compare numbers with Object.is: every float64 identical.
      expect(g.stats.best, `${at}: best`).toBe(want.stats.best);
      expect(g.stats.mean, `${at}: mean`).toBe(want.stats.mean);
      expect(g.stats.bestIndex, `${at}: best candidate`).toBe(want.stats.bestIndex);
      expect(g.fitness, `${at}: every candidate's fitness`).toEqual(want.fitness);
      expect(g.stateHash, `${at}: trajectories`).toEqual(want.stateHash);
    });
    // A run measured this browser's speed: the form now says how long a run takes here.
    await expect(page.getByTestId('run-estimate')).toContainText('Estimated duration: about');
    expect(errors).toEqual([]);
  });
}
