/**
 * The strict gait report: what an episode did, judged so that the exploits earlier experiments
 * found do not count as walking. Pure, from the gait trace the simulator records at the
 * control rate (every GAIT_EVERY physics steps), through the episode and one extra judging
 * second after it.
 *
 * - distance: the pelvis's advance along the start-to-target direction at the episode's end;
 * - upright: the head at or above UPRIGHT_FRACTION of its standing height at every frame of the
 *   episode and of the judging second (a dive at the last moment is a fall);
 * - steps: touchdowns (a foot's contact going from off to on) of alternating feet, at least
 *   STEP_GAP_SECONDS apart, each landing the stepping foot at least STEP_AHEAD ahead of the other
 *   along the direction, before any fall and within the episode (a hop lands both feet together,
 *   so it never alternates; shuffling in place never lands a foot ahead);
 * - flight: the share of the episode's frames (until a fall) with both feet off the ground.
 *
 * Only + - * / sqrt abs min max on this path.
 */
import { STANDING_HEAD_Y } from '../body/model.ts';

/** Physics steps between two frames of the gait trace. */
export const GAIT_EVERY = 2;
/** Seconds simulated after the episode to judge whether the ragdoll stays up. */
export const JUDGE_SECONDS = 1;
export const UPRIGHT_FRACTION = 0.6;
export const STEP_GAP_SECONDS = 0.1;
export const STEP_AHEAD = 0.05;

/** Floats per frame of GaitTrace.frames. */
export const GAIT_FRAME = 7;
/** Offsets within a frame. */
export const GF = { headY: 0, pelvisX: 1, pelvisZ: 2, footLX: 3, footLZ: 4, footRX: 5, footRZ: 6 } as const;
export const CONTACT_L = 1;
export const CONTACT_R = 2;

/** What the simulator records for the report: plain numbers, one frame every `every` physics steps. */
export interface GaitTrace {
  stepHz: number;
  /** Physics steps between frames (frame k is the state after step k * every; frame 0 the start). */
  every: number;
  /** Frames that belong to the episode (frame episodeFrames - 1 is its end); the rest are the judging second. */
  episodeFrames: number;
  /** GAIT_FRAME floats per frame (see GF). */
  frames: Float64Array;
  /** Per frame: CONTACT_L | CONTACT_R bits. */
  contacts: Uint8Array;
  /** Unit vector from the start toward the target, on the ground plane. */
  dirX: number;
  dirZ: number;
  /** Per frame: POSTURE_FRAME floats (core/body/posture.ts), for the quality figures; absent in traces made before them. */
  posture?: Float64Array;
  /** Per frame: every part's pose and the motor targets, for the gait lab's terms (core/gait/natural.ts); only when a term needs them. */
  lab?: GaitLabFrames;
}

/** What the gait lab's terms read of an episode, a frame every GAIT_EVERY steps as the rest of the trace. */
export interface GaitLabFrames {
  /** FRAME_FLOATS per frame (core/body/pose.ts layout). */
  poses: Float32Array;
  /** PART_COUNT x 3 per frame: the motor targets in force over the steps after it (null: a torque encoding, or not recorded). */
  targets: Float32Array | null;
  /** Stiffness and damping per joint (JOINTS order) and the largest torque per part: the motors' PD law (null with targets). */
  gains: Float64Array | null;
  limits: Float32Array | null;
}

export interface GaitReport {
  /** Metres along the start-to-target direction, at the episode's end (or where it ended early). */
  distance: number;
  /** Head up through the episode and the judging second. */
  upright: boolean;
  /** Seconds from the start to the first frame with the head down; null when upright. */
  fallSeconds: number | null;
  /** Alternating forward touchdowns before any fall. */
  steps: number;
  /** Share of the episode (until a fall) with both feet off the ground, in [0, 1]. */
  flight: number;
  /** Seconds the report covers (episode and judging second, or until the simulation stopped). */
  seconds: number;
}

/** Unit vector from the start toward the target on the ground plane (+x when they coincide). */
export function targetDirection(task: { start: { x: number; z: number }; target: { x: number; z: number } }): {
  x: number;
  z: number;
} {
  const dx = task.target.x - task.start.x,
    dz = task.target.z - task.start.z,
    d = Math.sqrt(dx * dx + dz * dz);
  return d > 0 ? { x: dx / d, z: dz / d } : { x: 1, z: 0 };
}

/** The report of an empty trace (nothing simulated). */
export function emptyGaitReport(): GaitReport {
  return { distance: 0, upright: false, fallSeconds: 0, steps: 0, flight: 0, seconds: 0 };
}

/** One line for people: "9.62 m, 27 steps, upright through 11.0 s, flight 0.0 %". */
export function formatGaitReport(r: GaitReport): string {
  const up = r.upright
    ? `upright through ${r.seconds.toFixed(1)} s`
    : `fell at ${(r.fallSeconds ?? r.seconds).toFixed(2)} s`;
  return `${r.distance.toFixed(2)} m, ${r.steps} step${r.steps === 1 ? '' : 's'}, ${up}, flight ${(r.flight * 100).toFixed(1)} %`;
}

/** Pelvis advance along the direction from frame 0 to frame f. */
export function advanceAt(t: GaitTrace, f: number): number {
  const a = t.frames,
    o = f * GAIT_FRAME;
  return (a[o + GF.pelvisX] - a[GF.pelvisX]) * t.dirX + (a[o + GF.pelvisZ] - a[GF.pelvisZ]) * t.dirZ;
}

/** First frame with the head below UPRIGHT_FRACTION of standing, or -1. */
export function fallFrame(t: GaitTrace): number {
  const n = t.contacts.length,
    low = UPRIGHT_FRACTION * STANDING_HEAD_Y;
  for (let f = 0; f < n; f++) if (t.frames[f * GAIT_FRAME + GF.headY] < low) return f;
  return -1;
}

export function gaitReport(t: GaitTrace): GaitReport {
  const n = t.contacts.length;
  if (n === 0) return emptyGaitReport();
  const dtFrame = t.every / t.stepHz;
  const fall = fallFrame(t);
  // The judging second must have been simulated in full for the ragdoll to count as upright.
  const judged = n >= t.episodeFrames + Math.round((JUDGE_SECONDS * t.stepHz) / t.every);
  const upright = fall < 0 && judged;
  const episodeEnd = Math.min(t.episodeFrames, n) - 1;
  // Steps and flight count until the fall (or the episode's end).
  const last = fall >= 0 ? Math.min(fall, episodeEnd + 1) : episodeEnd + 1;
  const gap = Math.round((STEP_GAP_SECONDS * t.stepHz) / t.every);
  let steps = 0,
    lastFoot = 0,
    lastStep = -Infinity,
    airborne = 0;
  for (let f = 1; f < last; f++) {
    const c = t.contacts[f],
      prev = t.contacts[f - 1];
    if (c === 0) airborne++;
    for (const foot of [CONTACT_L, CONTACT_R]) {
      if (!(c & foot) || prev & foot || foot === lastFoot || f - lastStep < gap) continue;
      if (ahead(t, f, foot) < STEP_AHEAD) continue;
      steps++;
      lastFoot = foot;
      lastStep = f;
    }
  }
  return {
    distance: advanceAt(t, episodeEnd),
    upright,
    fallSeconds: fall >= 0 ? fall * dtFrame : null,
    steps,
    flight: last > 1 ? airborne / (last - 1) : 0,
    seconds: (n - 1) * dtFrame,
  };
}

/** How far the given foot is ahead of the other one along the direction, at frame f. */
function ahead(t: GaitTrace, f: number, foot: number): number {
  const a = t.frames,
    o = f * GAIT_FRAME;
  const lx = a[o + GF.footLX],
    lz = a[o + GF.footLZ],
    rx = a[o + GF.footRX],
    rz = a[o + GF.footRZ];
  const d = (lx - rx) * t.dirX + (lz - rz) * t.dirZ;
  return foot === CONTACT_L ? d : -d;
}
