/**
 * The search strategies, by the name `config.ga.strategy` holds. Adding one: its name in
 * STRATEGY_NAMES (search/config.ts), an entry here; tests/strategies.test.ts runs the shared
 * contract over every entry.
 */
import { CmaEsStrategy } from './cma-es/strategy.ts';
import { parseRunConfig, type RunConfig, type StrategyName } from './config.ts';
import { IslandStrategy, islandPopulation } from './ga/islands.ts';
import { Strategy as GaStrategy } from './ga/strategy.ts';
import type { GenerationRecord } from './types.ts';
import { replayRecords, type SearchStrategy } from './search.ts';

export interface StrategyEntry {
  name: StrategyName;
  /** One line for --help and the page's controls. */
  description: string;
  create(config: RunConfig, seed: number): SearchStrategy;
  /** Candidates per generation (after generation 0) copied from the previous one with a known result. */
  elites(config: RunConfig): number;
}

export const STRATEGIES: Readonly<Record<StrategyName, StrategyEntry>> = {
  ga: {
    name: 'ga',
    description: 'genetic algorithm: selection, crossover, mutation, elitism',
    create: (config, seed) => (config.ga.islands.count > 1 ? new IslandStrategy(config, seed) : new GaStrategy(config, seed)),
    // Per island: the first slots of every island are its elites (islands.ts).
    elites: (config) => Math.min(config.ga.elitism, islandPopulation(config)),
  },
  'cma-es': {
    name: 'cma-es',
    description: 'CMA-ES: a gaussian around a mean whose step size and covariance adapt to the ranking; no elites, the GA-only settings are unused',
    create: (config, seed) => new CmaEsStrategy(config, seed),
    elites: () => 0,
  },
};

function entry(config: RunConfig): StrategyEntry {
  return STRATEGIES[config.ga.strategy];
}

/** A new strategy for a run config (validated first: configs from older stored runs get their defaults). */
export function createStrategy(config: RunConfig, seed: number): SearchStrategy {
  const c = parseRunConfig(config);
  return entry(c).create(c, seed);
}

/** The strategy after `records`, rebuilt from their fitness values and hash-checked (GenerationMismatchError). */
export function resumeStrategy(config: RunConfig, seed: number, records: readonly GenerationRecord[]): SearchStrategy {
  return replayRecords(createStrategy(config, seed), records);
}

/** How many candidates of every generation after the first are elites (not re-simulated), over all islands. */
export function eliteCount(config: RunConfig): number {
  const c = parseRunConfig(config);
  return entry(c).elites(c) * c.ga.islands.count;
}

