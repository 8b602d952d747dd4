/**
 * The run settings a person can set, described once: config path, page label, CLI flag, help,
 * choices (from the registries) and range (from the schemas). The CLI's flags and --help
 * (src/cli/args.ts) and the page's form (src/app/model/form-model.ts) are both built from this list,
 * so a new encoding, operator or preset, or a changed bound, reaches both at once.
 */
import { z } from 'zod';
import { CROSSOVERS } from './search/ga/crossover.ts';
import {
  CMA_COVARIANCE_KINDS,
  CROSSOVER_KINDS,
  GaSchema,
  MUTATION_KINDS,
  RunConfigSchema,
  SELECTION_KINDS,
  STRATEGY_NAMES,
} from './search/config.ts';
import { FULL_COVARIANCE_MAX_DIM } from './search/cma-es/strategy.ts';
import { STRATEGIES } from './search/strategies.ts';
import { strategyOwns } from './search/registry.ts';
import { MUTATIONS } from './search/ga/mutation.ts';
import { SELECTIONS } from './search/ga/selection.ts';
import { ENCODING_NAMES, ENCODINGS } from './control/encodings.ts';
import { SeedSchema } from './seed.ts';
import { defaultTask, PRESET_NAMES, PRESETS, resolveTask, TaskSchema } from './task.ts';

export interface Choice {
  value: string;
  /** What this choice does (from its registry entry). */
  help: string;
}

export interface SettingField {
  /** Stable key: the page's field id. */
  id: string;
  /** Where the value goes: a path in the run config (its GA block, then population), or seed alone (stored beside the config). */
  path: readonly string[];
  /** The CLI flag, without its dashes. */
  flag: string;
  /** The CLI's value placeholder. */
  arg: string;
  /** The page's label. */
  label: string;
  help: string;
  kind: 'int' | 'number' | 'number-or-none' | 'choice';
  choices?: readonly Choice[];
  /** Bounds the schema enforces (absent: none, or a bound that depends on other fields). */
  min?: number;
  max?: number;
  /** Only used when these other settings have these values (the page hides it otherwise). */
  onlyWith?: readonly { id: string; value: string }[];
}

/** The schema at a path of a (possibly refined, optional or nullable) object schema. */
function schemaAt(root: z.ZodType, path: readonly string[]): z.ZodType {
  let s: z.ZodType = root;
  for (const k of path) {
    while (s instanceof z.ZodOptional || s instanceof z.ZodNullable || s instanceof z.ZodDefault)
      s = s.unwrap() as z.ZodType;
    // A union of objects by kind (a task's encoding): the first option that has the field.
    if (s instanceof z.ZodDiscriminatedUnion)
      s = (s.options as z.ZodObject[]).find((o) => Object.hasOwn(o.shape, k)) ?? s;
    s = (s as z.ZodObject).shape[k] as z.ZodType;
  }
  while (s instanceof z.ZodOptional || s instanceof z.ZodNullable || s instanceof z.ZodDefault)
    s = s.unwrap() as z.ZodType;
  return s;
}

function bounds(root: z.ZodType, path: readonly string[]): { min?: number; max?: number } {
  const s = schemaAt(root, path);
  if (!(s instanceof z.ZodNumber)) return {};
  const out: { min?: number; max?: number } = {};
  if (s.minValue !== null && Number.isFinite(s.minValue)) out.min = s.minValue;
  if (s.maxValue !== null && Number.isFinite(s.maxValue) && s.maxValue < Number.MAX_SAFE_INTEGER) out.max = s.maxValue;
  return out;
}

/** The run config's key that holds a block's schema (the paths follow RunConfigSchema). */
function blockOf(schema: z.ZodType): string {
  const key = Object.keys(RunConfigSchema.shape).find(
    (k) => (RunConfigSchema.shape as Record<string, z.ZodType>)[k] === schema,
  );
  if (key === undefined) throw new Error('fields.ts: a settings block is not a field of RunConfigSchema');
  return key;
}
const TASK_BLOCK = blockOf(TaskSchema),
  GA_BLOCK = blockOf(GaSchema);
const task = (id: string, path: string[], f: Omit<SettingField, 'id' | 'path'>): SettingField => ({
  id,
  path: [TASK_BLOCK, ...path],
  ...bounds(TaskSchema, path),
  ...f,
});
const ga = (id: string, path: string[], f: Omit<SettingField, 'id' | 'path'>): SettingField => ({
  id,
  path: [GA_BLOCK, ...path],
  ...bounds(GaSchema, path),
  ...f,
});
const choices = (names: readonly string[], describe: (n: string) => string): Choice[] =>
  names.map((value) => ({ value, help: describe(value) }));
const listed = (cs: readonly Choice[]) => cs.map((c) => `${c.value}: ${c.help}`).join('; ');

const encodingChoices = choices(ENCODING_NAMES, (n) => ENCODINGS[n as keyof typeof ENCODINGS].description);
const selectionChoices = choices(SELECTION_KINDS, (n) => SELECTIONS[n as keyof typeof SELECTIONS].description);
const crossoverChoices = choices(CROSSOVER_KINDS, (n) => CROSSOVERS[n as keyof typeof CROSSOVERS].description);
const mutationChoices = choices(MUTATION_KINDS, (n) => MUTATIONS[n as keyof typeof MUTATIONS].description);
const strategyChoices = choices(STRATEGY_NAMES, (n) => STRATEGIES[n as keyof typeof STRATEGIES].description);
const COVARIANCE_HELP: Record<(typeof CMA_COVARIANCE_KINDS)[number], string> = {
  auto: `full up to ${FULL_COVARIANCE_MAX_DIM} genes, diagonal above`,
  full: 'an n x n covariance over the n genes',
  diagonal: 'one variance per gene (sep-CMA-ES)',
};
const covarianceChoices = choices(CMA_COVARIANCE_KINDS, (n) => COVARIANCE_HELP[n as keyof typeof COVARIANCE_HELP]);
/**
 * A strategy's own setting (a field of the `ga` block in its entry's schema) is used only with
 * that strategy: the condition names the one entry that owns the field, so a new strategy's
 * fields follow its entry.
 */
function ownerOnly(field: string): readonly { id: string; value: string }[] {
  const owners = STRATEGY_NAMES.filter((n) => strategyOwns(n, field));
  if (owners.length !== 1)
    throw new Error(
      `fields.ts: the ga field "${field}" should belong to one strategy entry, found ${owners.length} (${owners.join(', ') || 'none'})`,
    );
  return [{ id: 'strategy', value: owners[0] }];
}
const GA_ONLY = ownerOnly('elitism');
const CMA_ONLY = ownerOnly('cmaes');

/** Each preset's own description (its entry in PRESETS, presets.ts), of its resolved task. */
const presetChoices = choices(PRESET_NAMES, (p) => PRESETS[p].description(resolveTask({ preset: p })));

export const SETTING_FIELDS: readonly SettingField[] = [
  task('preset', ['preset'], {
    flag: 'task',
    arg: 'preset',
    label: 'Task',
    kind: 'choice',
    help: `What the ragdolls are rewarded for, a task preset: ${listed(presetChoices)}`,
    choices: presetChoices,
  }),
  task('encoding', ['encoding', 'name'], {
    flag: 'encoding',
    arg: 'name',
    label: 'Encoding',
    kind: 'choice',
    help: `How a genome drives the body: ${listed(encodingChoices)}`,
    choices: encodingChoices,
  }),
  task('episodeSeconds', ['episodeSeconds'], {
    flag: 'episode-seconds',
    arg: 's',
    label: 'Episode (s)',
    kind: 'number',
    help: `Simulated seconds per candidate episode (${defaultTask().stepHz} physics steps per second unless the task sets another rate); short episodes give quick generations`,
  }),
  task('stepHz', ['stepHz'], {
    flag: 'step-hz',
    arg: 'hz',
    label: 'Physics steps per second',
    kind: 'int',
    help: 'Physics steps per simulated second',
  }),
  task('holdSteps', ['encoding', 'holdSteps'], {
    flag: 'hold-steps',
    arg: 'n',
    label: 'Hold steps',
    kind: 'int',
    help: 'Physics steps each gene is held for',
  }),
  task('torqueScale', ['encoding', 'torqueScale'], {
    flag: 'torque-scale',
    arg: 'x',
    label: 'Strength',
    kind: 'number',
    help: 'Strength multiplier: torque encodings m·g·length per part, motor and gait the joint strengths',
  }),
  ga('strategy', ['strategy'], {
    flag: 'strategy',
    arg: 'name',
    label: 'Strategy',
    kind: 'choice',
    help: `How new candidates are made: ${listed(strategyChoices)}`,
    choices: strategyChoices,
  }),
  ga('cmaSigma', ['cmaes', 'sigma'], {
    flag: 'cma-sigma',
    arg: 'x',
    label: 'CMA-ES sigma',
    kind: 'number',
    help: "CMA-ES: initial step size, the standard deviation of the first generation's genes around 0 (genes live in [-1, 1]); it adapts from there",
    onlyWith: CMA_ONLY,
  }),
  ga('cmaCovariance', ['cmaes', 'covariance'], {
    flag: 'cma-covariance',
    arg: 'kind',
    label: 'CMA-ES covariance',
    kind: 'choice',
    help: `CMA-ES covariance model: ${listed(covarianceChoices)}`,
    choices: covarianceChoices,
    onlyWith: CMA_ONLY,
  }),
  ga('population', ['population'], {
    flag: 'population',
    arg: 'n',
    label: 'Population',
    kind: 'int',
    help: 'Candidates per generation; each one is a full physics episode',
  }),
  ga('generations', ['generations'], {
    flag: 'generations',
    arg: 'n',
    label: 'Generations',
    kind: 'int',
    help: 'Generations to run before stopping',
  }),
  ga('elitism', ['elitism'], {
    flag: 'elitism',
    arg: 'n',
    label: 'Elitism',
    kind: 'int',
    help: 'Best candidates copied unchanged into the next generation (and not re-simulated); must be below the population',
    onlyWith: GA_ONLY,
  }),
  ga('selection', ['selection', 'kind'], {
    flag: 'selection',
    arg: 'kind',
    label: 'Selection',
    kind: 'choice',
    help: `How parents are picked: ${listed(selectionChoices)}`,
    choices: selectionChoices,
    onlyWith: GA_ONLY,
  }),
  ga('tournamentSize', ['selection', 'tournamentSize'], {
    flag: 'tournament-size',
    arg: 'k',
    label: 'Tournament size',
    kind: 'int',
    help: 'Candidates drawn per tournament; the fittest of them becomes a parent (larger = greedier); at most the population',
    onlyWith: [...GA_ONLY, { id: 'selection', value: 'tournament' }],
  }),
  ga('crossover', ['crossover', 'kind'], {
    flag: 'crossover',
    arg: 'kind',
    label: 'Crossover',
    kind: 'choice',
    help: `How two parents combine: ${listed(crossoverChoices)}`,
    choices: crossoverChoices,
    onlyWith: GA_ONLY,
  }),
  ga('crossoverRate', ['crossover', 'rate'], {
    flag: 'crossover-rate',
    arg: 'p',
    label: 'Crossover rate',
    kind: 'number',
    help: 'Probability that a pair of parents is crossed; otherwise the children are copies',
    onlyWith: GA_ONLY,
  }),
  ga('mutation', ['mutation', 'kind'], {
    flag: 'mutation',
    arg: 'kind',
    label: 'Mutation',
    kind: 'choice',
    help: `How a gene mutates: ${listed(mutationChoices)}`,
    choices: mutationChoices,
    onlyWith: GA_ONLY,
  }),
  ga('mutationRate', ['mutation', 'rate'], {
    flag: 'mutation-rate',
    arg: 'p',
    label: 'Mutation rate',
    kind: 'number',
    help: 'Probability per gene that it mutates',
    onlyWith: GA_ONLY,
  }),
  ga('sigma', ['mutation', 'sigma'], {
    flag: 'sigma',
    arg: 'x',
    label: 'Sigma',
    kind: 'number',
    help: 'Gaussian mutation: standard deviation of the noise added to a gene value (values live in [-1, 1])',
    onlyWith: [...GA_ONLY, { id: 'mutation', value: 'gaussian' }],
  }),
  ga('islands', ['islands', 'count'], {
    flag: 'islands',
    arg: 'k',
    label: 'Islands',
    kind: 'int',
    help: 'Island model: k sub-populations of population/k that evolve apart and pass their best on around a ring (1: one population); elitism and tournament size then apply per island',
    onlyWith: GA_ONLY,
  }),
  ga('migrateEvery', ['islands', 'migrateEvery'], {
    flag: 'migrate-every',
    arg: 'm',
    label: 'Migrate every',
    kind: 'int',
    help: 'With islands: generations between migrations',
    onlyWith: GA_ONLY,
  }),
  ga('migrants', ['islands', 'migrants'], {
    flag: 'migrants',
    arg: 'n',
    label: 'Migrants',
    kind: 'int',
    help: "With islands: each island's n best replace the next island's n worst at every migration",
    onlyWith: GA_ONLY,
  }),
  ga('targetFitness', ['stop', 'targetFitness'], {
    flag: 'target-fitness',
    arg: 'f|none',
    label: 'Target fitness',
    kind: 'number-or-none',
    help: 'Stop once the best fitness reaches f',
  }),
  ga('stagnation', ['stop', 'stagnation'], {
    flag: 'stagnation',
    arg: 'n|none',
    label: 'Stagnation',
    kind: 'number-or-none',
    help: 'Stop after n generations without improvement',
  }),
  {
    id: 'seed',
    path: ['seed'],
    ...bounds(SeedSchema, []),
    flag: 'seed',
    arg: 'n',
    label: 'Seed',
    kind: 'int',
    help: 'Seeds every random choice of the GA: the same seed and settings give the same run, bit for bit, in any browser and in the CLI',
  },
];

export const SETTING_BY_ID: Readonly<Record<string, SettingField>> = Object.fromEntries(
  SETTING_FIELDS.map((f) => [f.id, f]),
);

/** The range as help text: " (2 to 100000)", " (at least 0)", or "". */
export function rangeText(f: SettingField): string {
  if (f.kind === 'choice') return '';
  if (f.min !== undefined && f.max !== undefined) return ` (${f.min} to ${f.max})`;
  if (f.min !== undefined) return ` (at least ${f.min})`;
  if (f.max !== undefined) return ` (at most ${f.max})`;
  return '';
}
