// Hand-made run files for the store tests: valid run files (the store validates what it reads
// back like a file), but not a real GA run (the replay tests use a real one).
import { defaultTask } from '../src/core/task.ts';
import { defaultCmaEsConfig, defaultIslandConfig } from '../src/core/search/config.ts';
import { genomeLength } from '../src/core/control/encodings.ts';
import {
  encodeGenome,
  RUN_VERSION,
  type BestGenome,
  type GenerationRecord,
  type RunFile,
} from '../src/core/runfile/index.ts';

/** A short episode keeps the verbatim best genomes small. */
const TASK = { ...defaultTask(), episodeSeconds: 0.25 };
const GENOME = encodeGenome(new Float32Array(genomeLength(TASK)).fill(0.5));

export function sampleGeneration(index: number, salt = 0): GenerationRecord {
  const fitness = [0.1, 0.25, 0.5, 0.125].map((f) => f + index / 100 + salt / 1000);
  return {
    index,
    fitness,
    terms: { reach: fitness.slice() },
    stateHash: fitness.map(
      (_, i) => `${index.toString(16).padStart(8, '0')}${(i + salt).toString(16).padStart(8, '0')}`,
    ),
    elite: [index > 0, false, false, false],
    stats: {
      best: Math.max(...fitness),
      mean: 0.24375,
      median: 0.1875,
      min: Math.min(...fitness),
      std: 0.15,
      bestIndex: 2,
      bestTerms: { reach: Math.max(...fitness) },
    },
    genomeHash: `feedbeef${index.toString(16).padStart(8, '0')}`,
    evaluated: index > 0 ? 3 : 4,
    reused: index > 0 ? 1 : 0,
  };
}

/** The best genome of sampleGeneration(generation, salt). */
export function sampleBest(generation: number, salt = 0): BestGenome[] {
  return [{ generation, candidate: 2, fitness: sampleGeneration(generation, salt).fitness[2], genome: GENOME }];
}

export function sampleRun(o: { seed: number; generations: number; createdAt?: string }): RunFile {
  const generations = Array.from({ length: o.generations }, (_, i) => sampleGeneration(i));
  return {
    format: 'ragdoll-ga-run',
    version: RUN_VERSION,
    app: { name: 'ragdoll-ga', version: '0.1.0' },
    engine: '@dimforge/rapier3d-deterministic-compat@0.21.0',
    createdAt: o.createdAt ?? '2025-06-01T12:00:00.000Z',
    config: {
      task: TASK,
      ga: {
        strategy: 'ga',
        cmaes: defaultCmaEsConfig(),
        islands: defaultIslandConfig(),
        population: 4,
        generations: 10,
        elitism: 1,
        selection: { kind: 'tournament', tournamentSize: 2 },
        crossover: { kind: 'one-point', rate: 0.9 },
        mutation: { kind: 'gaussian', rate: 0.05, sigma: 0.1 },
        stop: { targetFitness: null, stagnation: null },
      },
    },
    seed: o.seed,
    status: o.generations >= 10 ? 'complete' : 'running',
    stopReason: null,
    generations,
    best: o.generations > 0 ? sampleBest(o.generations - 1) : [],
  };
}
