/**
 * A gait-style layer over the capture controller (capture.ts with its walking genes): the same
 * standing, stepping and foot placement, then the targets that make a step look like a person's
 * adjusted by the style genes (gait-style-params.ts):
 *
 * - arms: each shoulder swings against its own hip (flexion target from half the hips' difference,
 *   the hips measured in the pelvis's frame), the elbows bent further;
 * - swing knee: late in the step its target is blended toward near straight, so the foot lands on
 *   an extended knee instead of the crouch the leg's IK reaches the ground with;
 * - ankles: a share of the stance and swing ankles' foot-flat term (the foot level on the ground,
 *   whatever the shin does) replaced by a target relative to the shin, keeping the capture
 *   controller's balance, speed, heel-strike and push-off terms;
 * - trunk: the spine servoes the chest's pitch and roll toward vertical.
 *
 * The capture-human encoding appends a second block (gait-human-params.ts): a push-off that
 * plantarflexes the trailing ankle relative to the shin through toe-off and an extra
 * swing knee bend shaped over the swing.
 *
 * It reads the controller's step state through CaptureController.readStepState and never changes
 * its decisions. A style gene at 0 leaves its targets untouched (not even re-written), so an
 * all-zero style block is the capture-walk controller's trajectory to the bit, and an all-zero
 * second block capture-natural's. Only + - * / and exact-math's atan2 on these paths.
 */
import type { ActionFrame, ControlTask, Controller, Sensors } from './controller.ts';
import { CaptureController, type CaptureSettings } from './capture.ts';
import { CAPTURE_PARAM_COUNT } from './capture-params.ts';
import { CAPTURE_WALK_PARAM_COUNT } from './capture-walk-params.ts';
import { decodeGaitStyle, GAIT_STYLE_PARAM_COUNT, type GaitStyleParams } from './gait-style-params.ts';
import { decodeGaitHuman, GAIT_HUMAN_PARAM_COUNT, type GaitHumanParams } from './gait-human-params.ts';
import { limbPitch, limbRoll, partAxes, type Heading } from './frames.ts';
import { atan2 } from '../util/exact-math.ts';
import { clampTargets } from '../body/joints.ts';
import { jointRanges } from '../body/ranges.ts';
import { PART } from '../body/model.ts';

/** The capture-walk genome's length: the capture genes, then its walking genes. */
export const CAPTURE_WALK_LENGTH = CAPTURE_PARAM_COUNT + CAPTURE_WALK_PARAM_COUNT;
/** The capture-natural genome's length: capture-walk's, then the style genes. */
export const CAPTURE_NATURAL_LENGTH = CAPTURE_WALK_LENGTH + GAIT_STYLE_PARAM_COUNT;
/** The capture-human genome's length: capture-natural's, then the second style block. */
export const CAPTURE_HUMAN_LENGTH = CAPTURE_NATURAL_LENGTH + GAIT_HUMAN_PARAM_COUNT;
/** The knee flexion (rad) the swing knee's extension aims at: people land on about 5 degrees. */
const LAND_KNEE = 0.08;
/** The push-off's share while the trailing foot is still down rises over this much of the step. */
const PRE_RISE = 0.3;
/** The swing-phase span over which the extra swing knee bend falls back to 0 after its peak. */
const SWING_FLEX_FALL = 0.35;

export class GaitStyleController implements Controller {
  readonly period = 1;
  readonly closedLoop = true;
  private readonly inner: CaptureController;
  private readonly g: GaitStyleParams;
  /** The second style block (gait-human-params.ts); null for a capture-natural genome. */
  private readonly u: GaitHumanParams | null;
  /** The step phase at which the swing foot left the ground (the second block's push-off); -1 while it is down. */
  private liftPhase = -1;
  private readonly ranges: Float32Array;
  private readonly state = { swing: -1, phase: 0, airborne: false, walking: false };
  /** The pelvis's heading (its forward axis on the ground), recomputed every control step. */
  private readonly h: Heading = { hx: 1, hz: 0 };
  private readonly ax = new Float64Array(9);
  private readonly pelvisAx = new Float64Array(9);

  constructor(
    genome: Float32Array,
    task: Pick<ControlTask<CaptureSettings>, 'stepHz' | 'gravity' | 'target' | 'waypoints' | 'encoding' | 'body'>,
  ) {
    if (genome.length !== CAPTURE_NATURAL_LENGTH && genome.length !== CAPTURE_HUMAN_LENGTH)
      throw new RangeError(
        `gait-style genome has ${genome.length} floats; it needs ${CAPTURE_NATURAL_LENGTH} (capture-natural: capture-walk's ${CAPTURE_WALK_LENGTH} and ${GAIT_STYLE_PARAM_COUNT} style genes) or ${CAPTURE_HUMAN_LENGTH} (capture-human: and ${GAIT_HUMAN_PARAM_COUNT} more)`,
      );
    this.inner = new CaptureController(genome.subarray(0, CAPTURE_WALK_LENGTH), task);
    this.g = decodeGaitStyle(genome, CAPTURE_WALK_LENGTH);
    this.u = genome.length === CAPTURE_HUMAN_LENGTH ? decodeGaitHuman(genome, CAPTURE_NATURAL_LENGTH) : null;
    this.ranges = jointRanges(task.body);
  }

  steer(target: { x: number; z: number } | null, speed?: number | null): void {
    this.inner.steer(target, speed);
  }

  get zoneIndex(): number {
    return this.inner.zoneIndex;
  }

  control(s: Sensors, out: ActionFrame): boolean {
    const u = this.u;
    const changed = this.inner.control(s, out);
    const g = this.g;
    const st = this.state;
    const swingBefore = st.swing;
    this.inner.readStepState(st);
    // The lift-off's phase: kept while the same step's foot stays up, taken when it first is.
    if (u)
      this.liftPhase = !st.airborne ? -1 : st.swing === swingBefore && this.liftPhase >= 0 ? this.liftPhase : st.phase;
    const t = out.target;
    this.heading(s);
    let touched = false;
    if (g.armSwing !== 0) {
      const d = (this.hipFlexion(s, PART.thighR) - this.hipFlexion(s, PART.thighL)) / 2;
      t[PART.upperArmL * 3 + 2] += g.armSwing * d;
      t[PART.upperArmR * 3 + 2] -= g.armSwing * d;
      touched = true;
    }
    if (g.elbowBend !== 0) {
      t[PART.forearmL * 3 + 2] += g.elbowBend;
      t[PART.forearmR * 3 + 2] += g.elbowBend;
      touched = true;
    }
    if (g.trunkServo !== 0) {
      partAxes(s.rot, PART.chest, this.ax);
      // Half on each spine joint: + about z leans a part above its joint back, + about x tilts it right.
      const k = g.trunkServo / 2,
        pitch = limbPitch(this.h, this.ax),
        roll = limbRoll(this.h, this.ax);
      t[PART.abdomen * 3 + 2] -= k * pitch;
      t[PART.chest * 3 + 2] -= k * pitch;
      t[PART.abdomen * 3] -= k * roll;
      t[PART.chest * 3] -= k * roll;
      touched = true;
    }
    if (st.swing >= 0 && st.walking) touched = this.legs(s, t, st.swing, st.phase, st.airborne) || touched;
    if (touched) clampTargets(t, this.ranges);
    return changed;
  }

  /** The pelvis's heading (its forward axis on the ground) into this.h and its axes into pelvisAx. */
  private heading(s: Sensors): void {
    const pa = this.pelvisAx;
    partAxes(s.rot, PART.pelvis, pa);
    const n = Math.sqrt(pa[0] * pa[0] + pa[2] * pa[2]);
    if (n > 1e-9) {
      this.h.hx = pa[0] / n;
      this.h.hz = pa[2] / n;
    }
  }

  /** The second block's extra swing knee bend (before the style block's extension, which has the last word late in the swing). */
  private swingFlex(t: Float32Array, u: GaitHumanParams, sw: number, phase: number): void {
    const at = u.swingFlexAt;
    const bump =
      phase < at ? phase / at : phase < at + SWING_FLEX_FALL ? (at + SWING_FLEX_FALL - phase) / SWING_FLEX_FALL : 0;
    t[(sw + 1) * 3 + 2] -= u.swingFlex * bump;
  }

  /** The second block's push-off on the trailing (swing) leg, over whatever its ankle's target is by then. */
  private toeOff(t: Float32Array, u: GaitHumanParams, sw: number, phase: number, airborne: boolean): void {
    let w: number;
    if (!airborne) w = u.toeOffPre * (phase < PRE_RISE ? phase / PRE_RISE : 1);
    else {
      const after = phase - this.liftPhase;
      w = after < u.toeOffRelease ? u.toeOff * (1 - after / u.toeOffRelease) : 0;
    }
    if (w === 0) return;
    const k = (sw + 2) * 3 + 2;
    t[k] += w * (u.toeOffAngle - t[k]);
  }

  /** The swing knee's extension and the ankles' shin-relative share; whether it wrote a target. */
  private legs(s: Sensors, t: Float32Array, swing: number, phase: number, airborne: boolean): boolean {
    const g = this.g;
    const sw = swing === 0 ? PART.thighL : PART.thighR,
      stance = swing === 0 ? PART.thighR : PART.thighL;
    const u = this.u;
    let touched = false;
    if (u && u.swingFlex !== 0) {
      this.swingFlex(t, u, sw, phase);
      touched = true;
    }
    if (g.kneeExtend !== 0 && phase > g.kneeExtendFrom) {
      const ramp = phase >= 1 ? 1 : (phase - g.kneeExtendFrom) / (1 - g.kneeExtendFrom);
      const k = (sw + 1) * 3 + 2;
      t[k] += g.kneeExtend * ramp * (-LAND_KNEE - t[k]);
      touched = true;
    }
    if (g.stanceAnkleShin !== 0) {
      // The foot-flat term is -shin pitch: take its share back out and put the shin-relative angle in.
      partAxes(s.rot, stance + 1, this.ax);
      t[(stance + 2) * 3 + 2] += g.stanceAnkleShin * (limbPitch(this.h, this.ax) + g.stanceAnkleAngle);
      touched = true;
    }
    if (g.swingAnkleShin !== 0 && airborne) {
      partAxes(s.rot, sw + 1, this.ax);
      t[(sw + 2) * 3 + 2] += g.swingAnkleShin * limbPitch(this.h, this.ax);
      touched = true;
    }
    if (u && (u.toeOff !== 0 || u.toeOffPre !== 0)) {
      this.toeOff(t, u, sw, phase, airborne);
      touched = true;
    }
    return touched;
  }

  /** A hip's flexion: the thigh's long axis in the pelvis's frame (+ the knee forward). */
  private hipFlexion(s: Sensors, thigh: number): number {
    const a = this.ax,
      p = this.pelvisAx;
    partAxes(s.rot, thigh, a);
    return atan2(-(a[3] * p[0] + a[4] * p[1] + a[5] * p[2]), a[3] * p[3] + a[4] * p[4] + a[5] * p[5]);
  }
}
