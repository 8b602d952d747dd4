/**
 * Making a search strategy for a run config: the entry its `ga.strategy` names (registry.ts),
 * fed a validated config. tests/strategies.test.ts runs the shared contract over every entry.
 */
import { parseRunConfig, type RunConfig } from './config.ts';
import { getStrategy, STRATEGIES, type StrategyEntry } from './registry.ts';
import type { GenerationRecord } from './types.ts';
import { replayRecords, type SearchStrategy } from './search.ts';

export { STRATEGIES, type StrategyEntry };

/** A new strategy for a run config (validated first: configs from older stored runs get their defaults). */
export function createStrategy(config: RunConfig, seed: number): SearchStrategy {
  const c = parseRunConfig(config);
  return getStrategy(c.ga.strategy).create(c, seed);
}

/** The strategy after `records`, rebuilt from their fitness values and hash-checked (GenerationMismatchError). */
export function resumeStrategy(config: RunConfig, seed: number, records: readonly GenerationRecord[]): SearchStrategy {
  return replayRecords(createStrategy(config, seed), records);
}

/** How many candidates of every generation after the first are elites (not re-simulated), over all islands. */
export function eliteCount(config: RunConfig): number {
  const c = parseRunConfig(config);
  return getStrategy(c.ga.strategy).elites(c) * c.ga.islands.count;
}
