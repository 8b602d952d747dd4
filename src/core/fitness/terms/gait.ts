/** The terms the gait report judges: walking credited per alternating step, and walking that goes on. */
import { z } from 'zod';
import { finite } from '../../validate.ts';
import { gaitQuality } from '../gait-quality.ts';
import { advanceAt, fallFrame, gaitReport, type GaitTrace } from '../gait-report.ts';
import { defineTerm, weight } from '../term-entry.ts';
import { clamp01, type Trace } from '../trace.ts';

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

export const gaitWalkTerm = defineTerm(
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
);

export const robustWalkTerm = defineTerm(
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
);
