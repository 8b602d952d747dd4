/**
 * The push sweep's pure parts: the push directions, the gait phases read off an unpushed
 * episode's own steps, the task of one pushed episode and the bisection of one cell. The judge
 * (scripts/judge.ts) runs the episodes; nothing here touches an engine.
 *
 * A cell is one direction x one phase. Its figure is the largest pelvis push (`seconds` long)
 * that is survived, found by bisection in a bracket of forces to a tolerance. Survived means
 * upright (the head above the gait report's upright line) from the push until the episode ends,
 * `surviveSeconds` after the push starts, and through the judging second after that: the gait
 * report's `upright`. Survival need not be monotone in the force (a harder push can land a
 * luckier step); bisection finds one boundary between a survived and a fallen force, the
 * smallest the tolerance allows, and the cell reports both ends.
 */
import { CONTACT_L, CONTACT_R, fallFrame, STEP_GAP_SECONDS, type GaitTrace } from '../fitness/gait-report.ts';
import type { Push } from '../scenario/pushes.ts';

/** Defaults of `--push-sweep` (docs/judging.md). */
export const SWEEP_DEFAULTS = {
  directions: 8,
  phases: 4,
  /** Bracket (N) and tolerance (N): 0..600 to 10 N is seven episodes a cell. */
  from: 0,
  to: 600,
  tolerance: 10,
  /** How long each push acts (s), as SIMBICON's and the robust-walking targets' pushes. */
  seconds: 0.2,
  /** Seconds after the push start the ragdoll must still be up (the judging second comes on top). */
  surviveSeconds: 5,
  /** Steps before this time (s) are the gait's start-up: the phases are taken from the first full cycle after it. */
  settleSeconds: 4,
} as const;

/** The direction counts a sweep takes: multiples of 45 degrees, whose unit vectors are exact. */
export const DIRECTION_COUNTS: readonly number[] = [1, 2, 4, 8];

const H = Math.SQRT1_2;
/** (forward, left) components at 0, 45, ..., 315 degrees counter-clockwise seen from above. */
const COMPASS: readonly [number, number][] = [
  [1, 0],
  [H, H],
  [0, 1],
  [-H, H],
  [-1, 0],
  [-H, -H],
  [0, -1],
  [H, -H],
];

export interface SweepDirection {
  /** Degrees counter-clockwise from the walking direction seen from above: 0 pushes forward (from behind), 90 toward the left. */
  degrees: number;
  /** Unit vector in world axes (ground plane). */
  x: number;
  z: number;
}

/**
 * `count` directions evenly around the compass, in the frame of the walking direction (dirX,
 * dirZ) (a unit vector on the ground plane; y up, so the walker's left is (dirZ, -dirX)).
 */
export function sweepDirections(count: number, dirX: number, dirZ: number): SweepDirection[] {
  if (!DIRECTION_COUNTS.includes(count))
    throw new RangeError(`directions: ${count}; one of ${DIRECTION_COUNTS.join(', ')} (multiples of 45 degrees)`);
  const every = 8 / count;
  const leftX = dirZ,
    leftZ = -dirX;
  const out: SweepDirection[] = [];
  for (let k = 0; k < 8; k += every) {
    const [f, l] = COMPASS[k];
    out.push({ degrees: k * 45, x: f * dirX + l * leftX, z: f * dirZ + l * leftZ });
  }
  return out;
}

/** Short names of the eight directions, by degrees, for tables. */
export function directionName(degrees: number): string {
  const names: Record<number, string> = {
    0: 'forward',
    45: 'fwd-left',
    90: 'left',
    135: 'back-left',
    180: 'back',
    225: 'back-right',
    270: 'right',
    315: 'fwd-right',
  };
  return names[degrees] ?? `${degrees}°`;
}

/**
 * Touchdowns of alternating feet: frames where a foot's contact goes from off to on, the feet
 * alternating and at least STEP_GAP_SECONDS apart (as the gait report counts steps, without its
 * "lands ahead" rule: a sideways or backward recovery step is a step here). Until a fall, or the
 * trace's `until` frame.
 */
export function touchdowns(t: GaitTrace, until = t.contacts.length): { frame: number; foot: number }[] {
  const fall = fallFrame(t);
  const last = Math.min(until, fall >= 0 ? fall : t.contacts.length, t.contacts.length);
  const gap = Math.round((STEP_GAP_SECONDS * t.stepHz) / t.every);
  const out: { frame: number; foot: number }[] = [];
  let lastFoot = 0,
    lastStep = -Infinity;
  for (let f = 1; f < last; f++) {
    const c = t.contacts[f],
      prev = t.contacts[f - 1];
    for (const foot of [CONTACT_L, CONTACT_R]) {
      if (!(c & foot) || prev & foot || foot === lastFoot || f - lastStep < gap) continue;
      out.push({ frame: f, foot });
      lastFoot = foot;
      lastStep = f;
    }
  }
  return out;
}

export interface SweepPhases {
  /** The step cycle (left touchdown to the next left touchdown, s); null when the episode has none (standing). */
  cycleSeconds: number | null;
  /** When each phase's push starts; fraction of the cycle (null when standing). */
  phases: { fraction: number | null; at: number }[];
}

/**
 * The phases of the push sweep from the unpushed episode's trace: the first full step cycle that
 * starts at a left touchdown at or after `settleSeconds` (left, right, left again), split into
 * `count` equal parts; push k starts at the cycle's start + k/count of it. Without such a cycle
 * before the trace ends or falls (a standing candidate), one phase at `settleSeconds`.
 */
export function sweepPhases(t: GaitTrace, count: number, settleSeconds: number): SweepPhases {
  if (!Number.isInteger(count) || count < 1 || count > 8) throw new RangeError(`phases: ${count}; a whole number 1-8`);
  const frameSeconds = t.every / t.stepHz;
  const settle = Math.round(settleSeconds / frameSeconds);
  const td = touchdowns(t);
  for (let i = 0; i + 2 < td.length; i++) {
    const a = td[i];
    if (a.frame < settle || a.foot !== CONTACT_L) continue;
    const c = td[i + 2];
    const cycle = (c.frame - a.frame) * frameSeconds,
      start = a.frame * frameSeconds;
    return {
      cycleSeconds: cycle,
      phases: Array.from({ length: count }, (_, k) => ({ fraction: k / count, at: start + (cycle * k) / count })),
    };
  }
  return { cycleSeconds: null, phases: [{ fraction: null, at: settleSeconds }] };
}

/** The push of one cell at one force. */
export function sweepPush(
  d: Pick<SweepDirection, 'x' | 'z'>,
  at: number,
  newtons: number,
  seconds: number,
  part: Push['part'] = 'pelvis',
): Push {
  return { at, part, force: { x: d.x * newtons, y: 0, z: d.z * newtons }, seconds };
}

export interface Bisection {
  /** Largest force found survived (N); 0 when none was. */
  newtons: number;
  /** Smallest force found to fall (N); null when the top of the bracket was survived. */
  fellAt: number | null;
  /** Episodes simulated. */
  episodes: number;
}

/**
 * The largest force in [from, to] that `survives`, to within `tolerance`: the top first (survived:
 * done), then halving the interval between the largest survived force (at first `from`, taken
 * as survived: `from` 0 is the unpushed episode, checked by the caller) and the smallest fallen
 * one until it is at most `tolerance` wide. 0..600 to 10 N: 1 + 6 episodes.
 */
export async function bisectLargest(
  survives: (newtons: number) => Promise<boolean>,
  from: number,
  to: number,
  tolerance: number,
): Promise<Bisection> {
  if (!(from >= 0 && to > from)) throw new RangeError(`push bracket ${from}..${to} N: needs 0 <= from < to`);
  if (!(tolerance > 0)) throw new RangeError(`push tolerance ${tolerance} N: needs > 0`);
  let episodes = 1;
  if (await survives(to)) return { newtons: to, fellAt: null, episodes };
  let lo = from,
    hi = to;
  while (hi - lo > tolerance) {
    const mid = (lo + hi) / 2;
    episodes++;
    if (await survives(mid)) lo = mid;
    else hi = mid;
  }
  return { newtons: lo, fellAt: hi, episodes };
}

/** Episodes a cell costs at most: the top, then one per halving. */
export function bisectionEpisodes(from: number, to: number, tolerance: number): number {
  let n = 1,
    w = to - from;
  while (w > tolerance) {
    w /= 2;
    n++;
  }
  return n;
}

export interface SweepCellFigure {
  direction: number;
  phase: number;
  newtons: number;
}

/** The grid's summary: the weakest cell, cells that survive 250 N and 350 N, directions whose every phase survives 350 N. */
export function sweepSummary(
  cells: readonly SweepCellFigure[],
  phases: number,
): {
  weakest: SweepCellFigure;
  cellsAt250: number;
  cellsAt350: number;
  directionsAt350: number;
} {
  if (cells.length === 0) throw new RangeError('push sweep: no cells');
  let weakest = cells[0];
  for (const c of cells) if (c.newtons < weakest.newtons) weakest = c;
  const dirs = cells.length / phases;
  let directionsAt350 = 0;
  for (let d = 0; d < dirs; d++) {
    if (cells.filter((c) => c.direction === d).every((c) => c.newtons >= 350)) directionsAt350++;
  }
  return {
    weakest: { direction: weakest.direction, phase: weakest.phase, newtons: weakest.newtons },
    cellsAt250: cells.filter((c) => c.newtons >= 250).length,
    cellsAt350: cells.filter((c) => c.newtons >= 350).length,
    directionsAt350,
  };
}
