/**
 * The gait lab: a clinical gait analysis of a recorded walk, from its poses (every part's
 * position and rotation per frame, core/body/pose.ts layout) and, for the effort figures, the
 * joint motors' targets and PD gains. Pure and engine-free: the judge, the page's Gait panel and
 * the walk-natural fitness terms call the same function.
 *
 * - Foot contact is read from the recording: a foot is down when its sole (the lowest corner of
 *   its box) is within CONTACT_ON of the ground, up again above CONTACT_OFF (hysteresis), and a
 *   touchdown or lift-off that lasts less than MIN_PHASE_SECONDS is ignored. A touchdown is a
 *   heel strike, a lift-off a toe-off.
 * - A cycle is one foot's heel strike to its next; both feet's cycles are pooled. The steady
 *   cycles are those starting at least SETTLE_SECONDS into the walk (the start from rest is not
 *   walking yet) and ending before any fall (head below 60 % of standing); when there are none,
 *   every cycle before the fall.
 * - Curves are resampled to CYCLE_POINTS points per cycle (linear between frames), then averaged
 *   with their SD over the steady cycles.
 * - Joint torques are not in a recording: they are derived per frame from the PD law of the joint
 *   motors, tau = clamp(kp (target - angle) - kd angular velocity, +-max torque) per motor axis,
 *   with the recorded targets and the engine's gains, angles as motorAngles reads them and their
 *   velocities by differences between frames. Positive work is the positive part of each joint's
 *   power sum_axes tau * velocity, over the analysed window; the mechanical cost of transport is
 *   that work / (m g distance).
 *
 * Only + - * / sqrt abs min max and exact-math's atan2 on this path (the fitness terms use it).
 */
import { JOINTS, PART, PART_COUNT, PARTS, STANDING_HEAD_Y, totalMass } from '../body/model.ts';
import {
  ankleDorsiflexion,
  fromVertical,
  forwardTilt,
  hipFlexion,
  kneeFlexion,
  LAB_FRAME_FLOATS,
  LAB_POSE_STRIDE,
  motorAngles,
  quatAt,
  shoulderFlexion,
  sideTilt,
} from './angles.ts';
import {
  CYCLE_POINTS,
  GAIT_CURVES,
  type GaitCurveName,
  type GaitLab,
  type GaitLabCurve,
  type GaitLabEvent,
} from './lab-schema.ts';
import { NORM_CURVES, NORMS, NORMS_NAME, NORMS_SOURCE } from './norms.ts';

/** Sole within this of the ground: the foot touches down (m). */
export const CONTACT_ON = 0.012;
/** Sole above this: the foot has lifted off (m). */
export const CONTACT_OFF = 0.025;
/** A stance or swing shorter than this is noise (a bounce, a scuff), not a phase (s). */
export const MIN_PHASE_SECONDS = 0.1;
/** Cycles starting earlier than this are the start from rest, not steady walking (s). */
export const SETTLE_SECONDS = 2;
/** Standing hip height: the leg length step length is divided by (m). */
export const LEG_LENGTH = JOINTS.find((j) => j.child === PART.thighL)!.anchor[1];
/** Gravity for the cost of transport (m/s^2). */
export const G = 9.81;
/** A cycle longer than this is a stop, not a stride (s). */
const MAX_CYCLE_SECONDS = 3;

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

const PARTS_OF = {
  left: { thigh: PART.thighL, shin: PART.shinL, foot: PART.footL, arm: PART.upperArmL },
  right: { thigh: PART.thighR, shin: PART.shinR, foot: PART.footR, arm: PART.upperArmR },
} as const;
type Side = keyof typeof PARTS_OF;
const SIDES: readonly Side[] = ['left', 'right'];

/** Per-frame series the curves are cut from. */
interface Series {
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

interface Cycle {
  side: Side;
  from: number;
  to: number;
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

function readSeries(input: GaitLabInput): Series {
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
function transitions(c: Uint8Array, end: number): { strikes: number[]; offs: number[] } {
  const strikes: number[] = [],
    offs: number[] = [];
  for (let f = 1; f < end; f++) {
    if (c[f] && !c[f - 1]) strikes.push(f);
    else if (!c[f] && c[f - 1]) offs.push(f);
  }
  return { strikes, offs };
}

/** A series' value at fractional frame x (linear between frames). */
function at(a: Float64Array, x: number): number {
  const i = Math.floor(x),
    t = x - i;
  return i + 1 < a.length ? a[i] + t * (a[i + 1] - a[i]) : a[Math.min(i, a.length - 1)];
}

/** The cycle's CYCLE_POINTS samples of a series. */
function resample(a: Float64Array, c: Cycle): number[] {
  const out: number[] = [];
  for (let i = 0; i < CYCLE_POINTS; i++) out.push(at(a, c.from + ((c.to - c.from) * i) / (CYCLE_POINTS - 1)));
  return out;
}

function meanSd(rows: number[][]): { mean: number[]; sd: number[] } {
  const mean: number[] = [],
    sd: number[] = [];
  for (let i = 0; i < CYCLE_POINTS; i++) {
    let s = 0;
    for (const r of rows) s += r[i];
    const m = rows.length > 0 ? s / rows.length : 0;
    let v = 0;
    for (const r of rows) v += (r[i] - m) * (r[i] - m);
    mean.push(m);
    sd.push(rows.length > 1 ? Math.sqrt(v / (rows.length - 1)) : 0);
  }
  return { mean, sd };
}

/** RMS of a - b over the cycle's points. */
export function rmsBetween(a: readonly number[], b: readonly number[]): number {
  let s = 0;
  for (let i = 0; i < a.length; i++) s += (a[i] - b[i]) * (a[i] - b[i]);
  return a.length > 0 ? Math.sqrt(s / a.length) : 0;
}

/** Pearson correlation of two curves; null when either is flat. */
export function correlation(a: readonly number[], b: readonly number[]): number | null {
  const n = a.length;
  let ma = 0,
    mb = 0;
  for (let i = 0; i < n; i++) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  let sab = 0,
    saa = 0,
    sbb = 0;
  for (let i = 0; i < n; i++) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 1e-12 && sbb > 1e-12 ? sab / Math.sqrt(saa * sbb) : null;
}

function curveOf(name: GaitCurveName, rows: number[][]): GaitLabCurve {
  const { mean, sd } = meanSd(rows);
  let min = Infinity,
    max = -Infinity;
  for (const v of mean) {
    min = Math.min(min, v);
    max = Math.max(max, v);
  }
  if (mean.length === 0 || rows.length === 0) min = max = 0;
  const norm = NORM_CURVES[name],
    band = NORMS[name].sd;
  let inside = 0;
  for (let i = 0; i < CYCLE_POINTS; i++) if (Math.abs(mean[i] - norm[i]) <= band) inside++;
  return {
    name,
    mean,
    sd,
    min,
    max,
    range: max - min,
    rmsFromNorm: rows.length > 0 ? rmsBetween(mean, norm) : null,
    withinBand: rows.length > 0 ? inside / CYCLE_POINTS : null,
  };
}

/** The q-quantile (0-1) of values, by sorting a copy (nearest rank). */
function quantile(values: number[], q: number): number {
  if (values.length === 0) return 0;
  const s = [...values].sort((x, y) => x - y);
  return s[Math.min(s.length - 1, Math.max(0, Math.ceil(q * s.length) - 1))];
}

/** Positive joint work (J) over frames [from, to) from the PD law (see the module's comment). */
export function positiveWork(input: GaitLabInput, motors: LabMotors, from: number, to: number): number {
  const a = input.poses,
    dt = input.every / input.stepHz;
  const nj = JOINTS.length;
  const ang = new Float64Array(nj * 3),
    next = new Float64Array(nj * 3);
  const read = (f: number, out: Float64Array) => {
    for (let j = 0; j < nj; j++) motorAngles(a, quatAt(f, JOINTS[j].parent), quatAt(f, JOINTS[j].child), out, j * 3);
  };
  let work = 0;
  if (to - from < 1) return 0;
  read(from, ang);
  for (let f = from; f < to; f++) {
    read(f + 1, next);
    for (let j = 0; j < nj; j++) {
      const jt = JOINTS[j],
        c = jt.child,
        kp = motors.gains[j * 2],
        kd = motors.gains[j * 2 + 1],
        lim = motors.limits[c];
      let power = 0;
      for (let ax = jt.kind === 'hinge' ? 2 : 0; ax < 3; ax++) {
        const w = (next[j * 3 + ax] - ang[j * 3 + ax]) / dt;
        const tau = kp * (motors.targets[f * PART_COUNT * 3 + c * 3 + ax] - ang[j * 3 + ax]) - kd * w;
        power += Math.max(-lim, Math.min(lim, tau)) * w;
      }
      if (power > 0) work += power * dt;
    }
    ang.set(next);
  }
  return work;
}

/** The gait lab's figures of a recording (see the module's comment). */
export function gaitLab(input: GaitLabInput): GaitLab {
  const s = readSeries(input);
  const end = s.fall >= 0 ? s.fall : s.n;
  const ev = { left: transitions(s.contact.left, end), right: transitions(s.contact.right, end) };
  const events: GaitLabEvent[] = [];
  for (const side of SIDES) {
    for (const f of ev[side].strikes) events.push({ kind: 'heelStrike', foot: side, seconds: f * s.dt });
    for (const f of ev[side].offs) events.push({ kind: 'toeOff', foot: side, seconds: f * s.dt });
  }
  events.sort((x, y) => x.seconds - y.seconds || (x.foot < y.foot ? -1 : 1));
  const cycles: Cycle[] = [];
  for (const side of SIDES) {
    const hs = ev[side].strikes;
    for (let i = 0; i + 1 < hs.length; i++)
      if ((hs[i + 1] - hs[i]) * s.dt <= MAX_CYCLE_SECONDS) cycles.push({ side, from: hs[i], to: hs[i + 1] });
  }
  cycles.sort((x, y) => x.from - y.from);
  const settle = SETTLE_SECONDS / s.dt;
  let steady = cycles.filter((c) => c.from >= settle);
  if (steady.length === 0) steady = cycles;

  const rows = Object.fromEntries(GAIT_CURVES.map((n) => [n, [] as number[][]])) as Record<GaitCurveName, number[][]>;
  let stance = 0,
    double = 0,
    clearance = 0,
    strideFrames = 0;
  for (const c of steady) {
    rows.hip.push(resample(s.hip[c.side], c));
    rows.knee.push(resample(s.knee[c.side], c));
    rows.ankle.push(resample(s.ankle[c.side], c));
    rows.shoulder.push(resample(s.shoulder[c.side], c));
    rows.pelvisTilt.push(resample(s.tilt, c));
    const ob = resample(s.side, c);
    rows.pelvisObliquity.push(c.side === 'left' ? ob : ob.map((x) => -x));
    rows.trunkLean.push(resample(s.trunk, c));
    const other: Side = c.side === 'left' ? 'right' : 'left';
    let st = 0,
      db = 0,
      lift = 0;
    for (let f = c.from; f < c.to; f++) {
      const on = s.contact[c.side][f];
      if (on) st++;
      if (on && s.contact[other][f]) db++;
      if (!on) lift = Math.max(lift, s.sole[c.side][f]);
    }
    const len = c.to - c.from;
    stance += st / len;
    double += db / len;
    clearance += lift;
    strideFrames += len;
  }
  const k = steady.length;
  const from = k > 0 ? Math.min(...steady.map((c) => c.from)) : 0;
  const to = k > 0 ? Math.max(...steady.map((c) => c.to)) : Math.max(0, end - 1);
  const seconds = (to - from) * s.dt;
  const distance = to > from ? s.advance[to] - s.advance[from] : 0;

  // Steps: heel strikes of either foot in [from, to), each the striking foot's lead over the other.
  let steps = 0,
    stepSum = 0;
  const a = input.poses;
  for (const side of SIDES)
    for (const f of ev[side].strikes) {
      if (f < from || f >= to) continue;
      const o = f * LAB_FRAME_FLOATS,
        me = o + PARTS_OF[side].foot * LAB_POSE_STRIDE,
        them = o + PARTS_OF[side === 'left' ? 'right' : 'left'].foot * LAB_POSE_STRIDE;
      stepSum += (a[me] - a[them]) * input.dirX + (a[me + 2] - a[them + 2]) * input.dirZ;
      steps++;
    }
  const stepLength = steps > 0 ? stepSum / steps : 0;

  const curves = GAIT_CURVES.map((n) => curveOf(n, rows[n]));
  const byName = Object.fromEntries(curves.map((c) => [c.name, c])) as Record<GaitCurveName, GaitLabCurve>;
  const stanceShare = k > 0 ? stance / k : 0;
  // The swing knee's peak: the knee curve's highest point after the mean toe-off.
  let kneePeak = 0;
  const toeOff = Math.floor(stanceShare * (CYCLE_POINTS - 1));
  for (let i = toeOff; i < CYCLE_POINTS; i++) kneePeak = Math.max(kneePeak, byName.knee.mean[i]);
  const trunk: number[] = [];
  for (let f = from; f <= Math.min(to, s.n - 1); f++) trunk.push(s.trunkAbs[f]);

  const mass = totalMass();
  const motors = input.motors ?? null;
  const work = motors && to > from ? positiveWork(input, motors, from, to) : null;
  return {
    window: { from: from * s.dt, to: to * s.dt, fell: s.fall >= 0 },
    cycles: cycles.length,
    steadyCycles: k,
    speed: seconds > 0 ? distance / seconds : 0,
    cadence: seconds > 0 ? (steps * 60) / seconds : 0,
    stepLength,
    stepLengthOverLeg: stepLength / LEG_LENGTH,
    legLength: LEG_LENGTH,
    strideSeconds: k > 0 ? (strideFrames / k) * s.dt : 0,
    stanceShare,
    swingShare: k > 0 ? 1 - stanceShare : 0,
    doubleSupportShare: k > 0 ? double / k : 0,
    footClearance: k > 0 ? clearance / k : 0,
    swingKneePeak: kneePeak,
    trunkLeanMedian: quantile(trunk, 0.5),
    trunkLeanP95: quantile(trunk, 0.95),
    shoulderSwing: byName.shoulder.range,
    shoulderHipCorrelation: k > 0 ? correlation(byName.shoulder.mean, byName.hip.mean) : null,
    effort: {
      torques: motors ? 'pd' : null,
      positiveWork: work,
      mass,
      distance,
      costOfTransport: work !== null && distance > 0 ? work / (mass * G * distance) : null,
      meanPower: work !== null && seconds > 0 ? work / seconds : null,
    },
    curves,
    events,
    norms: { name: NORMS_NAME, source: NORMS_SOURCE },
  };
}
