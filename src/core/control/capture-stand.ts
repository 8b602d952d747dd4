/**
 * The capture controller's standing legs (core/control/capture.ts): the ankle strategy holds the
 * centre of mass over the feet (PD on its offset and velocity in the heading frame, with an
 * integral term and gravity's share), the pelvis leans with the capture point's error (hip
 * strategy), knees near straight, legs parallel. Only + - * / sqrt and exact-math's atan2 here.
 */
import { atan2 } from '../util/exact-math.ts';
import { BODY_MASS, PART } from '../body/model.ts';
import type { Sensors } from './controller.ts';
import type { CaptureParams } from './capture-params.ts';
import { clamp } from './capture-support.ts';
import { HIP_DOWN, HIP_SIDE } from './capture-swing.ts';
import { fwdOf, limbPitch, limbRoll, partAxes, rightOf, type Heading } from './frames.ts';

/** The integral term's hold on the centre of mass is at most this many metres of offset. */
const INTEGRAL_MAX = 0.15;

/** Standing's leg targets, and the ankle law's integral of the centre of mass's offset (m, forward and sideways). */
export class StandLegs {
  intF = 0;
  intS = 0;
  private readonly ax = new Float64Array(9);

  /** `perTorque`: ankle target offset (rad) per newton-metre of one ankle's torque; `dt` the control step (s). */
  constructor(
    private readonly perTorque: number,
    private readonly dt: number,
  ) {}

  /**
   * Writes both legs' targets into t: l and r the ankles (world), (cf, cs) and (vf, vs) the centre
   * of mass and its velocity in the heading frame h, xiF the capture point's forward coordinate,
   * height the centre of mass over the ground, g gravity, the pelvis's pitch and roll, tg 1 + torsoGain.
   */
  targets(
    s: Sensors,
    h: Heading,
    q: CaptureParams,
    l: Float64Array,
    r: Float64Array,
    cf: number,
    cs: number,
    vf: number,
    vs: number,
    xiF: number,
    height: number,
    g: number,
    pelvisPitch: number,
    pelvisRoll: number,
    tg: number,
    t: Float32Array,
  ): void {
    const P = PART.pelvis;
    // Ankle strategy: the ankles' torque that holds the centre of mass as a pendulum of
    // stiffness ankleKp and damping ankleKd about comAhead, gravity's share included:
    // tau = m g x + m h (kp (x - x*) + kd v + ki * integral), split over both ankles.
    const mf = (fwdOf(h, l[0], l[2]) + fwdOf(h, r[0], r[2])) / 2,
      ms = (rightOf(h, l[0], l[2]) + rightOf(h, r[0], r[2])) / 2;
    const xf = cf - mf,
      xs = cs - ms;
    const ef = xf - q.comAhead;
    this.intF = clamp(this.intF + q.ankleKi * ef * this.dt, INTEGRAL_MAX);
    this.intS = clamp(this.intS + q.ankleKi * xs * this.dt, INTEGRAL_MAX);
    const m = BODY_MASS,
      k = this.perTorque / 2;
    const dF = -k * m * (g * xf + height * (q.ankleKp * (ef + this.intF) + q.ankleKd * vf));
    const dS = k * m * (g * xs + height * (q.ankleSideKp * (xs + this.intS) + q.ankleSideKd * vs));
    const lean = q.torsoLean + q.hipStrategy * (xiF - mf - q.comAhead);
    for (let leg = 0; leg < 2; leg++) {
      const thigh = leg === 0 ? PART.thighL : PART.thighR;
      partAxes(s.rot, thigh, this.ax);
      t[thigh * 3 + 2] = limbPitch(h, this.ax) - pelvisPitch + tg * (pelvisPitch + lean);
      // Sideways, each leg points from where its hip would be with the pelvis centred over the
      // feet down to its ankle: legs parallel when the feet are under the hips, splayed as wide
      // as they stand otherwise (legs held parallel over wide feet roll the feet onto their edges).
      const ank = leg === 0 ? l : r;
      const hipS = ms + (leg === 0 ? -HIP_SIDE : HIP_SIDE);
      const drop = s.pos[P * 3 + 1] + HIP_DOWN - ank[1];
      t[thigh * 3] = atan2(hipS - rightOf(h, ank[0], ank[2]), drop > 0.1 ? drop : 0.1) - pelvisRoll;
      t[(thigh + 1) * 3 + 2] = -q.standKnee;
      partAxes(s.rot, thigh + 1, this.ax);
      t[(thigh + 2) * 3 + 2] = -limbPitch(h, this.ax) + dF;
      t[(thigh + 2) * 3] = -limbRoll(h, this.ax) + dS;
    }
  }
}
