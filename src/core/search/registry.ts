/**
 * The search strategies, by the name `config.ga.strategy` holds: each one entry that owns
 * everything about itself, `{ name, description, schema, defaults, validate, create, elites }`
 * (ga/entry.ts, cma-es/entry.ts). The `ga` block's schema, its defaults and the strategy names
 * (search/config.ts), the CLI's help and the page's controls derive from them; adding a strategy
 * is a folder with its entry and a line here (tests/strategies.test.ts runs the shared contract
 * over every entry).
 */
import type { z } from 'zod';
import { cmaEsEntry } from './cma-es/entry.ts';
import { gaEntry } from './ga/entry.ts';
import type { SearchStrategy } from './search.ts';
import type { GaConfig, RunConfig, SettingsIssue } from './settings.ts';

export interface StrategyEntry {
  readonly name: string;
  /** One line for --help and the page's controls. */
  readonly description: string;
  /** Its own fields of the `ga` block (every run file stores every entry's: the others ignore them). */
  readonly schema: z.ZodObject;
  /** Those fields' defaults. */
  defaults(): Readonly<Record<string, unknown>>;
  /** Its checks on a `ga` block that chose it (paths in the block). */
  validate(ga: GaConfig): readonly SettingsIssue[];
  create(config: RunConfig, seed: number): SearchStrategy;
  /** Candidates per generation (after generation 0) copied from the previous one with a known result. */
  elites(config: RunConfig): number;
}

export const STRATEGIES = { ga: gaEntry, 'cma-es': cmaEsEntry } satisfies Record<string, StrategyEntry>;
export type StrategyName = keyof typeof STRATEGIES;
export const STRATEGY_NAMES = Object.keys(STRATEGIES) as [StrategyName, ...StrategyName[]];

/** The entry of a strategy name; a name no entry has is an error that lists the known ones. */
export function getStrategy(name: string): StrategyEntry {
  if (!Object.hasOwn(STRATEGIES, name))
    throw new Error(`unknown strategy "${name}" (known: ${STRATEGY_NAMES.join(', ')})`);
  return STRATEGIES[name as StrategyName];
}

/** Whether a strategy has a setting of the `ga` block as its own (the page shows it only then). */
export function strategyOwns(name: string, field: string): boolean {
  return Object.hasOwn(STRATEGIES, name) && Object.hasOwn(STRATEGIES[name as StrategyName].schema.shape, field);
}
