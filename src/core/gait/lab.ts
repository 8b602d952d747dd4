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
import { JOINTS, PART, totalMass } from '../body/model.ts';
import { LAB_FRAME_FLOATS, LAB_POSE_STRIDE } from './angles.ts';
import {
  CYCLE_POINTS,
  GAIT_CURVES,
  type GaitCurveName,
  type GaitLab,
  type GaitLabCurve,
  type GaitLabEvent,
} from './lab-schema.ts';
import { correlation, curveOf, quantile, resample, type Cycle } from './lab-curves.ts';
import { positiveWork } from './lab-effort.ts';
import { PARTS_OF, readSeries, SIDES, transitions, type GaitLabInput, type Side } from './lab-series.ts';
import { NORMS_NAME, NORMS_SOURCE } from './norms.ts';

// The lab's parts, for the rest of the code (the judge, the Gait panel, the tests).
export { correlation, rmsBetween } from './lab-curves.ts';
export { positiveWork } from './lab-effort.ts';
export {
  CONTACT_OFF,
  CONTACT_ON,
  contacts,
  MIN_PHASE_SECONDS,
  type GaitLabInput,
  type LabMotors,
} from './lab-series.ts';

/** Cycles starting earlier than this are the start from rest, not steady walking (s). */
export const SETTLE_SECONDS = 2;
/** Standing hip height: the leg length step length is divided by (m). */
export const LEG_LENGTH = JOINTS.find((j) => j.child === PART.thighL)!.anchor[1];
/** Gravity for the cost of transport (m/s^2). */
export const G = 9.81;
/** A cycle longer than this is a stop, not a stride (s). */
const MAX_CYCLE_SECONDS = 3;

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
