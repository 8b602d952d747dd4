/**
 * Stands judged beyond the episode, pure parts (scripts/judge.ts runs the episodes):
 *
 * - held (`--stand SECONDS`): the run's own task held SECONDS long (its target, flags and stand
 *   radius kept, scenarios and pushes removed); held when upright through the end (and the
 *   judging second) and the pelvis within STAND_RADIUS of the anchor on the ground plane at the
 *   end: the start for a task that stands where it starts, the final flag for reach and course.
 * - pushed (`--stand-pushes`): once the unpushed episode stands (both feet down for a second,
 *   within STAND_RADIUS of the anchor), one push of STAND_PUSH_NEWTONS for STAND_PUSH_SECONDS
 *   to the pelvis from each direction; passed when upright to the end, STAND_PUSH_AFTER seconds
 *   after the push, and stood again (both feet down for the last second of the episode).
 */
import { CONTACT_L, CONTACT_R, fallFrame, GF, GAIT_FRAME, type GaitTrace } from '../fitness/gait-report.ts';
import type { TaskConfig } from '../task.ts';
import { touchdowns } from './push-sweep.ts';

/** How far from its anchor (m) a stand may end. */
export const STAND_RADIUS = 0.5;
export const STAND_PUSH_NEWTONS = 150;
export const STAND_PUSH_SECONDS = 0.2;
/** Seconds the pushed stand runs after the push starts (the judging second comes on top). */
export const STAND_PUSH_AFTER = 6;
/** Both feet down this long (s) is standing. */
export const STILL_SECONDS = 1;
/**
 * The unpushed episode looked at for the moment it stands (s): past the course preset's first push
 * (31.2 s), since a best may reach its last flag as late as that (a course best that stood at 31 s
 * was not found within 30 s). A stand found before 30 s is the same moment at any length.
 */
export const STAND_SEARCH_SECONDS = 45;

export interface StandAnchor {
  anchor: 'start' | 'flag';
  x: number;
  z: number;
}

/**
 * Where a task's stand must end: the start when its ragdoll stands where it starts (the target
 * within the larger of its stand radius, its radius and STAND_RADIUS of the start), else the final
 * flag (the target).
 */
export function standAnchor(task: TaskConfig): StandAnchor {
  const dx = task.target.x - task.start.x,
    dz = task.target.z - task.start.z;
  const stand = (task.encoding as { standRadius?: number }).standRadius ?? 0;
  const reach = Math.max(stand, task.target.radius, STAND_RADIUS);
  return dx * dx + dz * dz <= reach * reach
    ? { anchor: 'start', x: task.start.x, z: task.start.z }
    : { anchor: 'flag', x: task.target.x, z: task.target.z };
}

/** Pelvis distance from (x, z) on the ground plane at frame f. */
export function pelvisDistance(t: GaitTrace, f: number, x: number, z: number): number {
  const o = f * GAIT_FRAME,
    dx = t.frames[o + GF.pelvisX] - x,
    dz = t.frames[o + GF.pelvisZ] - z;
  return Math.sqrt(dx * dx + dz * dz);
}

const BOTH = CONTACT_L | CONTACT_R;

/** Whether both feet touch the ground at every frame of [from, to]. */
export function bothFeetDown(t: GaitTrace, from: number, to: number): boolean {
  if (from < 0 || to >= t.contacts.length || from > to) return false;
  for (let f = from; f <= to; f++) if ((t.contacts[f] & BOTH) !== BOTH) return false;
  return true;
}

/** The held stand's figures from its episode's trace (the trace runs through the judging second). */
export function judgeHeld(
  t: GaitTrace,
  upright: boolean,
  fallSeconds: number | null,
  anchor: StandAnchor,
): { distance: number; held: boolean } {
  const last = t.contacts.length - 1;
  const distance = last >= 0 ? pelvisDistance(t, last, anchor.x, anchor.z) : 0;
  return { distance, held: upright && fallSeconds === null && distance <= STAND_RADIUS };
}

/**
 * The first time (s, at or after `fromSeconds`) the unpushed episode stands: both feet down for
 * the STILL_SECONDS before it and the pelvis within STAND_RADIUS of the anchor; null when it never
 * does before it falls or ends.
 */
export function standingMoment(t: GaitTrace, anchor: StandAnchor, fromSeconds = 2): number | null {
  const frameSeconds = t.every / t.stepHz;
  const still = Math.round(STILL_SECONDS / frameSeconds);
  const fall = fallFrame(t);
  const end = Math.min(fall >= 0 ? fall : t.contacts.length, t.episodeFrames) - 1;
  let run = 0;
  for (let f = 0; f <= end; f++) {
    run = (t.contacts[f] & BOTH) === BOTH ? run + 1 : 0;
    if (f * frameSeconds >= fromSeconds && run > still && pelvisDistance(t, f, anchor.x, anchor.z) <= STAND_RADIUS)
      return f * frameSeconds;
  }
  return null;
}

/** A pushed stand's figures: recovery steps after the push, and whether it stood again at the end. */
export function judgePushedStand(
  t: GaitTrace,
  at: number,
  upright: boolean,
): { steps: number; stoodAgain: boolean; pass: boolean } {
  const frameSeconds = t.every / t.stepHz;
  const push = Math.round(at / frameSeconds);
  const steps = touchdowns(t).filter((d) => d.frame > push).length;
  const end = Math.min(t.episodeFrames, t.contacts.length) - 1;
  const still = Math.round(STILL_SECONDS / frameSeconds);
  const stoodAgain = upright && bothFeetDown(t, end - still, end);
  return { steps, stoodAgain, pass: upright && stoodAgain };
}
