// Cross-runtime determinism: the same config and seed give, bit for bit, the same fitness of
// every candidate of every generation in the page (Web Workers in Chromium) as in the headless
// CLI (worker_threads in Node 20), both with poses recorded for the live view (8x) and without
// (Max), for each strategy.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test } from '@playwright/test';
import { pageRecords, startRun, tempDir, waitIdle, watchConsole } from './helpers.ts';
import { cli } from './runs-helpers.ts';

// The page's default task (walk: the balance controller, episodes end at a fall).
const RUN = { task: 'walk', population: 4, elitism: 1, generations: 2, episodeSeconds: 1, seed: 7 };

function headless(strategy: string): {
  config: unknown;
  seed: number;
  generations: Array<{ index: number; fitness: number[]; stateHash: string[]; genomeHash: string }>;
} {
  const out = join(tempDir('det'), 'run.json');
  // Elitism is a GA setting: the page hides it for CMA-ES, which keeps the preset's.
  const elitism = strategy === 'ga' ? ['--elitism', String(RUN.elitism)] : [];
  const r = cli([
    '--task',
    RUN.task,
    '--population',
    String(RUN.population),
    ...elitism,
    '--generations',
    String(RUN.generations),
    '--episode-seconds',
    String(RUN.episodeSeconds),
    '--seed',
    String(RUN.seed),
    '--strategy',
    strategy,
    '--workers',
    '1',
    '--out',
    out,
    '--quiet',
  ]);
  if (r.code !== 0) throw new Error(`headless CLI failed (${r.code}):\n${r.stdout}\n${r.stderr}`);
  return JSON.parse(readFileSync(out, 'utf8'));
}

// CMA-ES only at Max: what recording changes (nothing) does not depend on the strategy.
for (const [strategy, speeds] of [
  ['ga', ['8x', 'Max']],
  ['cma-es', ['Max']],
] as const)
  test(`${strategy}: browser fitness equals the headless CLI bit for bit, ${speeds.join(' and ')}`, async ({
    page,
  }) => {
    const reference = headless(strategy);
    expect(reference.generations).toHaveLength(RUN.generations);
    const errors = watchConsole(page);
    await page.goto('./');

    for (const speed of speeds) {
      await startRun(page, { ...RUN, strategy, workers: 1, speed });
      await waitIdle(page);
      const config = await page.evaluate(() => window.__ragdoll!.run!.config);
      expect(config, 'the page and the CLI must run the same config').toEqual(reference.config);
      const got = await pageRecords(page);
      expect(
        got.map((g) => g.genomeHash),
        `${speed}: genomes`,
      ).toEqual(reference.generations.map((g) => g.genomeHash));
      expect(
        got.map((g) => g.stateHash),
        `${speed}: trajectories`,
      ).toEqual(reference.generations.map((g) => g.stateHash));
      // toEqual uses Object.is on numbers: every float64 identical.
      expect(
        got.map((g) => g.fitness),
        `${speed}: fitness`,
      ).toEqual(reference.generations.map((g) => g.fitness));
    }
    expect(errors).toEqual([]);
  });
