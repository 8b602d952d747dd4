/**
 * GA parameters and the run config (task + GA). Same pattern as the task config: one full
 * `defaultGaConfig()`, one `resolveRunConfig(overrides)` that merges and validates everything,
 * so the strategy and operators can trust their inputs without re-checking.
 */
import { z } from 'zod';
import { getEncoding } from '../control/encodings.ts';
import { ConfigError, deepMerge, finite, PRESETS, resolveTask, TaskSchema, type TaskConfig } from '../task.ts';
import { toIssues, type ConfigIssue } from '../validate.ts';
import { CROSSOVERS, type CrossoverKind, type CrossoverSettings } from './ga/crossover.ts';
import { MUTATIONS, type MutationKind, type MutationSettings } from './ga/mutation.ts';
import { SELECTIONS, type SelectionKind, type SelectionSettings } from './ga/selection.ts';

const rate = () => finite().min(0).max(1);

/** A registry's names as a non-empty tuple (what z.enum takes). */
const namesOf = <K extends string>(registry: Readonly<Record<K, unknown>>) => Object.keys(registry) as [K, ...K[]];
export const SELECTION_KINDS: readonly SelectionKind[] = namesOf(SELECTIONS);
export const CROSSOVER_KINDS: readonly CrossoverKind[] = namesOf(CROSSOVERS);
export const MUTATION_KINDS: readonly MutationKind[] = namesOf(MUTATIONS);
/**
 * Search strategies; each has an entry in STRATEGIES (src/core/search/strategies.ts), which is typed by
 * this list (it cannot be derived from the registry: the registry's entries import this module).
 */
export const STRATEGY_NAMES = ['ga', 'cma-es'] as const;
export type StrategyName = (typeof STRATEGY_NAMES)[number];
export const CMA_COVARIANCE_KINDS = ['auto', 'full', 'diagonal'] as const;

/** CMA-ES settings; run files written before they existed read as these defaults. */
export function defaultCmaEsConfig(): CmaEsConfig {
  return { sigma: 0.3, covariance: 'auto' };
}

const CmaEsSchema = z.object({
  sigma: finite().gt(0).max(2),
  covariance: z.enum(CMA_COVARIANCE_KINDS),
}).strict();

/** The island model (islands.ts); run files written before it existed read as one island. */
export function defaultIslandConfig(): IslandConfig {
  return { count: 1, migrateEvery: 5, migrants: 1 };
}

const IslandsSchema = z.object({
  count: z.number().int().min(1).max(1024),
  migrateEvery: z.number().int().min(1),
  migrants: z.number().int().min(1),
}).strict();

export const GaSchema = z.object({
  // Defaults, not required: run files from before CMA-ES existed are GA runs.
  strategy: z.enum(STRATEGY_NAMES).default('ga'),
  cmaes: CmaEsSchema.default(defaultCmaEsConfig),
  population: z.number().int().min(2).max(100_000),
  generations: z.number().int().min(1).max(1_000_000),
  elitism: z.number().int().min(0),
  selection: z.object({
    kind: z.enum(namesOf(SELECTIONS)),
    tournamentSize: z.number().int().min(1),
  }).strict(),
  crossover: z.object({
    kind: z.enum(namesOf(CROSSOVERS)),
    rate: rate(),
  }).strict(),
  mutation: z.object({
    kind: z.enum(namesOf(MUTATIONS)),
    rate: rate(),
    sigma: finite().min(0).max(2),
  }).strict(),
  stop: z.object({
    targetFitness: finite().nullable(),
    stagnation: z.number().int().min(1).nullable(),
  }).strict(),
  // A default, not required: run files from before the island model are one population.
  islands: IslandsSchema.default(defaultIslandConfig),
  /**
   * GA only: the initial population drawn around a genome (candidate 0 is the genome itself, the
   * others it plus gaussian noise of `spread` per gene, clamped to [-1, 1]) instead of at random:
   * a run may start from a walker. Recorded in the run file like every setting, so the run
   * still rebuilds from its log. Absent: random (every run before it).
   */
  init: z.object({
    /** The genome as a run file stores it (base64 of little-endian float32). */
    genome: z.string().min(4).max(1_000_000).regex(/^[A-Za-z0-9+/]+={0,2}$/, 'expected base64 (a run file\'s best[].genome)'),
    spread: finite().min(0).max(2),
  }).strict().optional(),
}).strict().superRefine((ga, ctx) => {
  const K = ga.islands.count;
  if (!(ga.population >= 2)) return; // reported by the population field itself
  if (ga.init && ga.strategy !== 'ga') ctx.addIssue({ code: 'custom', path: ['init'], message: `an initial genome seeds the GA's population; ${ga.strategy} has none (leave init out)` });
  if (K > 1 && ga.strategy !== 'ga') {
    ctx.addIssue({ code: 'custom', path: ['islands', 'count'], message: `the island model runs the GA; ${ga.strategy} keeps one population (use 1)` });
    return;
  }
  if (ga.population % K !== 0 || ga.population / K < 2) {
    ctx.addIssue({ code: 'custom', path: ['islands', 'count'], message: `${K} islands cannot share a population of ${ga.population}: population must be a multiple of the island count, with at least 2 candidates per island` });
    return;
  }
  // Per island: with one island these are the plain GA's rules.
  const P = ga.population / K;
  const of = K > 1 ? `the population of one island (${P} = population / islands.count)` : `population (${P})`;
  // Elitism is a GA setting; CMA-ES has no elites and ignores it (the page hides the field then).
  if (ga.strategy === 'ga' && ga.elitism >= P) ctx.addIssue({ code: 'custom', path: ['elitism'], message: `must be less than ${of}: at least one candidate must be bred` });
  if (ga.selection.tournamentSize > P) ctx.addIssue({ code: 'custom', path: ['selection', 'tournamentSize'], message: `must be at most ${of}` });
  if (K > 1 && ga.islands.migrants >= P) ctx.addIssue({ code: 'custom', path: ['islands', 'migrants'], message: `must be less than ${of}` });
});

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

/** The search settings. `strategy` picks the GA or CMA-ES; population, generations and stop apply to both, the rest to its own strategy only. */
export interface GaConfig {
  /** ga: the genetic algorithm (selection, crossover, mutation, elitism); cma-es: CMA-ES (the `cmaes` settings). */
  strategy: StrategyName;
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
  /** GA only: an initial population drawn around this genome (base64) with this spread; absent: random. */
  init?: { genome: string; spread: number };
}

export interface RunConfig {
  task: TaskConfig;
  ga: GaConfig;
}

/**
 * The GA's own defaults, before an encoding's or a preset's (ENCODINGS[name].ga in control/encodings.ts, PRESETS[name].ga in task.ts). Sized for
 * the thesis's reach task on 10 s torque episodes (~0.12 s CPU each): 32 x 20 candidates minus
 * 2 reused elites per generation is ~600 episodes, about a minute on 2 cores.
 * Tournament selection (k = 3) keeps a steady selection pressure whatever the fitness scale
 * (reach values cluster near 0 early on, where roulette barely discriminates); the thesis's
 * crossover and partial mutation are the defaults. A partial-gene rate of 0.05 re-draws one part's block in
 * about 30 of the 600 genes per child: small steps, so good motions are not destroyed.
 */
export function defaultGaConfig(): GaConfig {
  return {
    strategy: 'ga',
    cmaes: defaultCmaEsConfig(),
    population: 32,
    generations: 20,
    elitism: 2,
    selection: { kind: 'tournament', tournamentSize: 3 },
    crossover: { kind: 'variable', rate: 0.8 },
    mutation: { kind: 'partial-gene', rate: 0.05, sigma: 0.2 },
    stop: { targetFitness: null, stagnation: null },
    islands: defaultIslandConfig(),
  };
}

export const RunConfigSchema = z.object({ task: TaskSchema, ga: GaSchema }).strict();

// Both schemas must produce exactly the interfaces above (a compile error otherwise).
type Same<A, B> = [A] extends [B] ? ([B] extends [A] ? true : false) : false;
const gaSchemaMatches: Same<z.infer<typeof GaSchema>, GaConfig> = true;
void gaSchemaMatches;

const OverridesSchema = z.object({ task: z.unknown().optional(), ga: z.unknown().optional() }).strict();

/**
 * Defaults + overrides, validated. `overrides.task` goes through resolveTask (so it may name
 * a preset); `overrides.ga` is merged onto defaultGaConfig(). Every problem in both halves is
 * reported at once, one line per field: "ga.population: Too small: expected number to be >=2".
 */
export function resolveRunConfig(overrides: unknown = {}): RunConfig {
  const top = OverridesSchema.safeParse(overrides ?? {});
  if (!top.success) {
    const o = overrides as Record<string, unknown>;
    const unknown = typeof o === 'object' && !Array.isArray(o) ? Object.keys(o).filter((k) => k !== 'task' && k !== 'ga') : [];
    throw new ConfigError(unknown.length
      ? unknown.map((k) => ({ path: k, message: 'unknown section (a run config has "task" and "ga")' }))
      : [{ path: 'run config', message: `expected an object with "task" and/or "ga", got ${Array.isArray(o) ? 'an array' : typeof o}` }]);
  }
  const issues: ConfigIssue[] = [];
  let task: TaskConfig | null = null;
  try {
    task = resolveTask(top.data.task ?? {}, 'task');
  } catch (e) {
    if (!(e instanceof ConfigError)) throw e;
    issues.push(...e.issues);
  }
  const ga = GaSchema.safeParse(fitDefaults(deepMerge(gaDefaultsFor(task), top.data.ga), top.data.ga));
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
function fitDefaults(ga: GaConfig, given: unknown): GaConfig {
  const said = (k: string) => isRecord(given) && given[k] !== undefined;
  const saidIslands = isRecord(given) && isRecord(given.islands) && given.islands.count !== undefined;
  if (typeof ga.population !== 'number' || !(ga.population >= 1) || !isRecord(ga.islands) || typeof ga.islands.count !== 'number') return ga;
  let out = ga;
  if (!saidIslands && ga.islands.count > 1) {
    let k = ga.strategy === 'ga' ? ga.islands.count : 1;
    while (k > 1 && (ga.population % k !== 0 || ga.population / k < MIN_ISLAND)) k--;
    out = { ...out, islands: { ...out.islands, count: k } };
  }
  if (!said('elitism')) out = { ...out, elitism: Math.min(out.elitism, Math.floor(out.population / out.islands.count / 4)) };
  // A preset's seed genome seeds the GA only: `--strategy cma-es` on it starts where CMA-ES does.
  if (out.init && out.strategy !== 'ga' && !said('init')) out = withoutInit(out);
  return out;
}

function withoutInit(ga: GaConfig): GaConfig {
  const { init: _, ...rest } = ga;
  return rest;
}

/** Fewest candidates per island a preset's default island count leaves. */
const MIN_ISLAND = 8;

const isRecord = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null && !Array.isArray(x);

/** defaultGaConfig(), then the task's encoding's settings, then its preset's. */
export function gaDefaultsFor(task: TaskConfig | null): GaConfig {
  let ga = defaultGaConfig();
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

