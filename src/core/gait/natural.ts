/**
 * Walking that looks human, as two fitness terms' values (core/fitness/terms.ts humanGait and
 * effort), from the gait lab (lab.ts) of the episode's lab frames (GaitTrace.lab: every part's
 * pose and the motor targets at the gait trace's rate). Wang, Fleet and Hertzmann (2009) made
 * optimised SIMBICON gaits natural with effort and human-likeness terms; these are this
 * project's versions of the two.
 *
 * humanGait, the mean of nine shares in [0, 1], each 1 inside the human range and falling
 * linearly to 0 at its far limit:
 *   hip, knee, ankle: RMS from the human mean curve within 5 degrees, 0 at 25;
 *   trunk: median lean from vertical within 5 degrees, 0 at 15;
 *   speed 1.2-1.5 m/s (0 at 0.6 / 2.1), cadence 100-125 steps/min (0 at 60 / 165), step length
 *   0.6-0.8 m (0 at 0.3 / 1.1), double support 15-30 % of the cycle (0 at 0 / 50 %);
 *   arms: shoulder swing 20 degrees peak to peak or more (0 at none), times the share of its
 *   anti-correlation with the same-side hip reaching -0.5 (0 at 0);
 * and, when the term asks for them (HumanGaitExtras, each off unless set, so a term without them
 * scores as it always has), one share more each:
 *   swingKnee: the swing knee's peak 50-70 degrees (0 at 20 / 100);
 *   trunkP95: the trunk lean's 95th percentile within 12 degrees (0 at 25).
 * effort: 1 - cost of transport / cotZero, clamped (cotZero: the cost that earns nothing).
 * Both are 0 without a steady gait cycle, and effort is 0 without motor targets.
 *
 * Only + - * / sqrt abs min max and exact-math on this path (the lab's).
 */
import type { GaitLabFrames, GaitTrace } from '../fitness/gait-report.ts';
import { gaitLab } from './lab.ts';
import type { GaitLab } from './lab-schema.ts';

/** 1 within [lo, hi], falling linearly to 0 at zeroLo below and zeroHi above. */
export function within(x: number, zeroLo: number, lo: number, hi: number, zeroHi: number): number {
  if (x < lo) return x <= zeroLo ? 0 : (x - zeroLo) / (lo - zeroLo);
  if (x > hi) return x >= zeroHi ? 0 : (zeroHi - x) / (zeroHi - hi);
  return 1;
}

const cache = new WeakMap<GaitLabFrames, GaitLab>();

/** The gait lab of a trace's lab frames (computed once per trace); null when it has none. */
export function labOfTrace(g: GaitTrace | undefined): GaitLab | null {
  const f = g?.lab;
  if (!g || !f) return null;
  let lab = cache.get(f);
  if (!lab) {
    lab = gaitLab({
      stepHz: g.stepHz,
      every: g.every,
      poses: f.poses,
      dirX: g.dirX,
      dirZ: g.dirZ,
      motors: f.targets && f.gains && f.limits ? { targets: f.targets, gains: f.gains, limits: f.limits } : null,
    });
    cache.set(f, lab);
  }
  return lab;
}

/** The humanGait term's optional shares (see the module's comment). */
export interface HumanGaitExtras {
  swingKnee?: boolean;
  trunkP95?: boolean;
}

/** The humanGait term's value of a lab (see the module's comment). */
export function humanGaitScore(lab: GaitLab | null, extras: HumanGaitExtras = {}): number {
  if (!lab || lab.steadyCycles === 0) return 0;
  const rms = (name: string) => {
    const c = lab.curves.find((k) => k.name === name);
    return c && c.rmsFromNorm !== null ? within(c.rmsFromNorm, -1, 0, 5, 25) : 0;
  };
  const r = lab.shoulderHipCorrelation;
  const arms = Math.min(1, lab.shoulderSwing / 20) * (r === null ? 0 : Math.max(0, Math.min(1, -r / 0.5)));
  const shares = [
    rms('hip'),
    rms('knee'),
    rms('ankle'),
    within(lab.trunkLeanMedian, -1, 0, 5, 15),
    within(lab.speed, 0.6, 1.2, 1.5, 2.1),
    within(lab.cadence, 60, 100, 125, 165),
    within(lab.stepLength, 0.3, 0.6, 0.8, 1.1),
    within(lab.doubleSupportShare, 0, 0.15, 0.3, 0.5),
    arms,
  ];
  if (extras.swingKnee) shares.push(within(lab.swingKneePeak, 20, 50, 70, 100));
  if (extras.trunkP95) shares.push(within(lab.trunkLeanP95, -1, 0, 12, 25));
  let s = 0;
  for (const x of shares) s += x;
  return s / shares.length;
}

/** The effort term's value of a lab: 1 - cost of transport / cotZero, clamped; 0 without torques or cycles. */
export function effortScore(lab: GaitLab | null, cotZero: number): number {
  const cot = lab && lab.steadyCycles > 0 ? lab.effort.costOfTransport : null;
  if (cot === null) return 0;
  return Math.max(0, Math.min(1, 1 - cot / cotZero));
}
