/**
 * A run's seed: what the CLI's --seed, a config file's "seed", the page's Seed field and a run
 * file's "seed" all accept (one schema, one message).
 */
import { z } from 'zod';
import { ConfigError, toIssues } from './validate.ts';

export const MAX_SEED = 0xffffffff;
const RULE = `must be a whole number from 0 to ${MAX_SEED}`;

export const SeedSchema = z.number().int(RULE).min(0, RULE).max(MAX_SEED, RULE);

/** The seed, or a ConfigError at `path` ("seed" by default). */
export function parseSeed(x: unknown, path = 'seed'): number {
  const r = SeedSchema.safeParse(x);
  if (!r.success) throw new ConfigError(toIssues(r.error.issues.slice(0, 1), path));
  return r.data;
}
