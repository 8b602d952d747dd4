/**
 * The search settings as the strategies read them: a run's config (task + `ga` block) and the
 * parts of the `ga` block each strategy owns. Types only and the defaults older run files read as,
 * below the strategies' entries (registry.ts) and the module that composes their schemas
 * (config.ts), so that a strategy reads its settings without importing either.
 */
import type { TaskConfig } from '../task.ts';
import type { CrossoverSettings } from './ga/crossover.ts';
import type { MutationSettings } from './ga/mutation.ts';
import type { SelectionSettings } from './ga/selection.ts';

export interface IslandConfig {
  /** Number of islands K (1: one population). population is shared out evenly: a multiple of K. */
  count: number;
  /** Migrate after every this many generations (int >= 1). */
  migrateEvery: number;
  /** Candidates each island sends to the next one of the ring per migration (1 <= n < population / K). */
  migrants: number;
}

export interface CmaEsConfig {
  /** Initial step size σ0: the standard deviation of generation 0's genes around the mean 0 (genes live in [-1, 1]). */
  sigma: number;
  /** full: an n×n covariance (n = genome length); diagonal: sep-CMA-ES, one variance per gene; auto: full up to FULL_COVARIANCE_MAX_DIM genes. */
  covariance: 'auto' | 'full' | 'diagonal';
}

/** The island model (ga/islands.ts); run files written before it existed read as one island. */
export function defaultIslandConfig(): IslandConfig {
  return { count: 1, migrateEvery: 5, migrants: 1 };
}

/** CMA-ES settings; run files written before they existed read as these defaults. */
export function defaultCmaEsConfig(): CmaEsConfig {
  return { sigma: 0.3, covariance: 'auto' };
}

/**
 * The search settings: what a run file stores under its `ga` key (the name predates CMA-ES; run
 * files keep it, so the stored shape never changed), for whichever strategy the run uses.
 * `strategy` names an entry of STRATEGIES (registry.ts); population, generations and stop apply
 * to every strategy, the rest to the strategy that owns it only (every run file stores them all).
 */
export interface SearchConfig {
  /** ga: the genetic algorithm (selection, crossover, mutation, elitism); cma-es: CMA-ES (the `cmaes` settings). */
  strategy: string;
  cmaes: CmaEsConfig;
  /** Candidates per generation (int >= 2). */
  population: number;
  /** Maximum number of generations (int >= 1); the run stops after this many. */
  generations: number;
  /** The best x candidates are copied unchanged into the first x slots of the next generation (0 <= x < population). */
  elitism: number;
  selection: SelectionSettings;
  crossover: CrossoverSettings;
  mutation: MutationSettings;
  stop: {
    /** Stop as soon as a generation's best fitness is >= this (null: never). */
    targetFitness: number | null;
    /** Stop after this many generations without an improvement of the best fitness (null: never). */
    stagnation: number | null;
  };
  /** The island model (GA only): elitism, selection and tournament size then apply within each island. */
  islands: IslandConfig;
  /**
   * An initial population drawn around this genome (base64) with this spread (CMA-ES: its mean
   * starts at the genome, its step size at the spread, in place of cmaes.sigma); absent: random
   * (CMA-ES: the all-zero genome).
   */
  init?: { genome: string; spread: number };
}

/**
 * The same settings under the name the code used before CMA-ES joined the GA in this block;
 * new code names them SearchConfig (they are not GA settings alone).
 */
export type GaConfig = SearchConfig;

export interface RunConfig {
  task: TaskConfig;
  /** The search settings (SearchConfig), under the run file's historical key. */
  ga: SearchConfig;
}

/** A problem a strategy finds with the `ga` block that chose it: the path in the block and one line. */
export interface SettingsIssue {
  readonly path: readonly (string | number)[];
  readonly message: string;
}
