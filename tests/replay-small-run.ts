// A real run for the replay and import tests: the GA driver with the real Rapier evaluate(),
// tiny population, 1 s episodes.
import { resolveRunConfig } from '../src/core/search/config.ts';
import { runEvolution } from '../src/core/search/driver.ts';
import { newRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { evaluate, type EvalRecording } from '../src/sim/evaluate.ts';
import { loadEngine } from '../src/sim/engines.ts';
import type { ReplaySimulator } from '../src/core/runfile/replay.ts';

export async function smallRun(
  opts: { seed?: number; generations?: number; population?: number; engine?: string } = {},
): Promise<RunFile> {
  const engine = await loadEngine(opts.engine);
  const config = resolveRunConfig({
    task: { preset: 'reach', episodeSeconds: 1, encoding: { name: 'torque' } },
    ga: { population: opts.population ?? 4, generations: opts.generations ?? 3, elitism: 1 },
  });
  const run = newRunFile(config, opts.seed ?? 11, { engine: engine.id, createdAt: '2025-06-01T12:00:00.000Z' });
  return runEvolution({
    run,
    evaluate: async (task, genomes) => genomes.map((g) => evaluate(g, task, engine)),
  });
}

/** Simulates on this thread, like the page does without a worker pool. */
export const inProcess: ReplaySimulator<EvalRecording> = {
  async evaluateRecorded(task, genome, engine) {
    return evaluate(genome, task, await loadEngine(engine), { record: true });
  },
};
