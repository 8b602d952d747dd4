/**
 * The controls as data: which fields exist, their defaults, hover help, and how form values
 * become a run config. Pure (no DOM), so the mapping and its validation are tested in Node;
 * `controls-form.ts` renders these specs.
 *
 * The settings the CLI also has (label, help, choices, range) come from the one catalogue in
 * core (core/fields.ts); this module adds only what is the page's own (the custom term mix, the
 * preset picker's blurbs, the worker count). Validation goes through the same `resolveRunConfig`
 * as the CLI and run files: each issue of a ConfigError names its field by path, and is routed
 * to the input that produced it, so the message appears next to that input.
 */
import { parseRunConfig, resolveRunConfig, type RunConfig } from '../../core/search/config.ts';
import { strategyOwns } from '../../core/search/registry.ts';
import { ENCODINGS } from '../../core/control/encodings.ts';
import { rangeText, SETTING_BY_ID } from '../../core/fields.ts';
import { parseSeed } from '../../core/seed.ts';
import { ConfigError, type ConfigIssue } from '../../core/validate.ts';
import { TERM_DESCRIPTIONS, TERM_NAMES, type TermName } from '../../core/fitness/terms.ts';
import type { TaskConfig, TermConfig } from '../../core/task.ts';
import { PRESET_NAMES, PRESETS } from '../../core/task.ts';
import { engineHelp, engineOptions, parseEngineChoice } from './engine-choice.ts';
import { humanIssue } from './issue-text.ts';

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
  /**
   * Where the value goes in the run config's overrides (a catalogue setting's own path, under
   * `task` or `ga`); `toConfig` maps the form's value to the config's (undefined: left out).
   */
  configPath?: readonly string[];
  toConfig?: (value: string) => string | undefined;
  /** A setting of one fitness term in the custom mix: which term, and its key there ('weight', 'mode'). */
  term?: { name: TermName; key: string };
}

export type FormValues = Record<string, string>;

export const CUSTOM = 'custom';
const isCustom = (v: FormValues) => v.preset === CUSTOM;

/** A preset's task, as the CLI and run files resolve it. */
const presetTask = (p: string): TaskConfig => resolveRunConfig({ task: { preset: p } }).task;
/** The fitness terms (with weights when there are several) and the encoding of a task, described. */
export function presetDetails(t: TaskConfig): string {
  const terms = t.fitness.terms;
  const scored = terms
    .map((x) => `${x.term}${terms.length > 1 ? ` (weight ${x.weight})` : ''}: ${TERM_DESCRIPTIONS[x.term]}`)
    .join('; ');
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
  // What each preset is for, in a few words, with its numbers taken from the preset itself (its entry in PRESETS).
  const blurb = Object.hasOwn(PRESETS, p) ? PRESETS[p].description(t) : undefined;
  return {
    value: p,
    label: blurb ? `${p} — ${blurb}` : p,
    title: `${blurb ? `${p}: ${blurb}. ` : ''}${presetDetails(t)}`,
  };
}

/** Encoding select value meaning "whatever the task preset uses". */
export const PRESET_ENCODING = '';

const weightField = (t: TermName): FieldSpec => ({
  id: `w_${t}`,
  label: `weight: ${t}`,
  kind: 'number',
  path: 'task.fitness.terms',
  group: 'task',
  step: 0.1,
  min: 0,
  help: `Weight of "${t}" in the weighted mean: ${TERM_DESCRIPTIONS[t]}. 0 leaves the term out.`,
  when: isCustom,
  term: { name: t, key: 'weight' },
});

export const MAX_WORKERS = 32;

/**
 * A page field for a setting of the catalogue (core/fields.ts); `page` adds or replaces what is
 * the page's own. A setting another one rules out (the GA's operators under CMA-ES) is hidden,
 * and not sent.
 */
function setting(id: string, group: FieldSpec['group'], page: Partial<FieldSpec> = {}): FieldSpec {
  const f = SETTING_BY_ID[id];
  const only = f.onlyWith;
  return {
    id,
    label: f.label,
    kind: f.kind === 'choice' ? 'select' : f.kind === 'int' ? 'int' : 'number',
    path: f.path.join('.'),
    help: `${f.help}${rangeText(f)}.`,
    group,
    options: f.choices?.map((c) => ({ value: c.value, label: c.value, title: c.help })),
    min: f.min,
    when: only ? (v) => only.every((o) => v[o.id] === o.value) : undefined,
    configPath: f.path[0] === 'task' || f.path[0] === 'ga' ? f.path : undefined,
    ...page,
  };
}

export const FIELDS: readonly FieldSpec[] = [
  setting('preset', 'task', {
    help: `What the ragdolls are rewarded for: ${PRESET_NAMES.map(presetSummary).join('; ')}. "custom" mixes the fitness terms with your own weights (no rebuild needed).`,
    options: [
      ...PRESET_NAMES.map(presetOption),
      {
        value: CUSTOM,
        label: 'custom — weighted mix of terms',
        title: "Your own weighted mean of the fitness terms (weights below), in the reach task's scene.",
      },
    ],
    // A custom mix is scored in the reach task's scene.
    toConfig: (p) => (p === CUSTOM ? 'reach' : p),
  }),
  ...TERM_NAMES.map(weightField),
  {
    id: 'reachMode',
    label: 'reach measured',
    kind: 'select',
    path: 'task.fitness.terms',
    group: 'task',
    help: 'reach term: distance at the end of the episode, or the mean of samples every 0.5 s.',
    options: [
      { value: 'end', label: 'at the end' },
      { value: 'mean', label: 'mean every 0.5 s' },
    ],
    when: (v) => isCustom(v) && Number(v.w_reach) > 0,
    term: { name: 'reach', key: 'mode' },
  },
  setting('episodeSeconds', 'task', { step: 0.25 }),
  setting('encoding', 'task', {
    help: `${SETTING_BY_ID.encoding.help} ("as the task" keeps the preset's own encoding settings).`,
    options: [
      { value: PRESET_ENCODING, label: 'as the task' },
      ...SETTING_BY_ID.encoding.choices!.map((c) => ({ value: c.value, label: c.value, title: c.help })),
    ],
    toConfig: (e) => (e === PRESET_ENCODING ? undefined : e),
  }),
  setting('strategy', 'ga'),
  setting('cmaSigma', 'ga', { step: 0.05 }),
  setting('population', 'ga'),
  setting('generations', 'ga'),
  setting('elitism', 'ga'),
  setting('selection', 'ga'),
  setting('tournamentSize', 'ga'),
  setting('crossover', 'ga'),
  setting('crossoverRate', 'ga', { step: 0.05 }),
  setting('mutation', 'ga'),
  setting('mutationRate', 'ga', { step: 0.01 }),
  setting('sigma', 'ga', { step: 0.05 }),
  setting('islands', 'ga'),
  setting('migrateEvery', 'ga', { when: (v) => strategyOwns(v.strategy, 'islands') && Number(v.islands) > 1 }),
  setting('migrants', 'ga', { when: (v) => strategyOwns(v.strategy, 'islands') && Number(v.islands) > 1 }),
  setting('seed', 'run'),
  // Not part of the run config: the run file records the engine id the workers report (engine-choice.ts).
  {
    id: 'engine',
    label: 'Physics engine',
    kind: 'select',
    path: 'engine',
    group: 'run',
    help: engineHelp(),
    options: engineOptions(),
  },
  {
    id: 'workers',
    label: 'Workers',
    kind: 'int',
    path: 'workers',
    group: 'run',
    min: 1,
    help: `Web Workers simulating in parallel, 1 to ${MAX_WORKERS} (default: CPU threads). Does not change results, only speed.`,
  },
];

export const FIELD_BY_ID: Readonly<Record<string, FieldSpec>> = Object.fromEntries(FIELDS.map((f) => [f.id, f]));

/**
 * Workers by default: every hardware thread. The view is cheap enough to share them: at Max it
 * draws 10 fps, and at paced speeds only the shown candidates are simulated, so the workers idle
 * part of the time anyway (`npm run bench browser` measures the throughput).
 */
export function defaultWorkers(hardwareConcurrency: number | undefined): number {
  const n = Math.floor(hardwareConcurrency ?? 2);
  return Math.max(1, Math.min(MAX_WORKERS, n));
}

/**
 * Defaults: the walk preset exactly as `npm run headless -- --task walk` runs it (the balance
 * controller, judged strictly; a fallen ragdoll's episode ends at its fall; 32 candidates; the
 * run stops at the first walker), seed 1, so what the page evolves is what the CLI's preset
 * evolves. Its population of 32 finds a walker where 16 does not soon: headless on 2 workers,
 * seed 1 met every walk goal in its 21st generation with 32 candidates, in its 175th with 16
 * (docs/page.md, "A walker in the first two minutes").
 */
export function defaultValues(hardwareConcurrency?: number): FormValues {
  const base = resolveRunConfig({ task: { preset: 'walk' } });
  const v = configToValues(base, 1);
  v.generations = String(Math.max(base.ga.generations, 1));
  v.workers = String(defaultWorkers(hardwareConcurrency));
  v.engine = parseEngineChoice(undefined).engine;
  return v;
}

/** The form values of a task preset as `npm run headless -- --task <preset>` runs it (seed and workers aside). */
export function presetValues(preset: string): FormValues {
  return configToValues(resolveRunConfig({ task: { preset } }), 1);
}

/** Form values showing a run config (used for defaults and when resuming a stored run). */
export function configToValues(stored: RunConfig, seed: number): FormValues {
  // Parsed: a run stored by an older version lacks the fields added since (their defaults apply).
  const c = parseRunConfig(stored);
  const terms = c.task.fitness.terms;
  const presetTerms = presetMatches(c) ? c.task.preset : CUSTOM;
  // Every term's settings in the custom mix: its weight (0: not in the mix) and its own (reach's mode).
  const weights: FormValues = {};
  for (const f of FIELDS) {
    if (!f.term) continue;
    const own = terms.find((x) => x.term === f.term!.name) as Record<string, unknown> | undefined;
    const value = own?.[f.term.key];
    weights[f.id] =
      value === undefined ? (f.term.key === 'weight' ? '0' : (f.options?.[0]?.value ?? '')) : String(value);
  }
  return {
    preset: presetTerms,
    ...weights,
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
    islands: String(c.ga.islands.count),
    migrateEvery: String(c.ga.islands.migrateEvery),
    migrants: String(c.ga.islands.migrants),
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
  /** The engine build (package) a new run asks its workers for. */
  engine: string;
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

/**
 * The fitness terms of a custom mix: terms with a weight above 0 (all of them if none, so the
 * schema reports it), each with its settings from the fields that name it (a select's value
 * only if it is one of its options).
 */
function customTerms(v: FormValues, num: (id: string) => number): TermConfig[] {
  const all = TERM_NAMES.map((name) => {
    const t: Record<string, unknown> = { term: name };
    for (const f of FIELDS) {
      if (f.term?.name !== name) continue;
      if (f.kind !== 'select') t[f.term.key] = num(f.id);
      else t[f.term.key] = f.options?.some((o) => o.value === v[f.id]) ? v[f.id] : f.options?.[0]?.value;
    }
    return t as unknown as TermConfig;
  });
  // A negative weight is refused at its own field (validateForm), never read as 0.
  const used = all.filter((t) => t.weight > 0);
  return used.length > 0 ? used : all;
}

/** The weight fields of the custom mix, in TERM_NAMES order. */
const WEIGHT_FIELDS = (): FieldSpec[] => FIELDS.filter((f) => f.term?.key === 'weight');

/** Writes `value` at `path` in `obj`, making the objects on the way. */
function setAt(obj: Record<string, unknown>, path: readonly string[], value: unknown): void {
  let o = obj;
  for (const k of path.slice(0, -1)) o = (o[k] ??= {}) as Record<string, unknown>;
  o[path[path.length - 1]] = value;
}

/**
 * Values -> overrides for resolveRunConfig, plus the run settings that are not part of the config.
 * `edited`: the field the user changed last; a problem of the whole term mix (no weight above 0)
 * is said under it when it is one of the weights, else under the first weight.
 */
export function validateForm(v: FormValues, edited?: string): FormResult {
  const errors: Record<string, string> = {};
  const nums: Record<string, number> = {};
  for (const f of FIELDS) {
    if (f.kind === 'select') continue;
    if (f.when && !f.when(v)) {
      nums[f.id] = NaN;
      continue;
    }
    const r = parseNumber(f, v[f.id]);
    nums[f.id] = r.value;
    if (r.error) errors[f.id] = r.error;
  }
  const num = (id: string) => nums[id];
  const seed = num('seed'),
    workers = num('workers');
  if (!errors.seed) {
    try {
      parseSeed(seed);
    } catch (e) {
      if (!(e instanceof ConfigError)) throw e;
      errors.seed = e.issues[0].message;
    }
  }
  if (!errors.workers && !(workers >= 1 && workers <= MAX_WORKERS))
    errors.workers = `must be between 1 and ${MAX_WORKERS}`;
  const engine = parseEngineChoice(v.engine);
  if (engine.error) errors.engine = engine.error;
  const custom = isCustom(v);
  if (custom)
    for (const f of WEIGHT_FIELDS())
      if (!errors[f.id] && nums[f.id] < 0) errors[f.id] = 'must be 0 or more (0 leaves the term out)';

  // Each setting at its own config path (the catalogue's): a choice as the form has it, a number
  // only while its field is shown and valid (a field known to be bad stays out: the schema would
  // only repeat the error). Term settings go into the custom mix instead.
  const overrides: Record<string, Record<string, unknown>> = { task: {}, ga: {} };
  for (const f of FIELDS) {
    if (!f.configPath || !Object.hasOwn(overrides, f.configPath[0])) continue;
    let value: string | number | undefined;
    if (f.kind === 'select') value = f.toConfig ? f.toConfig(v[f.id] ?? '') : v[f.id];
    else if (!errors[f.id] && Number.isFinite(nums[f.id])) value = nums[f.id];
    if (value !== undefined) setAt(overrides, f.configPath, value);
  }
  const terms = custom ? customTerms(v, num) : [];
  if (custom) overrides.task.fitness = { terms };
  const { task, ga } = overrides;

  let config: RunConfig | null = null;
  try {
    config = resolveRunConfig({ task, ga });
    // The preset field is informational; a custom mix is labelled as such in run lists.
    if (custom) config = { ...config, task: { ...config.task, preset: CUSTOM } };
  } catch (e) {
    if (!(e instanceof ConfigError)) throw e;
    // An issue of the mix's k-th term belongs to that term's own field, one of the whole mix to the edited weight.
    const mixField = WEIGHT_FIELDS().some((f) => f.id === edited) ? edited : undefined;
    for (const i of e.issues) {
      const k = /^task\.fitness\.terms\[(\d+)\]\.(\w+)/.exec(i.path);
      const term = k && custom ? terms[Number(k[1])] : undefined;
      const own = term && FIELDS.find((f) => f.term?.name === term.term && f.term.key === k![2]);
      const [fieldId, msg] = own
        ? [own.id, i.message]
        : i.path === 'task.fitness.terms' && mixField
          ? [mixField, i.message]
          : routeIssues([i])[0];
      if (!errors[fieldId]) errors[fieldId] = humanIssue(msg);
    }
  }
  const ok = Object.keys(errors).length === 0 && config !== null;
  return { ok, config: ok ? config : null, seed, workers, engine: engine.engine, errors };
}

/**
 * Routes each issue to the field whose path is the longest prefix of the issue's path, as
 * (field id, message) pairs; issues no field owns go to '' with their path.
 */
export function routeIssues(issues: readonly ConfigIssue[]): Array<[string, string]> {
  const out: Array<[string, string]> = [];
  for (const { path, message } of issues) {
    let best: FieldSpec | null = null;
    for (const f of FIELDS) {
      if (
        (path === f.path || path.startsWith(f.path + '.') || path.startsWith(f.path + '[')) &&
        (!best || f.path.length > best.path.length)
      )
        best = f;
    }
    // A path several fields share (the custom term mix) belongs to the first of them (its first weight).
    const id = best ? best.id : '';
    out.push([id, best ? message : `${path}: ${message}`]);
  }
  return out;
}
