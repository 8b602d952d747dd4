/**
 * The controls as data: which fields exist, their defaults, hover help, and how form values
 * become a run config. Pure (no DOM), so the mapping and its validation are tested in Node;
 * `controls-form.ts` renders these specs.
 *
 * Validation goes through the same `resolveRunConfig` as the CLI and run files: a ConfigError
 * names each bad field by path ("ga.population: ..."), and each path is routed to the input
 * that produced it, so the message appears next to that input.
 */
import { parseRunConfig, resolveRunConfig, STRATEGY_NAMES, type RunConfig } from '../core/ga/config.ts';
import { STRATEGIES } from '../core/strategies.ts';
import { ENCODING_NAMES, ENCODINGS } from '../core/encodings.ts';
import { TERM_DESCRIPTIONS, TERM_NAMES, type TermName } from '../core/fitness.ts';
import type { TaskConfig, TermConfig } from '../core/task.ts';
import { PRESET_NAMES } from '../core/task.ts';

export type FieldKind = 'int' | 'number' | 'select';

export interface FieldSpec {
  id: string;
  label: string;
  kind: FieldKind;
  /** Config path whose errors belong to this field ("ga.population"); longest prefix wins. */
  path: string;
  help: string;
  group: 'task' | 'ga' | 'run';
  /** A select's choices; `title` is an option's own hover help. */
  options?: readonly { value: string; label: string; title?: string }[];
  step?: number;
  min?: number;
  /** Shown only when this returns true for the current values. */
  when?: (v: FormValues) => boolean;
}

export type FormValues = Record<string, string>;

export const CUSTOM = 'custom';
const isCustom = (v: FormValues) => v.preset === CUSTOM;
/** The GA's own settings are hidden (and not sent) when CMA-ES is chosen. */
const isGa = (v: FormValues) => v.strategy !== 'cma-es';
const isCma = (v: FormValues) => v.strategy === 'cma-es';

/** A preset's task, as the CLI and run files resolve it. */
const presetTask = (p: string): TaskConfig => resolveRunConfig({ task: { preset: p } }).task;
const ahead = (t: TaskConfig) => `${Math.hypot(t.target.x - t.start.x, t.target.z - t.start.z)} m ahead`;

/**
 * What each preset is for, in a few words (the picker's labels), with its numbers taken from the
 * preset itself; what it is scored on and how the genome drives the body come from the term and
 * encoding descriptions (presetDetails).
 */
const PRESET_HELP: Record<string, (t: TaskConfig) => string> = {
  reach: (t) => `move the pelvis into the target zone ${ahead(t)}`,
  stand: () => 'keep the head high (thesis walking v1)',
  'walk-thesis': () => "the thesis's refined walking function",
  walk: (t) => `joint motors, new target pose every ${t.encoding.holdSteps / t.stepHz} s; scored on upright progress toward the target ${ahead(t)}`,
  'stand-balance': () => "the thesis's walking v1 (head height) with the closed-loop gait encoding: ankle reflexes",
};

/** The fitness terms (with weights when there are several) and the encoding of a task, described. */
export function presetDetails(t: TaskConfig): string {
  const terms = t.fitness.terms;
  const scored = terms.map((x) => `${x.term}${terms.length > 1 ? ` (weight ${x.weight})` : ''}: ${TERM_DESCRIPTIONS[x.term]}`).join('; ');
  const enc = t.encoding.name;
  return `Scored on ${scored}. Encoding ${enc}: ${ENCODINGS[enc]?.description ?? enc}.`;
}

/** One line per preset for the picker's hover help: its terms and its encoding. */
function presetSummary(p: string): string {
  const t = presetTask(p);
  return `${p} = ${t.fitness.terms.map((x) => x.term).join(' + ')}, ${t.encoding.name} encoding`;
}

/** The picker's label and hover help of a preset. */
export function presetOption(p: string): { value: string; label: string; title: string } {
  const t = presetTask(p);
  const blurb = PRESET_HELP[p]?.(t);
  return { value: p, label: blurb ? `${p} — ${blurb}` : p, title: `${blurb ? `${p}: ${blurb}. ` : ''}${presetDetails(t)}` };
}

/** Encoding select value meaning "whatever the task preset uses". */
export const PRESET_ENCODING = '';

const weightField = (t: TermName): FieldSpec => ({
  id: `w_${t}`, label: `weight: ${t}`, kind: 'number', path: 'task.fitness.terms', group: 'task', step: 0.1, min: 0,
  help: `Weight of "${t}" in the weighted mean: ${TERM_DESCRIPTIONS[t]}. 0 leaves the term out.`, when: isCustom,
});

export const FIELDS: readonly FieldSpec[] = [
  {
    id: 'preset', label: 'Task', kind: 'select', path: 'task.preset', group: 'task',
    help: `What the ragdolls are rewarded for: ${PRESET_NAMES.map(presetSummary).join('; ')}. "custom" mixes the fitness terms with your own weights (no rebuild needed).`,
    options: [...PRESET_NAMES.map(presetOption), { value: CUSTOM, label: 'custom — weighted mix of terms', title: 'Your own weighted mean of the fitness terms (weights below), in the reach task\'s scene.' }],
  },
  ...TERM_NAMES.map(weightField),
  {
    id: 'reachMode', label: 'reach measured', kind: 'select', path: 'task.fitness.terms', group: 'task',
    help: 'reach term: distance at the end of the episode, or the mean of samples every 0.5 s.',
    options: [{ value: 'end', label: 'at the end' }, { value: 'mean', label: 'mean every 0.5 s' }],
    when: (v) => isCustom(v) && Number(v.w_reach) > 0,
  },
  {
    id: 'episodeSeconds', label: 'Episode (s)', kind: 'number', path: 'task.episodeSeconds', group: 'task', step: 0.25, min: 0.25,
    help: 'Simulated seconds per candidate (60 physics steps per second). Short episodes give quick generations.',
  },
  {
    id: 'encoding', label: 'Encoding', kind: 'select', path: 'task.encoding.name', group: 'task',
    help: 'How a genome drives the body ("as the task" keeps the preset\'s own encoding settings): ' + ENCODING_NAMES.map((n) => `${n}: ${ENCODINGS[n].description}`).join('; '),
    options: [{ value: PRESET_ENCODING, label: 'as the task' }, ...ENCODING_NAMES.map((n) => ({ value: n, label: n }))],
  },
  {
    id: 'strategy', label: 'Strategy', kind: 'select', path: 'ga.strategy', group: 'ga',
    help: 'How new candidates are made: ' + STRATEGY_NAMES.map((n) => `${n}: ${STRATEGIES[n].description}`).join('; ') + '.',
    options: STRATEGY_NAMES.map((n) => ({ value: n, label: n, title: STRATEGIES[n].description })),
  },
  {
    id: 'cmaSigma', label: 'CMA-ES sigma', kind: 'number', path: 'ga.cmaes.sigma', group: 'ga', step: 0.05, min: 0,
    help: 'CMA-ES: initial step size, the standard deviation of the first generation\'s genes around 0 (genes live in [-1, 1]); it adapts from there.', when: isCma,
  },
  { id: 'population', label: 'Population', kind: 'int', path: 'ga.population', group: 'ga', min: 2, help: 'Candidates per generation (at least 2). Each one is a full physics episode.' },
  { id: 'generations', label: 'Generations', kind: 'int', path: 'ga.generations', group: 'ga', min: 1, help: 'Generations to run before stopping (at least 1).' },
  { id: 'elitism', label: 'Elitism', kind: 'int', path: 'ga.elitism', group: 'ga', min: 0, help: 'Best candidates copied unchanged into the next generation (outlined green); must be below the population.', when: isGa },
  {
    id: 'selection', label: 'Selection', kind: 'select', path: 'ga.selection.kind', group: 'ga',
    help: 'How parents are picked: roulette (chance proportional to fitness), tournament (best of k random), rank (chance by rank).',
    options: [{ value: 'tournament', label: 'tournament' }, { value: 'roulette', label: 'roulette' }, { value: 'rank', label: 'rank' }], when: isGa,
  },
  {
    id: 'tournamentSize', label: 'Tournament size', kind: 'int', path: 'ga.selection.tournamentSize', group: 'ga', min: 1,
    help: 'Candidates drawn per tournament; the fittest of them becomes a parent. Larger = greedier.', when: (v) => isGa(v) && v.selection === 'tournament',
  },
  {
    id: 'crossover', label: 'Crossover', kind: 'select', path: 'ga.crossover.kind', group: 'ga',
    help: 'How two parents combine: variable (thesis: random cut per gene), one-point, two-point, uniform (per gene).',
    options: [{ value: 'variable', label: 'variable' }, { value: 'one-point', label: 'one-point' }, { value: 'two-point', label: 'two-point' }, { value: 'uniform', label: 'uniform' }], when: isGa,
  },
  { id: 'crossoverRate', label: 'Crossover rate', kind: 'number', path: 'ga.crossover.rate', group: 'ga', step: 0.05, min: 0, help: 'Probability (0..1) that a pair of parents is crossed; otherwise the children are copies.', when: isGa },
  {
    id: 'mutation', label: 'Mutation', kind: 'select', path: 'ga.mutation.kind', group: 'ga',
    help: 'whole-gene: re-draw a whole gene; partial-gene: re-draw one body part of a gene (thesis); gaussian: add noise of width sigma.',
    options: [{ value: 'whole-gene', label: 'whole-gene' }, { value: 'partial-gene', label: 'partial-gene' }, { value: 'gaussian', label: 'gaussian' }], when: isGa,
  },
  { id: 'mutationRate', label: 'Mutation rate', kind: 'number', path: 'ga.mutation.rate', group: 'ga', step: 0.01, min: 0, help: 'Probability (0..1) per gene of being mutated.', when: isGa },
  {
    id: 'sigma', label: 'Sigma', kind: 'number', path: 'ga.mutation.sigma', group: 'ga', step: 0.05, min: 0,
    help: 'Gaussian mutation: standard deviation of the noise added to a gene value (values live in [-1, 1]).', when: (v) => isGa(v) && v.mutation === 'gaussian',
  },
  { id: 'seed', label: 'Seed', kind: 'int', path: 'seed', group: 'run', min: 0, help: 'Seeds every random choice of the GA: the same seed and settings give the same run, bit for bit, in any browser and in the CLI.' },
  { id: 'workers', label: 'Workers', kind: 'int', path: 'workers', group: 'run', min: 1, help: 'Web Workers simulating in parallel (default: CPU threads - 1). Does not change results, only speed.' },
];

export const FIELD_BY_ID: Readonly<Record<string, FieldSpec>> = Object.fromEntries(FIELDS.map((f) => [f.id, f]));

/** Workers by default: every hardware thread but one (kept for the page), at least 1. */
export function defaultWorkers(hardwareConcurrency: number | undefined): number {
  const n = Math.floor(hardwareConcurrency ?? 2) - 1;
  return Math.max(1, Math.min(MAX_WORKERS, n));
}
export const MAX_WORKERS = 32;

/**
 * Defaults chosen to show progress within a minute: a small population and 5 s episodes on the
 * reach task (its fitness rises visibly within a few generations). GA settings otherwise come
 * from the GA's own defaults.
 */
export function defaultValues(hardwareConcurrency?: number): FormValues {
  const base = resolveRunConfig({ task: { preset: 'reach', episodeSeconds: 5 }, ga: { population: 12 } });
  const v = configToValues(base, 1);
  v.generations = String(Math.max(base.ga.generations, 1));
  v.workers = String(defaultWorkers(hardwareConcurrency));
  return v;
}

/** Form values showing a run config (used for defaults and when resuming a stored run). */
export function configToValues(stored: RunConfig, seed: number): FormValues {
  // Parsed: a run stored by an older version lacks the fields added since (their defaults apply).
  const c = parseRunConfig(stored);
  const terms = c.task.fitness.terms;
  const presetTerms = presetMatches(c) ? c.task.preset : CUSTOM;
  const reach = terms.find((x) => x.term === 'reach');
  const weights: FormValues = {};
  for (const t of TERM_NAMES) weights[`w_${t}`] = String(terms.find((x) => x.term === t)?.weight ?? 0);
  return {
    preset: presetTerms,
    ...weights,
    reachMode: reach && reach.term === 'reach' ? reach.mode : 'end',
    episodeSeconds: String(c.task.episodeSeconds),
    encoding: encodingMatchesPreset(c, presetTerms) ? PRESET_ENCODING : c.task.encoding.name,
    strategy: c.ga.strategy,
    cmaSigma: String(c.ga.cmaes.sigma),
    population: String(c.ga.population),
    generations: String(c.ga.generations),
    elitism: String(c.ga.elitism),
    selection: c.ga.selection.kind,
    tournamentSize: String(c.ga.selection.tournamentSize),
    crossover: c.ga.crossover.kind,
    crossoverRate: String(c.ga.crossover.rate),
    mutation: c.ga.mutation.kind,
    mutationRate: String(c.ga.mutation.rate),
    sigma: String(c.ga.mutation.sigma),
    seed: String(seed),
    workers: '1',
  };
}

/** Whether the config's encoding is just what its preset (reach for a custom mix) gives. */
function encodingMatchesPreset(c: RunConfig, shownPreset: string): boolean {
  try {
    const base = resolveRunConfig({ task: { preset: shownPreset === CUSTOM ? 'reach' : shownPreset } }).task.encoding;
    return JSON.stringify(base) === JSON.stringify(c.task.encoding);
  } catch {
    return false;
  }
}

/** Whether a config's fitness is exactly its preset's (then the form shows the preset, not "custom"). */
function presetMatches(c: RunConfig): boolean {
  if (!PRESET_NAMES.includes(c.task.preset)) return false;
  try {
    const p = resolveRunConfig({ task: { preset: c.task.preset } }).task.fitness.terms;
    return JSON.stringify(p) === JSON.stringify(c.task.fitness.terms);
  } catch {
    return false;
  }
}

export interface FormResult {
  ok: boolean;
  config: RunConfig | null;
  seed: number;
  workers: number;
  /** Message per field id; '' is the key for errors no field owns. */
  errors: Record<string, string>;
}

/** Parses a number field; a message when it is not a number at all (ranges are the schema's job). */
function parseNumber(spec: FieldSpec, raw: string | undefined): { value: number; error: string | null } {
  const s = (raw ?? '').trim();
  if (s === '') return { value: NaN, error: 'required' };
  const x = Number(s);
  if (!Number.isFinite(x)) return { value: NaN, error: `"${s}" is not a number` };
  if (spec.kind === 'int' && !Number.isInteger(x)) return { value: x, error: `must be a whole number, got ${s}` };
  return { value: x, error: null };
}

/** The fitness terms of a custom mix: terms with a weight above 0 (all of them if none, so the schema reports it). */
function customTerms(v: FormValues, num: (id: string) => number): TermConfig[] {
  const all: TermConfig[] = TERM_NAMES.map((t) =>
    t === 'reach' ? { term: 'reach', weight: num('w_reach'), mode: v.reachMode === 'mean' ? 'mean' : 'end' } : { term: t, weight: num(`w_${t}`) } as TermConfig);
  const used = all.filter((t) => t.weight > 0);
  return used.length > 0 ? used : all;
}

/** Values -> overrides for resolveRunConfig, plus the run settings that are not part of the config. */
export function validateForm(v: FormValues): FormResult {
  const errors: Record<string, string> = {};
  const nums: Record<string, number> = {};
  for (const f of FIELDS) {
    if (f.kind === 'select') continue;
    if (f.when && !f.when(v)) { nums[f.id] = NaN; continue; }
    const r = parseNumber(f, v[f.id]);
    nums[f.id] = r.value;
    if (r.error) errors[f.id] = r.error;
  }
  const num = (id: string) => nums[id];
  const seed = num('seed'), workers = num('workers');
  if (!errors.seed && !(seed >= 0 && seed <= 0xffffffff)) errors.seed = 'must be between 0 and 4294967295';
  if (!errors.workers && !(workers >= 1 && workers <= MAX_WORKERS)) errors.workers = `must be between 1 and ${MAX_WORKERS}`;

  const custom = isCustom(v);
  const task: Record<string, unknown> = { preset: custom ? 'reach' : v.preset };
  if (v.encoding && v.encoding !== PRESET_ENCODING) task.encoding = { name: v.encoding };
  if (!errors.episodeSeconds) task.episodeSeconds = num('episodeSeconds');
  if (custom) task.fitness = { terms: customTerms(v, num) };
  const ga: Record<string, unknown> = {
    strategy: v.strategy,
    cmaes: {},
    selection: { kind: v.selection },
    crossover: { kind: v.crossover },
    mutation: { kind: v.mutation },
  };
  // Fields already known to be bad stay out of the overrides: the schema would only repeat the error.
  const put = (obj: Record<string, unknown>, key: string, id: string) => { if (!errors[id] && Number.isFinite(nums[id])) obj[key] = nums[id]; };
  put(ga.cmaes as Record<string, unknown>, 'sigma', 'cmaSigma');
  put(ga, 'population', 'population');
  put(ga, 'generations', 'generations');
  put(ga, 'elitism', 'elitism');
  put(ga.selection as Record<string, unknown>, 'tournamentSize', 'tournamentSize');
  put(ga.crossover as Record<string, unknown>, 'rate', 'crossoverRate');
  put(ga.mutation as Record<string, unknown>, 'rate', 'mutationRate');
  put(ga.mutation as Record<string, unknown>, 'sigma', 'sigma');

  let config: RunConfig | null = null;
  try {
    config = resolveRunConfig({ task, ga });
    // The preset field is informational; a custom mix is labelled as such in run lists.
    if (custom) config = { ...config, task: { ...config.task, preset: CUSTOM } };
  } catch (e) {
    for (const [fieldId, msg] of routeErrors(e instanceof Error ? e.message : String(e))) {
      if (!errors[fieldId]) errors[fieldId] = msg;
    }
  }
  const ok = Object.keys(errors).length === 0 && config !== null;
  return { ok, config: ok ? config : null, seed, workers, errors };
}

/**
 * Splits a ConfigError message ("path: message" per line) into (field id, message) pairs by the
 * longest field path that prefixes the error's path; lines no field owns go to ''.
 */
export function routeErrors(message: string): Array<[string, string]> {
  const out: Array<[string, string]> = [];
  for (const line of message.split('\n')) {
    if (!line.trim()) continue;
    const m = /^([\w.[\]-]+): (.*)$/.exec(line);
    const path = m ? m[1] : '';
    const text = m ? m[2] : line;
    let best: FieldSpec | null = null;
    for (const f of FIELDS) {
      if ((path === f.path || path.startsWith(f.path + '.') || path.startsWith(f.path + '[')) && (!best || f.path.length > best.path.length)) best = f;
    }
    // Errors about the custom term mix belong to the first weight input (the whole group shares it).
    const id = best ? (best.path === 'task.fitness.terms' ? 'w_reach' : best.id) : '';
    out.push([id, best ? text : line]);
  }
  return out;
}
