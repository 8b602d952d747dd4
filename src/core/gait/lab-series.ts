/**
 * What the gait lab reads of a recording (lab.ts): the per-frame series the curves are cut from
 * (joint angles, tilts, sole heights, progress), foot contact with its hysteresis, and the heel
 * strikes and toe-offs.
 */
import { PART, PARTS, STANDING_HEAD_Y } from '../body/model.ts';
import {
  ankleDorsiflexion,
  fromVertical,
  forwardTilt,
  hipFlexion,
  kneeFlexion,
  LAB_FRAME_FLOATS,
  LAB_POSE_STRIDE,
  quatAt,
  shoulderFlexion,
  sideTilt,
} from './angles.ts';

/** Sole within this of the ground: the foot touches down (m). */
export const CONTACT_ON = 0.012;
/** Sole above this: the foot has lifted off (m). */
export const CONTACT_OFF = 0.025;
/** A stance or swing shorter than this is noise (a bounce, a scuff), not a phase (s). */
export const MIN_PHASE_SECONDS = 0.1;
/** The joint motors' PD law for the effort figures. */
export interface LabMotors {
  /** PART_COUNT x 3 per frame: the targets (rad, per local axis x, y, z) in force over the interval after that frame. */
  targets: ArrayLike<number>;
  /** Stiffness and damping per joint, in JOINTS order (the engine's motorGains). */
  gains: ArrayLike<number>;
  /** Largest torque per part (the joint to its parent, N m): the motors' force limit. */
  limits: ArrayLike<number>;
}

export interface GaitLabInput {
  stepHz: number;
  /** Physics steps between two frames. */
  every: number;
  /** LAB_FRAME_FLOATS per frame (core/body/pose.ts layout): frame k is the state k * every steps in. */
  poses: ArrayLike<number>;
  /** Unit vector of the walking direction on the ground plane. */
  dirX: number;
  dirZ: number;
  /** For the effort figures; absent or null: no torques, no cost of transport. */
  motors?: LabMotors | null;
  /** Ground height under (x, z); absent: flat ground at y = 0. */
  groundHeight?: (x: number, z: number) => number;
}

export const PARTS_OF = {
  left: { thigh: PART.thighL, shin: PART.shinL, foot: PART.footL, arm: PART.upperArmL },
  right: { thigh: PART.thighR, shin: PART.shinR, foot: PART.footR, arm: PART.upperArmR },
} as const;
export type Side = keyof typeof PARTS_OF;
export const SIDES: readonly Side[] = ['left', 'right'];

/** Per-frame series the curves are cut from. */
export interface Series {
  n: number;
  dt: number;
  hip: Record<Side, Float64Array>;
  knee: Record<Side, Float64Array>;
  ankle: Record<Side, Float64Array>;
  shoulder: Record<Side, Float64Array>;
  tilt: Float64Array;
  /** Pelvis tipped toward the right (the left side up) +. */
  side: Float64Array;
  trunk: Float64Array;
  trunkAbs: Float64Array;
  sole: Record<Side, Float64Array>;
  contact: Record<Side, Uint8Array>;
  advance: Float64Array;
  fall: number;
}

/** Sole height of a foot above the ground: its box's lowest corner. */
function soleHeight(a: ArrayLike<number>, f: number, part: number, ground: GaitLabInput['groundHeight']): number {
  const o = f * LAB_FRAME_FLOATS + part * LAB_POSE_STRIDE;
  const x = a[o + 3],
    y = a[o + 4],
    z = a[o + 5],
    w = a[o + 6];
  const s = PARTS[part].shape;
  const hx = s.kind === 'box' ? s.hx : 0,
    hy = s.kind === 'box' ? s.hy : 0,
    hz = s.kind === 'box' ? s.hz : 0;
  // The world y of each local axis (row y of the rotation matrix), times the half extents.
  const ex = Math.abs(2 * (x * y + w * z)) * hx,
    ey = Math.abs(1 - 2 * (x * x + z * z)) * hy,
    ez = Math.abs(2 * (y * z - w * x)) * hz;
  const g = ground ? ground(a[o], a[o + 2]) : 0;
  return a[o + 1] - ex - ey - ez - g;
}

export function readSeries(input: GaitLabInput): Series {
  const a = input.poses;
  const n = Math.floor(a.length / LAB_FRAME_FLOATS);
  const dt = input.every / input.stepHz;
  const mk = () => new Float64Array(n);
  const pair = () => ({ left: mk(), right: mk() });
  const s: Series = {
    n,
    dt,
    hip: pair(),
    knee: pair(),
    ankle: pair(),
    shoulder: pair(),
    tilt: mk(),
    side: mk(),
    trunk: mk(),
    trunkAbs: mk(),
    sole: pair(),
    contact: { left: new Uint8Array(n), right: new Uint8Array(n) },
    advance: mk(),
    fall: -1,
  };
  const { dirX, dirZ } = input;
  const p0 = PART.pelvis * LAB_POSE_STRIDE;
  const low = 0.6 * STANDING_HEAD_Y;
  for (let f = 0; f < n; f++) {
    const pel = quatAt(f, PART.pelvis),
      chest = quatAt(f, PART.chest);
    for (const side of SIDES) {
      const q = PARTS_OF[side];
      s.hip[side][f] = hipFlexion(a, pel, quatAt(f, q.thigh));
      s.knee[side][f] = kneeFlexion(a, quatAt(f, q.thigh), quatAt(f, q.shin));
      s.ankle[side][f] = ankleDorsiflexion(a, quatAt(f, q.shin), quatAt(f, q.foot));
      s.shoulder[side][f] = shoulderFlexion(a, chest, quatAt(f, q.arm));
      s.sole[side][f] = soleHeight(a, f, q.foot, input.groundHeight);
    }
    s.tilt[f] = forwardTilt(a, pel, dirX, dirZ);
    s.side[f] = sideTilt(a, pel, dirX, dirZ);
    s.trunk[f] = forwardTilt(a, chest, dirX, dirZ);
    s.trunkAbs[f] = fromVertical(a, chest);
    const o = f * LAB_FRAME_FLOATS + p0;
    s.advance[f] = (a[o] - a[p0]) * dirX + (a[o + 2] - a[p0 + 2]) * dirZ;
    const h = f * LAB_FRAME_FLOATS + PART.head * LAB_POSE_STRIDE;
    const hy = a[h + 1] - (input.groundHeight ? input.groundHeight(a[h], a[h + 2]) : 0);
    if (s.fall < 0 && hy < low) s.fall = f;
  }
  const minRun = Math.max(1, Math.round(MIN_PHASE_SECONDS / dt));
  for (const side of SIDES) s.contact[side] = contacts(s.sole[side], minRun);
  return s;
}

/** Contact per frame from sole heights: hysteresis, then runs shorter than minRun frames merged into their neighbours. */
export function contacts(sole: ArrayLike<number>, minRun: number): Uint8Array {
  const n = sole.length,
    c = new Uint8Array(n);
  let on = n > 0 && sole[0] < CONTACT_OFF;
  for (let f = 0; f < n; f++) {
    if (on && sole[f] > CONTACT_OFF) on = false;
    else if (!on && sole[f] < CONTACT_ON) on = true;
    c[f] = on ? 1 : 0;
  }
  // A short run (not the first or the last, which may be cut by the recording) takes its neighbours' state.
  let start = 0;
  for (let f = 1; f <= n; f++) {
    if (f < n && c[f] === c[start]) continue;
    if (start > 0 && f < n && f - start < minRun) for (let k = start; k < f; k++) c[k] = c[start - 1];
    start = f;
  }
  return c;
}

/** Heel strikes (0 -> 1) and toe-offs (1 -> 0) of one foot's contact, as frames. */
export function transitions(c: Uint8Array, end: number): { strikes: number[]; offs: number[] } {
  const strikes: number[] = [],
    offs: number[] = [];
  for (let f = 1; f < end; f++) {
    if (c[f] && !c[f - 1]) strikes.push(f);
    else if (!c[f] && c[f - 1]) offs.push(f);
  }
  return { strikes, offs };
}
