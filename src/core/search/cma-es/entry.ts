/**
 * CMA-ES's entry in STRATEGIES (search/registry.ts): its settings (`cmaes`), their defaults, its
 * checks (the GA's population-shaping settings do not apply) and how to make it.
 */
import { z } from 'zod';
import { finite } from '../../validate.ts';
import type { SearchStrategy } from '../search.ts';
import { defaultCmaEsConfig, type GaConfig, type RunConfig, type SettingsIssue } from '../settings.ts';
import { CmaEsStrategy } from './strategy.ts';

export const CMA_COVARIANCE_KINDS = ['auto', 'full', 'diagonal'] as const;

const schema = z
  .object({
    // A default, not required: run files from before CMA-ES existed are GA runs.
    cmaes: z
      .object({
        sigma: finite().gt(0).max(2),
        covariance: z.enum(CMA_COVARIANCE_KINDS),
      })
      .strict()
      .default(defaultCmaEsConfig),
  })
  .strict();

function validate(ga: GaConfig): SettingsIssue[] {
  const out: SettingsIssue[] = [];
  // With an initial genome the spread is CMA-ES's first step size, which must be above 0.
  if (ga.init && !(ga.init.spread > 0))
    out.push({
      path: ['init', 'spread'],
      message: `with ${ga.strategy} the spread is the initial step size around the genome: it must be above 0 (got ${ga.init.spread})`,
    });
  if (ga.islands.count > 1)
    out.push({
      path: ['islands', 'count'],
      message: `the island model runs the GA; ${ga.strategy} keeps one population (use 1)`,
    });
  return out;
}

export const cmaEsEntry = {
  name: 'cma-es',
  description:
    'CMA-ES: a gaussian around a mean whose step size and covariance adapt to the ranking; no elites, the GA-only settings are unused',
  schema,
  defaults: (): Pick<GaConfig, 'cmaes'> => ({ cmaes: defaultCmaEsConfig() }),
  validate,
  create: (config: RunConfig, seed: number): SearchStrategy => new CmaEsStrategy(config, seed),
  elites: () => 0,
} as const;
