/**
 * The search settings and the run config (task + search). Same pattern as the task config: one
 * full `defaultSearchConfig()`, one `resolveRunConfig(overrides)` that merges and validates
 * everything, so the strategy and operators can trust their inputs without re-checking. The
 * search block is the settings every strategy shares (below) and each strategy entry's own
 * (registry.ts), the CMA-ES ones included; run files store it under the key `ga`, the name it had
 * when the GA was the only strategy (kept: no stored file changes), and the old names GaSchema,
 * GaConfig and defaultGaConfig stay as aliases of SearchSchema, SearchConfig, defaultSearchConfig.
 */
import { z } from 'zod';
import { getEncoding } from '../control/encodings.ts';
import {
  ConfigError,
  deepMerge,
  finite,
  PRESETS,
  resolveTask,
  scenarioGenomeIssues,
  TaskSchema,
  type TaskConfig,
} from '../task.ts';
import { toIssues, type ConfigIssue } from '../validate.ts';
import { getStrategy, STRATEGIES, STRATEGY_NAMES, strategyOwns, type StrategyName } from './registry.ts';
import type { SearchConfig, RunConfig } from './settings.ts';

export { CMA_COVARIANCE_KINDS } from './cma-es/entry.ts';
export { CROSSOVER_KINDS, MUTATION_KINDS, SELECTION_KINDS } from './ga/entry.ts';
export { defaultCmaEsConfig, defaultIslandConfig } from './settings.ts';
export type { CmaEsConfig, GaConfig, IslandConfig, RunConfig, SearchConfig } from './settings.ts';
export { STRATEGY_NAMES, type StrategyName };

type Entry = (typeof STRATEGIES)[StrategyName];
type Intersection<U> = (U extends unknown ? (x: U) => void : never) extends (x: infer I) => void ? I : never;
/** Every strategy entry's own fields, one shape (each entry's schema, registry.ts). */
const strategyFields = Object.assign({}, ...Object.values(STRATEGIES).map((e) => e.schema.shape)) as Intersection<
  Entry['schema']['shape']
>;

/** The search block's schema (the run file's `ga`): the shared settings and every strategy entry's own. */
export const SearchSchema = z
  .object({
    // A default, not required: run files from before CMA-ES existed are GA runs.
    strategy: z.enum(STRATEGY_NAMES).default('ga'),
    population: z.number().int().min(2).max(100_000),
    generations: z.number().int().min(1).max(1_000_000),
    stop: z
      .object({
        targetFitness: finite().nullable(),
        stagnation: z.number().int().min(1).nullable(),
      })
      .strict(),
    ...strategyFields,
  })
  .strict()
  .superRefine((ga, ctx) => {
    if (!(ga.population >= 2)) return; // reported by the population field itself
    // The chosen strategy's own checks (its entry); the others' settings are stored but unused.
    for (const issue of getStrategy(ga.strategy).validate(ga))
      ctx.addIssue({ code: 'custom', path: [...issue.path], message: issue.message });
  });

/**
 * The search's own defaults, before an encoding's or a preset's (ENCODINGS[name].ga in
 * control/encodings.ts, PRESETS[name].ga in presets.ts), with every strategy entry's: the GA's,
 * sized for the thesis's reach task on 10 s torque episodes (~0.12 s CPU each): 32 x 20
 * candidates minus 2 reused elites per generation is ~600 episodes, about a minute on 2 cores.
 */
export function defaultSearchConfig(): SearchConfig {
  const own = Object.assign({}, ...Object.values(STRATEGIES).map((e) => e.defaults())) as Omit<
    SearchConfig,
    'strategy' | 'population' | 'generations' | 'stop'
  >;
  return { strategy: 'ga', population: 32, generations: 20, stop: { targetFitness: null, stagnation: null }, ...own };
}

/** The old names (the GA was the only strategy once): the same schema and defaults. */
export const GaSchema = SearchSchema;
export const defaultGaConfig = defaultSearchConfig;

export const RunConfigSchema = z.object({ task: TaskSchema, ga: SearchSchema }).strict();

// The schema must produce exactly the interface (settings.ts; `strategy` there a plain name), a compile error otherwise.
type Same<A, B> = [A] extends [B] ? ([B] extends [A] ? true : false) : false;
const gaSchemaMatches: Same<Omit<z.infer<typeof SearchSchema>, 'strategy'>, Omit<SearchConfig, 'strategy'>> = true;
void gaSchemaMatches;

const OverridesSchema = z.object({ task: z.unknown().optional(), ga: z.unknown().optional() }).strict();

/**
 * Defaults + overrides, validated. `overrides.task` goes through resolveTask (so it may name
 * a preset); `overrides.ga` is merged onto defaultSearchConfig(). Every problem in both halves is
 * reported at once, one line per field: "ga.population: Too small: expected number to be >=2".
 */
export function resolveRunConfig(overrides: unknown = {}): RunConfig {
  const top = OverridesSchema.safeParse(overrides ?? {});
  if (!top.success) {
    const o = overrides as Record<string, unknown>;
    const unknown =
      typeof o === 'object' && !Array.isArray(o) ? Object.keys(o).filter((k) => k !== 'task' && k !== 'ga') : [];
    throw new ConfigError(
      unknown.length
        ? unknown.map((k) => ({ path: k, message: 'unknown section (a run config has "task" and "ga")' }))
        : [
            {
              path: 'run config',
              message: `expected an object with "task" and/or "ga", got ${Array.isArray(o) ? 'an array' : typeof o}`,
            },
          ],
    );
  }
  const issues: ConfigIssue[] = [];
  let task: TaskConfig | null = null;
  try {
    task = resolveTask(top.data.task ?? {}, 'task');
  } catch (e) {
    if (!(e instanceof ConfigError)) throw e;
    issues.push(...e.issues);
  }
  if (task) issues.push(...scenarioGenomeIssues(task));
  const ga = SearchSchema.safeParse(fitDefaults(deepMerge(gaDefaultsFor(task), top.data.ga), top.data.ga));
  if (!ga.success) issues.push(...toIssues(ga.error.issues, 'ga'));
  if (issues.length || !task || !ga.success) throw new ConfigError(issues);
  return { task, ga: ga.data };
}

/**
 * Defaults fitted to the run's own settings, where the caller left them out: a preset's island
 * count only for the GA, and only as many islands as leave at least MIN_ISLAND candidates each
 * (the population a multiple of it); elites the encoding's or preset's number, but at most a
 * quarter of the population (of one island). So `--population 4` or `--strategy cma-es` on a
 * preset with islands and elites stays a valid run.
 */
function fitDefaults(ga: SearchConfig, given: unknown): SearchConfig {
  const said = (k: string) => isRecord(given) && given[k] !== undefined;
  const saidIslands = isRecord(given) && isRecord(given.islands) && given.islands.count !== undefined;
  if (
    typeof ga.population !== 'number' ||
    !(ga.population >= 1) ||
    !isRecord(ga.islands) ||
    typeof ga.islands.count !== 'number'
  )
    return ga;
  let out = ga;
  if (!saidIslands && ga.islands.count > 1) {
    // Only a strategy that has islands (its entry's settings) splits its population.
    let k = strategyOwns(ga.strategy, 'islands') ? ga.islands.count : 1;
    while (k > 1 && (ga.population % k !== 0 || ga.population / k < MIN_ISLAND)) k--;
    out = { ...out, islands: { ...out.islands, count: k } };
  }
  if (!said('elitism'))
    out = { ...out, elitism: Math.min(out.elitism, Math.floor(out.population / out.islands.count / 4)) };
  // A preset's seed genome seeds the GA only: `--strategy cma-es` on it starts where CMA-ES does.
  if (out.init && out.strategy !== 'ga' && !said('init')) out = withoutInit(out);
  return out;
}

function withoutInit(ga: SearchConfig): SearchConfig {
  const { init: _, ...rest } = ga;
  return rest;
}

/** Fewest candidates per island a preset's default island count leaves. */
const MIN_ISLAND = 8;

const isRecord = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null && !Array.isArray(x);

/** defaultSearchConfig(), then the task's encoding's settings, then its preset's. */
export function gaDefaultsFor(task: TaskConfig | null): SearchConfig {
  let ga = defaultSearchConfig();
  if (!task) return ga;
  ga = deepMerge(ga, getEncoding(task.encoding.name).ga);
  if (Object.hasOwn(PRESETS, task.preset) && PRESETS[task.preset].ga) ga = deepMerge(ga, PRESETS[task.preset].ga);
  // A preset's seed genome is one of its own encoding: another encoding (`--encoding torque` on
  // the default preset) starts from random genomes, as the GA does without a preset.
  const own = Object.hasOwn(PRESETS, task.preset) ? PRESETS[task.preset].task.encoding?.name : undefined;
  if (ga.init && own !== undefined && own !== task.encoding.name) ga = withoutInit(ga);
  return ga;
}

/** Validates a complete run config (as stored in a run file); `where` prefixes the paths. */
export function parseRunConfig(x: unknown, where = ''): RunConfig {
  const r = RunConfigSchema.safeParse(x);
  if (!r.success) throw new ConfigError(toIssues(r.error.issues, where));
  return r.data;
}
