/**
 * The task config: everything that shapes a candidate's result besides its genome (scene,
 * physics, episode, encoding, fitness). A fitness is a pure function of
 * (genome, task config, engine build, app version); nothing else may influence it.
 *
 * `resolveTask(partial)` = defaults + preset + overrides, validated. Every invariant is checked
 * there once, so the rest of the code can trust a TaskConfig.
 */
import { z } from 'zod';
import { EncodingSchema, ENCODINGS, type EncodingConfig } from './control/encodings.ts';
import { GaitSchema, SolverSchema, type GaitConfig, type SolverConfig } from './control/schema.ts';
import { ConfigError, finite, toIssues, type ConfigIssue } from './validate.ts';
import { GroundSchema } from './scenario/ground.ts';
import { PushesSchema } from './scenario/pushes.ts';
import { termIssues, TermSchema, type TermConfig } from './fitness/terms.ts';

export { ConfigError, finite };
// The encoding's and the solver's schemas live with the encodings (control/): re-exported for the
// rest of the code, which knows them as parts of a task.
export { EncodingSchema, GaitSchema, SolverSchema };
export type { EncodingConfig, GaitConfig, SolverConfig };

// Each fitness term's schema lives in its entry (fitness/terms.ts): re-exported as a part of a task.
export { TermSchema };
export type { TermConfig };

const xz = z.object({ x: finite(), z: finite() }).strict();
const TargetSchema = z.object({ x: finite(), z: finite(), radius: finite().min(0.05).max(100) }).strict();

/** One scenario of a task: a name and the fields it replaces (each validated as the task's own). */
export const ScenarioSchema = z
  .object({
    name: z.string().min(1).max(64),
    episodeSeconds: finite().min(0.25).max(120).optional(),
    pushes: PushesSchema.optional(),
    ground: GroundSchema.optional(),
    target: TargetSchema.optional(),
    waypoints: z.array(TargetSchema).min(1).max(16).optional(),
  })
  .strict();
export type ScenarioConfig = z.infer<typeof ScenarioSchema>;

export const TaskSchema = z
  .object({
    /** Preset this task came from (informational; the fields below are what counts). */
    preset: z.string().max(64),
    episodeSeconds: finite().min(0.25).max(120),
    stepHz: z.number().int().min(30).max(480),
    solverIterations: z.number().int().min(1).max(64),
    solver: SolverSchema.optional(),
    gravity: finite().min(-100).max(0),
    groundFriction: finite().min(0).max(10),
    /** Where the pelvis starts (the start zone's centre), on the ground plane. */
    start: xz,
    /** The target zone's centre and radius. */
    target: TargetSchema,
    /**
     * A course: zones to pass through in order before the target (the balance controller heads
     * for the first one not yet reached; the course term scores them). Absent: straight to the target.
     */
    waypoints: z.array(TargetSchema).min(1).max(16).optional(),
    /** A part farther than this from the start (or below -1 m) ends the episode as a failure. */
    arenaRadius: finite().min(2).max(10000),
    /** Seconds between fitness samples (thesis: 0.25 s for walking). */
    sampleSeconds: finite()
      .min(1 / 480)
      .max(10),
    encoding: EncodingSchema,
    /**
     * Early termination: the episode ends at the first gait frame (core/fitness/gait-report.ts) with the
     * head below 60 % of its standing height; the fitness is what the trace earned until then.
     */
    endOnFall: z.boolean().default(false),
    fitness: z.object({ terms: z.array(TermSchema).min(1).max(16) }).strict(),
    /** Forces on the parts during the episode (core/scenario/pushes.ts); absent or []: none. */
    pushes: PushesSchema.optional(),
    /** The ground (core/scenario/ground.ts); absent: flat, as every task before this field. */
    ground: GroundSchema.optional(),
    /**
     * Several episodes per candidate, each the task with these fields replaced
     * (core/scenario/scenarios.ts); the fitness aggregates theirs. Absent: one episode.
     */
    scenarios: z.array(ScenarioSchema).min(1).max(8).optional(),
    /** How the scenarios' fitnesses combine: the worst ('min', the default) or the mean. */
    aggregate: z.enum(['min', 'mean']).optional(),
    /**
     * The scenarios after the first are simulated only when the first scores at least this; below
     * it they score 0 without being simulated (a candidate that falls at once is not tried on the
     * slope). Absent: every scenario is simulated.
     */
    scenarioGate: finite().min(0).max(1).optional(),
  })
  .strict()
  .superRefine((t, ctx) => {
    const steps = t.episodeSeconds * t.stepHz;
    if (Math.abs(steps - Math.round(steps)) > 1e-9)
      ctx.addIssue({
        code: 'custom',
        path: ['episodeSeconds'],
        message: `episodeSeconds * stepHz must be a whole number of steps (got ${steps})`,
      });
    const ss = t.sampleSeconds * t.stepHz;
    if (Math.abs(ss - Math.round(ss)) > 1e-9)
      ctx.addIssue({
        code: 'custom',
        path: ['sampleSeconds'],
        message: `sampleSeconds * stepHz must be a whole number of steps (got ${ss})`,
      });
    if (t.fitness.terms.every((x) => x.weight === 0))
      ctx.addIssue({ code: 'custom', path: ['fitness', 'terms'], message: 'at least one term needs a weight above 0' });
    // Each term checks the task around it (fitness/terms.ts: what it needs, its own rules).
    for (const issue of termIssues(t)) ctx.addIssue({ code: 'custom', path: [...issue.path], message: issue.message });
    const names = new Set<string>();
    t.scenarios?.forEach((sc, i) => {
      if (names.has(sc.name))
        ctx.addIssue({
          code: 'custom',
          path: ['scenarios', i, 'name'],
          message: `scenario "${sc.name}" appears twice; names must differ`,
        });
      names.add(sc.name);
      const len = (sc.episodeSeconds ?? t.episodeSeconds) * t.stepHz;
      if (Math.abs(len - Math.round(len)) > 1e-9)
        ctx.addIssue({
          code: 'custom',
          path: ['scenarios', i, 'episodeSeconds'],
          message: `episodeSeconds * stepHz must be a whole number of steps (got ${len})`,
        });
    });
    const seen = new Set<string>();
    t.fitness.terms.forEach((x, i) => {
      if (seen.has(x.term))
        ctx.addIssue({
          code: 'custom',
          path: ['fitness', 'terms', i, 'term'],
          message: `term "${x.term}" appears twice; give it one weight`,
        });
      seen.add(x.term);
    });
  });
/**
 * A run's one genome serves every scenario, so an open-loop genome sized by the episode (one
 * gene per holdSteps steps) cannot serve a scenario of another length: its episode would end in
 * a genome-length error at the first candidate that passes the gate. Checked for runs
 * (search/config.ts resolveRunConfig), not in the task schema, so that a stored task such as
 * the golden vectors' (every encoding under every preset, gated out before such a scenario)
 * still loads and replays.
 */
export function scenarioGenomeIssues(t: TaskConfig, where = 'task'): ConfigIssue[] {
  if (!t.scenarios || !genesFollowEpisode(t)) return [];
  const out: ConfigIssue[] = [];
  t.scenarios.forEach((sc, i) => {
    if (sc.episodeSeconds === undefined || geneSpan(t, sc.episodeSeconds) === geneSpan(t, t.episodeSeconds)) return;
    out.push({
      path: `${where}.scenarios[${i}].episodeSeconds`,
      message: `scenario "${sc.name}" lasts ${sc.episodeSeconds} s but the ${t.encoding.name} encoding's genome holds one gene per ${t.encoding.holdSteps} steps of the task's ${t.episodeSeconds} s: give the scenario the task's episodeSeconds, or set encoding.cycleGenes`,
    });
  });
  return out;
}

/** Whether the genome's length follows the episode's (an encoding without its own gene count, cycleGenes 0). */
function genesFollowEpisode(t: { encoding: { name: string; cycleGenes?: number } }): boolean {
  const enc = ENCODINGS[t.encoding.name as keyof typeof ENCODINGS] as { genes?: unknown } | undefined;
  return enc !== undefined && enc.genes === undefined && !(t.encoding.cycleGenes! > 0);
}

/** Genes an episode of this length needs (encodings.ts geneCount without cycleGenes). */
function geneSpan(t: { stepHz: number; encoding: { holdSteps?: number } }, seconds: number): number {
  return Math.ceil(Math.round(seconds * t.stepHz) / (t.encoding.holdSteps ?? 1));
}

/** A validated task; its encoding read through EncodingConfig (every entry's own settings optional). */
export type TaskConfig = Omit<z.infer<typeof TaskSchema>, 'encoding'> & { encoding: EncodingConfig };

export function defaultTask(): TaskConfig {
  const encoding: EncodingConfig = {
    name: 'torque',
    holdSteps: 1,
    cycleGenes: 0,
    torqueReaction: true,
    torqueScale: 1,
    forceScale: 0.5,
    pushOffScale: 1,
  };
  return {
    preset: 'reach',
    episodeSeconds: 10,
    stepHz: 60,
    // The encoding's; resolveTask gives each encoding its own unless a preset or the caller sets it.
    solverIterations: ENCODINGS[encoding.name].solverIterations,
    solver: { ...ENCODINGS[encoding.name].solver! },
    gravity: -9.81,
    groundFriction: 0.9,
    start: { x: 0, z: 0 },
    target: { x: 4, z: 0, radius: 0.5 },
    arenaRadius: 100,
    sampleSeconds: 0.25,
    encoding,
    endOnFall: false,
    fitness: { terms: [{ term: 'reach', weight: 1, mode: 'end' }] },
  };
}

/**
 * The task presets, each one entry that owns everything about itself: a line saying what it asks
 * for (the page's picker and the CLI's help; its numbers read from the resolved task), its task
 * overrides (applied on top of defaultTask()) and its search settings (applied on top of the GA's
 * and the encoding's defaults by resolveRunConfig, which validates them: a misspelt setting is a
 * ConfigError naming the field). Adding a preset is adding an entry here, plus its golden vectors
 * (DEVELOPERS.md).
 */
export interface TaskPreset {
  readonly description: (task: TaskConfig) => string;
  readonly task: DeepPartial<TaskConfig>;
  /** Overrides of the run's GA settings (search/config.ts GaConfig), where the run sets none. */
  readonly ga?: Readonly<Record<string, unknown>>;
}

const ahead = (t: TaskConfig) => `${Math.hypot(t.target.x - t.start.x, t.target.z - t.start.z)} m ahead`;

/** examples/walker.json's best genome (the walk preset, seed 2): where robust-walk starts. */
const WALKER_GENOME =
  'aY/+vnBTC77fsWO93vEJv1fVEz+L/OG9Wy4MPy7ziz5JNmU9L69WPCG5k77pjeU9ToFPP+kU+j7Q9cA9p+DjPfDb4D6WGTa/5p0BP7V1ij6pgig9x8qxPrR5Wj+JYCg+xuLnPr5Fcj4bZh4+UPqjvOdLWz9ChYK+Rmb/vY53mz4Ux74+lmGpPQ==';

/** examples/robust-walker.json's best genome (the robust-walk preset, seed 1): where walk-natural starts. */
const ROBUST_WALKER_GENOME =
  'J0xAvgD++jucDYO+/aMdv7aLHD85z2Y9QTJYPy/HvT59mAu+pw84Pv1QZ74XjZo+mOwUP+DiSz/RU6k8Zj5nPq0d2j6Os0m/p3IgP2thab5Tfdq87tW7Pj2Ntj6M5bM+xONOPqZ5Zb2aN9G9SveMvgAAgD9sGKe+0QybvZ9skT7fgMY+g2mKPg==';

export const PRESETS: Readonly<Record<string, TaskPreset>> = {
  // Walk to the target zone and stay there: the balance controller stands once a touchdown lands
  // within 0.2 m of it; reach counts only what is still there, on its feet, a second after the
  // episode; episodes end at a fall. The thesis's version: --encoding torque with a plain reach
  // term (docs/tasks.md).
  reach: {
    description: (t) =>
      `the balance controller walks to the target zone ${ahead(t)} and stands there, judged a second after the episode; an episode ends at a fall`,
    task: {
      preset: 'reach',
      // 0.5 m/s: a walker that arrives slowly lands its feet under it and stands (at the walk's
      // 0.8-1.2 m/s the stand after arriving fell within 2-4 s on most seeds). Standing begins at
      // a touchdown within 0.2 m of the flag's centre, the distance the reach term's 0.95 allows
      // (4 m ahead): from 0.3 m a stand could settle 0.21 m away and score 0.947 (seed 9101).
      encoding: { name: 'balance', standRadius: 0.2, targetSpeed: 0.5 },
      endOnFall: true,
      fitness: { terms: [{ term: 'reach', weight: 1, mode: 'end', upright: true }] },
    },
    // Four islands of 16 around the shipped walker (examples/walker.json's best), which already
    // walks: from random genomes the best reached 0.95 (within 0.2 m of the flag, standing
    // through the judging second) on 1 of 11 seeds (0.47-0.97).
    ga: { population: 64, islands: { count: 4 }, init: { genome: WALKER_GENOME, spread: 0.05 } },
  },
  stand: {
    description: () => 'keep the head high (thesis walking v1)',
    task: { preset: 'stand', fitness: { terms: [{ term: 'headHeight', weight: 1 }] } },
  },
  // The thesis's refined walking function on a controller that balances: the closed-loop gait
  // encoding with the ankle reflex (as stand-balance). The balance encoding, evolved on this
  // term alone, stayed near 0.35 (it has to learn to walk before it can stand).
  'walk-thesis': {
    description: () => "the thesis's refined walking function",
    task: {
      preset: 'walk-thesis',
      encoding: {
        name: 'gait',
        gait: { genes: 4, feedbackSteps: 2, ankleGain: 4, hipGain: 0, stepGain: 0, damping: 0.1 },
      },
      fitness: { terms: [{ term: 'thesisWalk', weight: 1 }] },
    },
  },
  // Walking, judged strictly (core/fitness/gait-report.ts): the balance controller, scored by the
  // gaitWalk term (progress before any fall, credited per alternating step), and episodes end at
  // a fall. The target lies far ahead so the heading control never turns back within 11 s.
  walk: {
    description: (t) =>
      `the balance controller walks toward a target ${ahead(t)}, judged strictly: alternating steps, upright through an extra second; an episode ends at a fall`,
    task: {
      preset: 'walk',
      target: { x: 10, z: 0, radius: 0.5 },
      encoding: { name: 'balance' },
      endOnFall: true,
      fitness: { terms: [{ term: 'gaitWalk', weight: 1, distance: 5, steps: 10 }] },
    },
    // Sized to finish within 30 minutes on 2 cores, and to stop as soon as a walker meets every
    // target (gaitWalk = 1 only then).
    ga: { population: 32, generations: 200, stop: { targetFitness: 1 } },
  },
  // Walking that goes on (Wang, Fleet, Hertzmann 2009: one controller scored over perturbed
  // episodes): the balance controller at a target speed of 1.0 m/s, scored by robustWalk (full
  // progress at 1.2 m/s) over three scenarios, the mean of their values: 30 s on flat ground with
  // eight 250 N pushes to the pelvis, 20 s up a 5 degree slope, 20 s over 3 cm bumps (four pushes
  // from one seed, seed 1's first run, survived them but only 1 of 7 unseen sets of four: eight
  // give the GA more directions in the same episode). A candidate
  // that scores below 0.25 on the first is not tried on the others. The target lies 100 m ahead:
  // never reached.
  'robust-walk': {
    description: (t) =>
      `the balance controller walks on, ${t.episodeSeconds} s at ${t.encoding.targetSpeed} m/s, pushed, uphill and over bumps (${t.scenarios?.length ?? 1} scenarios), torso upright`,
    task: {
      preset: 'robust-walk',
      episodeSeconds: 30,
      target: { x: 100, z: 0, radius: 0.5 },
      encoding: { name: 'balance', targetSpeed: 1.0 },
      endOnFall: true,
      fitness: { terms: [{ term: 'robustWalk', weight: 1, speed: 1.2, torsoDegrees: 10 }] },
      scenarios: [
        {
          name: 'pushed',
          pushes: { seed: 1, count: 8, newtons: 250, seconds: 0.2, parts: ['pelvis'], from: 2, to: 28 },
        },
        { name: 'uphill', episodeSeconds: 20, ground: { kind: 'slope', degrees: 5 } },
        { name: 'bumps', episodeSeconds: 20, ground: { kind: 'bumps', amplitude: 0.03, wavelength: 0.8, seed: 1 } },
      ],
      aggregate: 'mean',
      scenarioGate: 0.25,
    },
    // Up to 70 simulated seconds per candidate: 24 a generation, stopping at a value only a walker
    // that meets every goal of every scenario reaches. Starts from a walker (examples/walker.json's
    // best, found by the walk preset in about a minute): from random genomes the scenarios' 30 s and
    // 20 s episodes gave no signal in 80 generations (best 0.038, seed 1: every candidate fell within 3 s).
    ga: {
      population: 24,
      generations: 40,
      stop: { targetFitness: 0.97 },
      init: { genome: WALKER_GENOME, spread: 0.05 },
    },
  },
  // A course of flags: 3 m ahead, then 45 degrees left, 45 degrees left again, then 135 degrees
  // right to the last flag, where it stands (standRadius) until the episode's end and a second
  // after. The capture controller's nominal genome walks it at 0.8 m/s in about 24 s; 40 s makes
  // the stand there last 16 s (at 25 s the balance controller's best fell 1.5 s after its
  // judging second).
  course: {
    description: (t) =>
      `the capture controller walks through ${t.waypoints?.length ?? 0} flags with turns of 45-135 degrees, to the last, and stands there`,
    task: {
      preset: 'course',
      episodeSeconds: 40,
      target: { x: 7.5, z: 2.5, radius: 0.5 },
      waypoints: [
        { x: 3, z: 0, radius: 0.6 },
        { x: 5, z: 2, radius: 0.6 },
        { x: 5, z: 5, radius: 0.6 },
      ],
      encoding: { name: 'capture', standRadius: 0.3, targetSpeed: 0.8 },
      endOnFall: true,
      fitness: { terms: [{ term: 'course', weight: 1 }] },
    },
    ga: { population: 32, generations: 30 },
  },
  // Standing that lasts, on the capture controller (core/control/capture.ts), which stands by
  // construction and steps when the capture point leaves the feet: scored by head height over
  // 30 s unpushed and 30 s with four 150 N pushes from evenly spread directions, the mean of the
  // two; episodes end at a fall. A stand that lasts a second past the episode earns no more than
  // one that falls then: the score is the whole episode's mean. examples/stand-still.json is the
  // balance encoding's version of the same (it falls within 11-15 s).
  // Walking that looks human (the gait lab, core/gait): the strict rules of robustWalk (progress
  // before any fall credited per alternating step, steps, upright through the judging second,
  // torso within 8 degrees) at 1.3 m/s, plus closeness to human walking (humanGait: hip, knee and
  // ankle curves against the human means, trunk, speed, cadence, step length, double support, arm
  // swing) and little effort (effort: the motors' mechanical cost of transport), as Wang, Fleet and
  // Hertzmann (2009) made optimised SIMBICON gaits natural. 10 s on flat ground; episodes end at a
  // fall. From the shipped robust walker, which already walks at 1.25 m/s for 30 s (cost of
  // transport 0.97, steps 0.54 m at 132 a minute).
  'walk-natural': {
    description: (t) =>
      `the balance controller walks ${t.episodeSeconds} s at ${t.encoding.targetSpeed} m/s like a person: strict gait rules, joint curves near human ones, little effort`,
    task: {
      preset: 'walk-natural',
      episodeSeconds: 10,
      target: { x: 100, z: 0, radius: 0.5 },
      encoding: { name: 'balance', targetSpeed: 1.3 },
      endOnFall: true,
      fitness: {
        terms: [
          { term: 'robustWalk', weight: 2, speed: 1.3, torsoDegrees: 8 },
          { term: 'humanGait', weight: 2 },
          { term: 'effort', weight: 1, cotZero: 2 },
        ],
      },
    },
    // 16 x 40 around it, in small steps (spread and mutation sigma 0.03 instead of the balance
    // encoding's 0.08): mutations of a tuned gait mostly fall (docs/walking.md, the CMA-ES
    // refinement), and a first version at spread 0.05 and sigma 0.08 was still below its
    // starting walker after 12 generations. About 640 episodes of up to 11 s.
    ga: {
      population: 16,
      generations: 40,
      mutation: { kind: 'gaussian', rate: 1, sigma: 0.03 },
      init: { genome: ROBUST_WALKER_GENOME, spread: 0.03 },
    },
  },
  'stand-still': {
    description: (t) =>
      `the capture controller stands in place ${t.episodeSeconds} s, unpushed and pushed (${t.scenarios?.length ?? 1} scenarios), head high`,
    task: {
      preset: 'stand-still',
      episodeSeconds: 30,
      encoding: { name: 'capture', standRadius: 1000 },
      endOnFall: true,
      fitness: { terms: [{ term: 'headHeight', weight: 1 }] },
      scenarios: [
        { name: 'still' },
        {
          name: 'pushed',
          pushes: { seed: 1, count: 4, newtons: 150, seconds: 0.2, parts: ['pelvis'], from: 3, to: 27, even: true },
        },
      ],
      aggregate: 'mean',
    },
    ga: { population: 16, generations: 10 },
  },
  // The thesis's walking v1 (head height) with the closed-loop gait encoding: ankle reflexes
  // against the lean over the feet, 4 mirrored keyframes. Reaches ~0.99 within a few
  // generations where open-loop encodings fall.
  'stand-balance': {
    description: () => "the thesis's walking v1 (head height) with the closed-loop gait encoding: ankle reflexes",
    task: {
      preset: 'stand-balance',
      encoding: {
        name: 'gait',
        gait: { genes: 4, feedbackSteps: 2, ankleGain: 4, hipGain: 0, stepGain: 0, damping: 0.1 },
      },
      fitness: { terms: [{ term: 'headHeight', weight: 1 }] },
    },
  },
};
export const PRESET_NAMES = Object.keys(PRESETS);

export type DeepPartial<T> = T extends readonly (infer U)[]
  ? U[]
  : T extends object
    ? { [K in keyof T]?: DeepPartial<T[K]> }
    : T;

/** Merges plain objects; arrays and scalars in `over` replace those in `base`. */
export function deepMerge<T>(base: T, over: unknown): T {
  if (over === undefined) return base;
  if (!isPlainObject(base) || !isPlainObject(over)) return over as T;
  const out: Record<string, unknown> = { ...base };
  for (const [k, v] of Object.entries(over)) {
    // A config file is user input: never let "__proto__" reach an object's prototype.
    if (k === '__proto__' || k === 'constructor' || k === 'prototype') continue;
    out[k] = Object.hasOwn(out, k) ? deepMerge(out[k], v) : v;
  }
  return out as T;
}

function isPlainObject(x: unknown): x is Record<string, unknown> {
  return typeof x === 'object' && x !== null && !Array.isArray(x);
}

/**
 * Defaults, then the named preset (`overrides.preset`, default "reach"), then the overrides;
 * validated. Throws ConfigError naming each bad field, e.g. `task.encoding.holdSteps: ...`.
 */
export function resolveTask(overrides: unknown = {}, where = 'task'): TaskConfig {
  const presetName = isPlainObject(overrides) && typeof overrides.preset === 'string' ? overrides.preset : 'reach';
  const preset = Object.hasOwn(PRESETS, presetName) ? PRESETS[presetName].task : undefined;
  if (!preset)
    throw new ConfigError([
      { path: `${where}.preset`, message: `unknown preset "${presetName}" (known: ${PRESET_NAMES.join(', ')})` },
    ]);
  const merged = deepMerge(deepMerge(defaultTask(), preset), overrides);
  // Solver settings follow the encoding unless the preset or the caller set them.
  const explicit = (key: 'solverIterations' | 'solver') =>
    [preset, overrides].some((o) => isPlainObject(o) && o[key] !== undefined);
  const enc =
    isPlainObject(merged) &&
    isPlainObject(merged.encoding) &&
    typeof merged.encoding.name === 'string' &&
    Object.hasOwn(ENCODINGS, merged.encoding.name)
      ? ENCODINGS[merged.encoding.name]
      : undefined;
  if (enc && !explicit('solverIterations')) merged.solverIterations = enc.solverIterations;
  if (enc && !explicit('solver')) {
    if (enc.solver) merged.solver = { ...enc.solver };
    else delete merged.solver;
  }
  // An encoding's own settings (a gait block, a stand radius) belong to it: the defaults' and the
  // preset's do not follow a change of encoding. The caller's stay, to be refused by name.
  if (enc && isPlainObject(merged.encoding)) {
    const given = isPlainObject(overrides) && isPlainObject(overrides.encoding) ? overrides.encoding : {};
    const e: Record<string, unknown> = merged.encoding;
    for (const k of Object.keys(e)) if (!Object.hasOwn(enc.schema.shape, k) && !Object.hasOwn(given, k)) delete e[k];
  }
  return parseTask(merged, where);
}

/** Validates a complete task config (as stored in a run file). */
export function parseTask(x: unknown, where = 'task'): TaskConfig {
  const r = TaskSchema.safeParse(x);
  if (!r.success) throw new ConfigError(toIssues(r.error.issues, where));
  return r.data;
}
