/**
 * Size budget of the format (default headless run <= 2 MB; 100 x 100 <= 10 MB), with
 * synthetic records shaped exactly like the strategy's (no physics needed to measure bytes).
 */
import { describe, expect, it } from 'vitest';
import { resolveRunConfig, type RunConfig } from '../src/core/search/config.ts';
import { generationStats } from '../src/core/search/stats.ts';
import type { GenerationRecord } from '../src/core/search/types.ts';
import { genomeLength } from '../src/core/control/encodings.ts';
import { Hasher } from '../src/core/util/hash.ts';
import { Rng } from '../src/core/util/rng.ts';
import { encodeGenome, newRunFile, parseRunFile, serializeRunFile, type RunFile } from '../src/core/runfile/runfile.ts';

const MB = 1024 * 1024;

function syntheticRun(config: RunConfig): RunFile {
  const run = newRunFile(config, 123456789, {
    engine: '@dimforge/rapier3d-deterministic-compat@0.21.0',
    createdAt: '2024-05-01T12:00:00.000Z',
  });
  const { population: P, generations: G, elitism: E } = config.ga;
  const rng = Rng.from(1, 'size');
  const steps = Math.round(config.task.episodeSeconds * config.task.stepHz);
  for (let g = 0; g < G; g++) {
    // Full-precision float64 values: the worst case for JSON length.
    const fitness = Array.from({ length: P }, () => rng.float() * rng.float());
    const terms: Record<string, number[]> = {};
    for (const t of config.task.fitness.terms) terms[t.term] = fitness.map((f) => f * 0.999999);
    const rec: GenerationRecord = {
      index: g,
      fitness,
      terms,
      stateHash: fitness.map((f) => new Hasher().f32bits(f).hex()),
      elite: fitness.map((_, i) => g > 0 && i < E),
      stats: generationStats(fitness, (i) => ({ reach: terms.reach?.[i] ?? 0 })),
      genomeHash: new Hasher().word(g).hex(),
      evaluated: g > 0 ? P - E : P,
      reused: g > 0 ? E : 0,
      steps: fitness.map(() => steps),
      flags: fitness.map((_, i) => (i % 17 === 0 ? 2 : 0)),
    };
    run.generations.push(rec);
  }
  const len = genomeLength(config.task);
  run.best = [0, 1, 2].map((c) => {
    const genome = new Float32Array(len);
    for (let i = 0; i < len; i++) genome[i] = rng.range(-1, 1);
    return {
      generation: G - 1,
      candidate: c,
      fitness: run.generations[G - 1].fitness[c],
      genome: encodeGenome(genome),
    };
  });
  run.status = 'complete';
  run.stopReason = 'generations';
  return run;
}

describe('run file size budget', () => {
  it('100 candidates x 100 generations, default 10 s torque episodes: <= 10 MB, and it reads back', () => {
    const config = resolveRunConfig({
      task: { encoding: { name: 'torque' }, episodeSeconds: 10 },
      ga: { population: 100, generations: 100, islands: { count: 1 } },
    });
    expect(config.task.episodeSeconds).toBe(10);
    expect(config.task.encoding.name).toBe('torque');
    const text = serializeRunFile(syntheticRun(config));
    expect(text.length).toBeLessThanOrEqual(10 * MB);
    expect(parseRunFile(text).generations.length).toBe(100);
  });

  it('the default headless run (defaults, reach task): <= 2 MB', () => {
    const text = serializeRunFile(syntheticRun(resolveRunConfig()));
    expect(text.length).toBeLessThanOrEqual(2 * MB);
  });

  it('a three-term walking task at 100 x 100 stays within 10 MB too', () => {
    const config = resolveRunConfig({
      task: {
        preset: 'walk-thesis',
        fitness: {
          terms: [
            { term: 'thesisWalk', weight: 1 },
            { term: 'headHeight', weight: 1 },
            { term: 'reach', weight: 1, mode: 'mean' },
          ],
        },
      },
      ga: { population: 100, generations: 100 },
    });
    expect(serializeRunFile(syntheticRun(config)).length).toBeLessThanOrEqual(10 * MB);
  });
});
