/**
 * Fitness terms: pure functions from an episode trace to [0, 1]. The simulator records the
 * trace (samples every `task.sampleSeconds`); the terms never touch the physics engine, so each
 * can be tested on hand-made situations. A task's fitness is the weighted mean of its terms.
 *
 * Only + - * / sqrt min max abs on this path: they are exact in every JS engine.
 */
import { z } from 'zod';
import { STANDING_HEAD_Y, PARTS, PART } from '../body/model.ts';
import { finite } from '../validate.ts';
import { advanceAt, fallFrame, GAIT_FRAME, gaitReport, GF, JUDGE_SECONDS, type GaitTrace } from './gait-report.ts';
import { gaitQuality } from './gait-quality.ts';
import { effortScore, humanGaitScore, labOfTrace } from '../gait/natural.ts';

export type V3 = readonly [number, number, number];

/** The state the terms look at, at one moment of an episode. */
export interface Sample {
  /** Physics step after which it was taken (0 = before the first step). */
  step: number;
  pelvis: V3;
  head: V3;
  footL: V3;
  footR: V3;
  /** Whether each foot touches the ground. */
  contactL: boolean;
  contactR: boolean;
}

export interface Trace {
  /** The state before the first step. */
  initial: Sample;
  /** Samples every task.sampleSeconds, in order; the last one is the final state. */
  samples: Sample[];
  /** The gait report's trace at the control rate, through the judging second (absent: no gait terms). */
  gait?: GaitTrace;
}

/** A zone on the ground: the target or a course's flag. */
interface Zone {
  x: number;
  z: number;
  radius: number;
}

/**
 * What the terms read of a task (a TaskConfig is one). Structural, so that this module never
 * imports task.ts, which composes the terms' schemas into the task's.
 */
export interface TermTask {
  episodeSeconds: number;
  stepHz: number;
  sampleSeconds: number;
  endOnFall: boolean;
  start: { x: number; z: number };
  target: Zone;
  waypoints?: readonly Zone[];
}

export const clamp01 = (x: number) => (x < 0 ? 0 : x > 1 ? 1 : x);

function planarDistance(x: number, z: number, tx: number, tz: number): number {
  const dx = x - tx,
    dz = z - tz;
  return Math.sqrt(dx * dx + dz * dz);
}

function horizontalDistance(a: V3, x: number, z: number): number {
  return planarDistance(a[0], a[2], x, z);
}

/** 1 - d((x, z), target) / d((x0, z0), target), clamped; 0 if (x0, z0) is on the target. */
function reachScore(x0: number, z0: number, x: number, z: number, task: TermTask): number {
  const d0 = planarDistance(x0, z0, task.target.x, task.target.z);
  return d0 > 0 ? clamp01(1 - planarDistance(x, z, task.target.x, task.target.z) / d0) : 0;
}

/**
 * Thesis pathfinding: 1 - d(pelvis, target) / d(start, target), on the ground plane, clamped.
 * `upright`: arriving is not enough, the ragdoll must stay: the score is the lower of the
 * episode's and the judging second's end (the gait trace's last frame), scaled by the share of
 * that time before any fall (none: 1), so a dive into the zone, or walking on through it,
 * earns little.
 */
export function reach(trace: Trace, task: TermTask, mode: 'end' | 'mean', upright = false): number {
  const atEnd = thesisReach(trace, task, mode);
  if (!upright) return atEnd;
  const g = trace.gait;
  if (!g || g.contacts.length === 0) return 0;
  const last = (g.contacts.length - 1) * GAIT_FRAME;
  const after = reachScore(
    g.frames[GF.pelvisX],
    g.frames[GF.pelvisZ],
    g.frames[last + GF.pelvisX],
    g.frames[last + GF.pelvisZ],
    task,
  );
  return Math.min(atEnd, after) * uprightShare(g);
}

/** Share of the episode and its judging second before the head dropped (gait-report.ts); 1 if it never did. */
function uprightShare(g: GaitTrace): number {
  const fall = fallFrame(g);
  if (fall < 0) return 1;
  const total = g.episodeFrames - 1 + Math.round((JUDGE_SECONDS * g.stepHz) / g.every);
  return clamp01(fall / total);
}

/** The thesis's reach: at the last sample ('end') or the mean of the samples every 0.5 s ('mean'). */
function thesisReach(trace: Trace, task: TermTask, mode: 'end' | 'mean'): number {
  const p0 = trace.initial.pelvis;
  const score = (s: Sample) => reachScore(p0[0], p0[2], s.pelvis[0], s.pelvis[2], task);
  const samples = trace.samples;
  if (samples.length === 0) return 0;
  if (mode === 'end') return score(samples[samples.length - 1]);
  // Mean of the samples every 0.5 s (thesis 4.4).
  const every = Math.round(0.5 * task.stepHz);
  let sum = 0,
    n = 0;
  for (const s of samples)
    if (s.step % every === 0) {
      sum += score(s);
      n++;
    }
  return n === 0 ? score(samples[samples.length - 1]) : sum / n;
}

/**
 * Thesis walking v1: mean over samples of head height / standing head height, clamped. `expected`:
 * the samples of a whole episode; one that ended early (endOnFall) scores 0 for those it missed,
 * so falling early never raises a mean.
 */
export function headHeight(trace: Trace, expected = 0): number {
  const s = trace.samples;
  if (s.length === 0) return 0;
  let sum = 0;
  for (const x of s) sum += clamp01(x.head[1] / STANDING_HEAD_Y);
  return sum / Math.max(s.length, expected);
}

/** Height of a foot's centre when it stands flat on the ground. */
const FOOT_REST_Y = PARTS[PART.footL].center[1];
/** How far above rest a foot may be before "feet near the ground" scores 0. */
const FOOT_LIFT_RANGE = 0.4;
/**
 * Head-to-feet horizontal offset: within ALIGN_SLACK counts as aligned (standing upright the head
 * is ~7 cm behind the feet's centres, which sit forward of the ankles), ALIGN_SLACK + ALIGN_RANGE
 * scores 0.
 */
const ALIGN_SLACK = 0.1;
const ALIGN_RANGE = 0.4;

/**
 * One sample of the thesis's refined walking function (4.4), the mean of three parts:
 * - feet near the ground: 1 when both feet rest on it, 0 when they are FOOT_LIFT_RANGE above;
 * - head height, counted only while at least one foot touches the ground;
 * - head above the feet: 1 when the head is (nearly) straight above the feet's midpoint.
 * A sample scores 0 when either foot is above the head (the thesis's jump-and-flip exploit).
 */
export function thesisWalkSample(s: Sample): number {
  if (s.footL[1] > s.head[1] || s.footR[1] > s.head[1]) return 0;
  const lift = (Math.max(0, s.footL[1] - FOOT_REST_Y) + Math.max(0, s.footR[1] - FOOT_REST_Y)) / 2;
  const feet = clamp01(1 - lift / FOOT_LIFT_RANGE);
  const head = s.contactL || s.contactR ? clamp01(s.head[1] / STANDING_HEAD_Y) : 0;
  const mx = (s.footL[0] + s.footR[0]) / 2,
    mz = (s.footL[2] + s.footR[2]) / 2;
  const align = clamp01(1 - Math.max(0, horizontalDistance(s.head, mx, mz) - ALIGN_SLACK) / ALIGN_RANGE);
  return (feet + head + align) / 3;
}

/** The refined walking function's mean over samples; `expected` as for headHeight. */
export function thesisWalk(trace: Trace, expected = 0): number {
  const s = trace.samples;
  if (s.length === 0) return 0;
  let sum = 0;
  for (const x of s) sum += thesisWalkSample(x);
  return sum / Math.max(s.length, expected);
}

/** Samples a whole episode of the task has (every sample interval, and the last step): the mean terms' divisor under endOnFall. */
export function episodeSamples(task: TermTask): number {
  const steps = Math.round(task.episodeSeconds * task.stepHz),
    every = Math.max(1, Math.round(task.sampleSeconds * task.stepHz));
  return Math.floor(steps / every) + (steps % every === 0 ? 0 : 1);
}

/** Head height (relative to standing) below which the ragdoll counts as fallen for `walk`. */
const UPRIGHT_LOW = 0.6;
/** Head height (relative to standing) from which it counts as fully upright. */
const UPRIGHT_HIGH = 0.9;

/**
 * Walking: progress toward the target made while upright. Each sample interval adds the pelvis's
 * advance along the start-to-target direction, weighted by how upright the ragdoll is (head
 * height between UPRIGHT_LOW and UPRIGHT_HIGH of standing maps to 0..1); the sum is divided by
 * the start-to-target distance and clamped. Falling forward earns almost nothing, moving back
 * while upright subtracts, so neither diving nor rocking pays.
 */
export function walk(trace: Trace, task: TermTask): number {
  const p0 = trace.initial.pelvis;
  const dx = task.target.x - p0[0],
    dz = task.target.z - p0[2];
  const d0 = Math.sqrt(dx * dx + dz * dz);
  if (!(d0 > 0)) return 0;
  const ux = dx / d0,
    uz = dz / d0;
  let prev = trace.initial,
    sum = 0;
  for (const s of trace.samples) {
    const upright = clamp01((s.head[1] / STANDING_HEAD_Y - UPRIGHT_LOW) / (UPRIGHT_HIGH - UPRIGHT_LOW));
    sum += upright * ((s.pelvis[0] - prev.pelvis[0]) * ux + (s.pelvis[2] - prev.pelvis[2]) * uz);
    prev = s;
  }
  return clamp01(sum / d0);
}

/** Longest stride the gaitWalk term credits per counted step (m). */
const STRIDE_CREDIT = 0.8;
/** Flight below this share of the time is walking (a heel rising off before the toe lands); above it, running or hopping. */
const FLIGHT_FREE = 0.1;
/** Progress counts up to this long before a fall (the lunge that ends in it does not). */
const FALL_BACKOFF_SECONDS = 0.5;

/**
 * Progress along the start-to-target direction before any fall (up to FALL_BACKOFF_SECONDS
 * before it), capped at STRIDE_CREDIT per counted step: what gaitWalk and robustWalk credit.
 */
function creditedProgress(g: GaitTrace, steps: number): number {
  const end = Math.min(g.episodeFrames, g.contacts.length) - 1;
  const fall = fallFrame(g);
  const upTo =
    fall < 0 ? end : Math.max(0, Math.min(end, fall - Math.round((FALL_BACKOFF_SECONDS * g.stepHz) / g.every)));
  return Math.min(Math.max(0, advanceAt(g, upTo)), steps * STRIDE_CREDIT);
}

/**
 * Walking as the gait report (core/fitness/gait-report.ts) judges it: progress along the start-to-target
 * direction made before any fall (up to FALL_BACKOFF_SECONDS before it), credited at most
 * STRIDE_CREDIT per alternating step, so sliding, lunging or diving earns little; plus the
 * counted steps, plus a small share for staying upright through the judging second; all
 * scaled down by the share of time in flight (hopping and running) once it reaches FLIGHT_FREE.
 * 0.6 * min(1, credited / distance) + 0.3 * min(1, steps / steps goal) + 0.1 * upright, so the
 * value is 1 exactly when a walker meets every goal (the walk preset stops there).
 */
export function gaitWalk(trace: Trace, goal: { distance: number; steps: number }): number {
  const g = trace.gait;
  if (!g || g.contacts.length === 0) return 0;
  const r = gaitReport(g);
  const credited = creditedProgress(g, r.steps);
  // Tenths, so that meeting every goal gives exactly 1 (0.6 + 0.3 + 0.1 does not, in binary).
  const v = (6 * clamp01(credited / goal.distance) + 3 * clamp01(r.steps / goal.steps) + (r.upright ? 1 : 0)) / 10;
  return r.flight < FLIGHT_FREE ? v : v * (1 - r.flight);
}

/** Counted steps per second of episode that earn the robustWalk term's full steps share (42 in 30 s). */
const ROBUST_STEPS_PER_SECOND = 1.4;

/**
 * Walking that goes on, judged strictly and asked to look human: progress before any fall
 * (credited per alternating step, as gaitWalk) against speed x episode length, steps against
 * ROBUST_STEPS_PER_SECOND, upright through the judging second, and a torso near vertical
 * (mean pitch within torsoDegrees / 2 earns it all, 2 x torsoDegrees nothing). A stoop, a dive
 * or a shuffle each cost their share; flight scales all of it down as for gaitWalk.
 * (5 progress + 2 steps + 2 upright + 1 torso) / 10.
 */
export function robustWalk(
  trace: Trace,
  task: { episodeSeconds: number },
  goal: { speed: number; torsoDegrees: number },
): number {
  const g = trace.gait;
  if (!g || g.contacts.length === 0) return 0;
  const r = gaitReport(g);
  const credited = creditedProgress(g, r.steps);
  const progress = clamp01(credited / (goal.speed * task.episodeSeconds));
  const steps = clamp01(r.steps / (ROBUST_STEPS_PER_SECOND * task.episodeSeconds));
  const pitch = Math.abs(gaitQuality(g).torsoPitchMean);
  const torso = r.steps === 0 ? 0 : clamp01(1 - Math.max(0, pitch - goal.torsoDegrees / 2) / (1.5 * goal.torsoDegrees));
  const v = (5 * progress + 2 * steps + 2 * (r.upright ? 1 : 0) + torso) / 10;
  return r.flight < FLIGHT_FREE ? v : v * (1 - r.flight);
}

/**
 * A course (task.waypoints, then the target): the zones the pelvis entered in order before any
 * fall, then the stand at the last (the upright reach score of the target), 0.7 and 0.3 of the
 * value. A zone counts only after the one before it, so cutting a corner past a flag earns
 * nothing for it.
 */
export function course(trace: Trace, task: TermTask): number {
  const g = trace.gait;
  if (!g || g.contacts.length === 0) return 0;
  const zones = [...(task.waypoints ?? []), task.target];
  const fall = fallFrame(g);
  const last = fall < 0 ? g.contacts.length - 1 : fall;
  let reached = 0;
  for (let f = 0; f <= last && reached < zones.length; f++) {
    const z = zones[reached],
      o = f * GAIT_FRAME;
    const dx = g.frames[o + GF.pelvisX] - z.x,
      dz = g.frames[o + GF.pelvisZ] - z.z;
    if (dx * dx + dz * dz < z.radius * z.radius) reached++;
  }
  const stand = reached === zones.length ? reachFromLast(trace, task) : 0;
  return (7 * (reached / zones.length) + 3 * stand) / 10;
}

/** The upright reach of the target measured from the last waypoint (the final leg of a course). */
function reachFromLast(trace: Trace, task: TermTask): number {
  const w = task.waypoints;
  const from = w && w.length > 0 ? w[w.length - 1] : null;
  if (!from) return reach(trace, task, 'end', true);
  const g = trace.gait!;
  const lastF = (g.contacts.length - 1) * GAIT_FRAME;
  const atEnd = trace.samples.length > 0 ? trace.samples[trace.samples.length - 1].pelvis : trace.initial.pelvis;
  const end = reachScore(from.x, from.z, atEnd[0], atEnd[2], task);
  const after = reachScore(from.x, from.z, g.frames[lastF + GF.pelvisX], g.frames[lastF + GF.pelvisZ], task);
  return Math.min(end, after) * uprightShare(g);
}

/** What a term needs beyond the samples' positions; the task's checks and the simulator ask the entries. */
export interface TermNeeds {
  /** The target at least 0.1 m from the start (the term measures toward it). */
  readonly target?: boolean;
  /** Foot contacts in each sample (a narrow-phase query per sample, made only then). */
  readonly contacts?: boolean;
  /** The gait report's trace (trace.gait); a trace rebuilt from poses rebuilds it only then. */
  readonly gaitTrace?: boolean;
  /** The gait lab's frames in the gait trace (trace.gait.lab: every part's pose and the motor targets). */
  readonly gaitLab?: boolean;
}

/** A problem a term finds with the task it is in: the path from the task's root and one line. */
export interface TermIssue {
  readonly path: readonly (string | number)[];
  readonly message: string;
}

/**
 * A fitness term, one entry that owns everything about itself: its settings' schema (`term` its
 * name, `weight` its share), what it measures (for help texts), what it needs recorded, its
 * checks on the task around it and its value for a trace, in [0, 1].
 */
export interface TermSpec<T extends { term: string; weight: number }> {
  readonly description: string;
  needs?(term: T): TermNeeds;
  validate?(term: T, task: TermTask): readonly TermIssue[];
  value(term: T, trace: Trace, task: TermTask): number;
}

type TermShape = { term: z.ZodLiteral<string>; weight: z.ZodNumber };
type TermEntry<S extends z.ZodObject<TermShape>> = TermSpec<z.infer<S>> & { readonly schema: S };

/** An entry from its schema and the rest (the callbacks typed by the schema). */
function defineTerm<S extends z.ZodObject<TermShape>>(schema: S, spec: TermSpec<z.infer<S>>): TermEntry<S> {
  return { schema, ...spec };
}

const weight = () => finite().min(0);
/** The terms that measure toward the target: it must lie somewhere else than the start. */
const towardTarget = (): TermNeeds => ({ target: true });

/**
 * Every fitness term by name (`{ term: name, weight, ... }` in a task). Adding one: an entry here
 * (and its golden vectors if a preset uses it); the task schema, the CLI and the page read the
 * rest from it.
 */
export const TERMS = {
  reach: defineTerm(
    z
      .object({
        term: z.literal('reach'),
        weight: weight(),
        /** 'end': distance at the end of the episode; 'mean': mean of samples every 0.5 s. */
        mode: z.enum(['end', 'mean']).default('end'),
        /**
         * true: the ragdoll has to stay: the score is the lower of the values at the episode's end
         * and at the end of the judging second after it, times the share of that time before a fall
         * (head below 60 % of its standing height), so a dive into the zone or walking on through it
         * earns little and arriving to stand there earns all. Absent or false (the thesis's): the
         * distance alone.
         */
        upright: z.boolean().optional(),
      })
      .strict(),
    {
      description:
        "pelvis distance to the target zone, relative to the start (thesis pathfinding); with upright, the lower of the values at the episode's end and a second later, scaled by the time before any fall",
      needs: (t) => ({ target: true, gaitTrace: t.upright === true }),
      // 'mean' reads the samples every 0.5 s: there must be one there.
      validate: (t, task) => {
        const half = 0.5 * task.stepHz,
          ss = Math.round(task.sampleSeconds * task.stepHz);
        return t.mode === 'mean' && (Math.abs(half - Math.round(half)) > 1e-9 || Math.round(half) % ss !== 0)
          ? [
              {
                path: ['sampleSeconds'],
                message:
                  'reach with mode "mean" samples every 0.5 s: sampleSeconds must divide 0.5 s and 0.5 s must be a whole number of steps',
              },
            ]
          : [];
      },
      value: (t, trace, task) => reach(trace, task, t.mode, t.upright === true),
    },
  ),
  headHeight: defineTerm(z.object({ term: z.literal('headHeight'), weight: weight() }).strict(), {
    description: 'mean head height relative to standing (thesis walking v1)',
    value: (_t, trace, task) => headHeight(trace, task.endOnFall ? episodeSamples(task) : 0),
  }),
  thesisWalk: defineTerm(z.object({ term: z.literal('thesisWalk'), weight: weight() }).strict(), {
    description:
      'feet on the ground, head up while a foot touches, head above feet, 0 when feet above head (thesis walking, refined)',
    needs: () => ({ contacts: true }),
    value: (_t, trace, task) => thesisWalk(trace, task.endOnFall ? episodeSamples(task) : 0),
  }),
  walk: defineTerm(z.object({ term: z.literal('walk'), weight: weight() }).strict(), {
    description: 'progress toward the target made while upright (falling forward earns nothing)',
    needs: towardTarget,
    value: (_t, trace, task) => walk(trace, task),
  }),
  gaitWalk: defineTerm(
    z
      .object({
        term: z.literal('gaitWalk'),
        weight: weight(),
        /** Metres of credited progress for the full distance share. */
        distance: finite().min(0.1).max(1000).default(5),
        /** Alternating steps for the full steps share. */
        steps: z.number().int().min(1).max(10000).default(10),
      })
      .strict(),
    {
      description:
        'walking as the gait report judges it: progress before any fall, credited per alternating step, steps, upright through an extra second, less flight',
      needs: () => ({ target: true, gaitTrace: true }),
      value: (t, trace) => gaitWalk(trace, t),
    },
  ),
  robustWalk: defineTerm(
    z
      .object({
        term: z.literal('robustWalk'),
        weight: weight(),
        /** Walking speed (m/s) whose distance over the episode earns the full progress share. */
        speed: finite().min(0.1).max(3).default(1.2),
        /** Mean torso pitch (degrees from vertical) that still earns the full posture share; twice it earns none. */
        torsoDegrees: finite().min(1).max(45).default(10),
      })
      .strict(),
    {
      description:
        'walking that goes on: progress before any fall against a target speed, steps, upright through an extra second, an upright torso, less flight',
      needs: () => ({ target: true, gaitTrace: true }),
      value: (t, trace, task) => robustWalk(trace, task, t),
    },
  ),
  humanGait: defineTerm(z.object({ term: z.literal('humanGait'), weight: weight() }).strict(), {
    description:
      'closeness to human walking (the gait lab): hip, knee and ankle curves against the human means, trunk lean, speed, cadence, step length, double support, arm swing against the legs',
    needs: () => ({ target: true, gaitTrace: true, gaitLab: true }),
    value: (_t, trace) => humanGaitScore(labOfTrace(trace.gait)),
  }),
  effort: defineTerm(
    z
      .object({
        term: z.literal('effort'),
        weight: weight(),
        /** Mechanical cost of transport (positive joint work / (m g distance)) that earns nothing; none earns 1. */
        cotZero: finite().min(0.01).max(100).default(2),
      })
      .strict(),
    {
      description:
        'little effort: 1 - mechanical cost of transport (positive joint work of the motors / (m g distance)) / cotZero, over the steady gait cycles',
      needs: () => ({ target: true, gaitTrace: true, gaitLab: true }),
      value: (t, trace) => effortScore(labOfTrace(trace.gait), t.cotZero),
    },
  ),
  course: defineTerm(z.object({ term: z.literal('course'), weight: weight() }).strict(), {
    description:
      'a course of flags (waypoints, then the target): zones entered in order before any fall, then standing at the last',
    needs: () => ({ gaitTrace: true }),
    value: (_t, trace, task) => course(trace, task),
  }),
};

type TermSchemaOf<K extends keyof typeof TERMS> = (typeof TERMS)[K]['schema'];
type AnyTermSchema = TermSchemaOf<keyof typeof TERMS>;
/** One schema per fitness term, from the entries above. */
export const TermSchema = z.discriminatedUnion(
  'term',
  Object.values(TERMS).map((e) => e.schema) as [AnyTermSchema, ...AnyTermSchema[]],
);
export type TermConfig = z.infer<typeof TermSchema>;
export type TermName = TermConfig['term'];
export type TermValues = Partial<Record<TermName, number>>;

export const TERM_NAMES = Object.keys(TERMS) as readonly TermName[];
export const TERM_DESCRIPTIONS = Object.fromEntries(TERM_NAMES.map((n) => [n, TERMS[n].description])) as Readonly<
  Record<TermName, string>
>;

function spec(term: TermConfig): TermSpec<TermConfig> {
  return TERMS[term.term] as unknown as TermSpec<TermConfig>;
}

/** Which of the task's terms need `what` (in order). */
export function termsNeeding(task: { fitness: { terms: readonly TermConfig[] } }, what: keyof TermNeeds): TermName[] {
  return task.fitness.terms.filter((t) => spec(t).needs?.(t)[what] === true).map((t) => t.term);
}

/** Whether any term of the task needs `what` (the simulator records contacts and the gait trace only then). */
export function termsNeed(task: { fitness: { terms: readonly TermConfig[] } }, what: keyof TermNeeds): boolean {
  return termsNeeding(task, what).length > 0;
}

/** Whether any term of the task reads the gait report's trace. */
export function usesGaitTrace(task: { fitness: { terms: readonly TermConfig[] } }): boolean {
  return termsNeed(task, 'gaitTrace');
}

/** Every term's own problems with the task and the needs its terms share, paths from the task's root. */
export function termIssues(task: TermTask & { fitness: { terms: readonly TermConfig[] } }): TermIssue[] {
  const out: TermIssue[] = [];
  const dx = task.target.x - task.start.x,
    dz = task.target.z - task.start.z;
  const toward = termsNeeding(task, 'target');
  if (toward.length > 0 && dx * dx + dz * dz < 0.01)
    out.push({
      path: ['target'],
      message: `the ${toward.join(', ')} term needs the target at least 0.1 m from the start`,
    });
  for (const t of task.fitness.terms) out.push(...(spec(t).validate?.(t, task) ?? []));
  return out;
}

/** The task's term of this name, typed as its entry's settings (undefined: the task has none). */
export function findTerm<K extends TermName>(
  terms: readonly TermConfig[],
  name: K,
): Extract<TermConfig, { term: K }> | undefined {
  return terms.find((t): t is Extract<TermConfig, { term: K }> => t.term === name);
}

export function termValue(term: TermConfig, trace: Trace, task: TermTask): number {
  return spec(term).value(term, trace, task);
}

/** Every term of the task and their weighted mean. */
export function scoreTrace(
  trace: Trace,
  task: TermTask & { fitness: { terms: readonly TermConfig[] } },
): { fitness: number; terms: TermValues } {
  const terms: TermValues = {};
  let sum = 0,
    wsum = 0;
  for (const t of task.fitness.terms) {
    const v = termValue(t, trace, task);
    terms[t.term] = v;
    sum += t.weight * v;
    wsum += t.weight;
  }
  return { fitness: wsum > 0 ? sum / wsum : 0, terms };
}
