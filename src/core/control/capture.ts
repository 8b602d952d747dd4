/**
 * The 'capture' encoding's controller: standing and stepping that balance by construction, from
 * the capture point (Pratt et al. 2006) and world-frame foot placement (Coros, Beaudoin, van de
 * Panne 2010), with a heading frame that pushes do not turn (SIMBICON's stance-hip servo).
 *
 * - Standing (both feet down): the centre of mass is held over the feet by the ankles (PD on its
 *   offset and velocity in the heading frame), the pelvis leans with the capture point's error
 *   (hip strategy), knees near straight, legs parallel.
 * - Once the capture point (x + v sqrt(h/g)) lies beyond the feet by stepMargin, in any
 *   direction, it steps: the swing foot goes to an inverted-pendulum step from the centre of mass
 *   (step = v sqrt(h/g + v^2/4g^2) per axis, times a gain, plus half the step width outward,
 *   clamped), re-aimed every control step, solved for hip and knee by two-link IK in the
 *   pelvis's actual frame (leg-ik.ts). A contact ends the step only past half of it.
 * - It stands again only with the capture point over the feet and the feet under the hips;
 *   otherwise the other leg steps (a closing step, or the next recovery step).
 * - The stance hip holds the pelvis's lean, roll and heading (target = its current angle plus
 *   torsoGain times the pelvis's error): the desired heading, not the pelvis's yaw, so a push's
 *   twist is servoed back instead of turning the frame the feedback is measured in.
 * - Walking (a target beyond standRadius, with targetSpeed): steps go on, each shortened by
 *   walkPlaceShare seconds of the wanted velocity, the pelvis leaning into it, the heading turning
 *   toward the flag at a bounded rate (capture-route.ts).
 * - The walking genes (capture-walk-params.ts, the capture-walk encoding; a 25-float capture
 *   genome has none and runs exactly as before): a speed ramp, the stance ankle on the speed
 *   error and pushing off late in the step, heel strike, swing knee bend, an early swing target,
 *   step timing that hurries when the target is out of reach, a swing foot that lands at once
 *   when pushed toward the stance side, and touchdowns gated by the foot's height and place.
 *
 * Only + - * / sqrt and exact-math's atan2 on these paths.
 */
import type { ActionFrame, ControlTask, Controller, Sensors } from './controller.ts';
import { FlagRoute } from './capture-route.ts';
import { clamp, feetUnderHips, firstLeg, insideFeet, wrap } from './capture-support.ts';
import { atan2 } from '../util/exact-math.ts';
import { clampTargets } from '../body/joints.ts';
import { jointRanges } from '../body/ranges.ts';
import { BODY_MASS, JOINTS, PART, PARTS } from '../body/model.ts';
import { CAPTURE_PARAM_COUNT, decodeCapture, type CaptureParams } from './capture-params.ts';
import { CAPTURE_WALK_PARAM_COUNT, decodeCaptureWalk, type CaptureWalkParams } from './capture-walk-params.ts';
import { CAPTURE_RECOVER_PARAM_COUNT, crossWidth, decodeCaptureRecover, MIN_WIDTH } from './capture-recover-params.ts';
import { stanceYieldBend, type CaptureRecoverParams } from './capture-recover-params.ts';
import { anklePos, fwdOf, limbPitch, limbRoll, partAxes, rightOf, SOLE, yawOf, type Heading } from './frames.ts';
import { legIk, type LegAngles } from './leg-ik.ts';

/** The ankle joint's height above the sole (m). */
const ANKLE_HEIGHT = JOINTS.find((j) => j.child === PART.footL)!.anchor[1];
/** The hip joints relative to the pelvis's centre (its local frame): down and to each side. */
const HIP_DOWN = JOINTS.find((j) => j.child === PART.thighL)!.anchor[1] - PARTS[PART.pelvis].center[1];
const HIP_SIDE = JOINTS.find((j) => j.child === PART.thighR)!.anchor[2];
/** A step's touchdown can end it only past this share of its time (cartwheel-3d's gating). */
const TOUCHDOWN_AFTER = 0.5;
/** A step not ended by contact ends at this multiple of its time (the foot reaches down meanwhile). */
const STEP_TIMEOUT = 1.8;
/** The swing ankle's target this far below the ground once its time is up: it reaches for the ground. */
const REACH_DOWN = 0.03;
/** The swing ankle reaches the landing point's horizontal place by this share of the step (then only lowers). */
const SWING_REACH = 0.5;
/** Walking genes: a touchdown before the step's time is up counts within this of the landing point, fore and aft (m). */
const LAND_SHORT = 0.1;
/** The heading turns toward the flag at most this fast (rad/s, as a share of the unit vector per second). */
const TURN_RATE = 1.0;

/**
 * The joint motors reach their strength this far (rad) from their target (sim/world.ts
 * MOTOR_SATURATION): a target offset of d asks for strength * d / MOTOR_SATURATION. The ankle
 * laws below are written as torques and turned into target offsets with it.
 */
const MOTOR_SATURATION = 0.3;
/** The integral term's hold on the centre of mass is at most this many metres of offset. */
const INTEGRAL_MAX = 0.15;

const Mode = { stand: 0, step: 1 } as const;
type Mode = (typeof Mode)[keyof typeof Mode];

export interface CaptureSettings {
  standRadius?: number;
  targetSpeed?: number;
}

export class CaptureController implements Controller {
  readonly period = 1;
  readonly closedLoop = true;
  private readonly q: CaptureParams;
  /** The task's joint ranges (body/ranges.ts): the model's unless task.body widens the hips. */
  private readonly ranges: Float32Array;
  /** The walking genes (capture-walk-params.ts); null for a 25-gene capture genome, which runs as it always has. */
  private readonly w: CaptureWalkParams | null;
  /** The recovery genes (capture-recover-params.ts); null unless the genome holds them (capture-recover). */
  private readonly x: CaptureRecoverParams | null;
  /** Walking genes only: the step's phase (0 at lift-off, 1 at its nominal end), advanced faster when it hurries. */
  private phase = 0;
  /** Walking genes only: the swing foot lands now, where it is (a push toward the stance side). */
  private landNow = false;
  private landF = 0;
  private landS = 0;
  /** Walking genes only: the wanted speed as it ramps up (m/s). */
  private wantNow = 0;
  /** Walking genes only: the landing point's forward coordinate last control step (heading frame). */
  private targetF = 0;
  /** The capture point's forward coordinate this control step (heading frame). */
  private xiF = 0;
  private readonly dt: number;
  private readonly gravity: number;
  private readonly route: FlagRoute;
  private mode: Mode = Mode.stand;
  /** The stepping leg: 0 left, 1 right. */
  private swing = 0;
  private stepStart = 0;
  private stepTime = 0;
  /** Whether the swing foot has left the ground since the step began (a touchdown needs it). */
  private airborne = false;
  /** Where the swing ankle lifted off (x, z). */
  private liftX = 0;
  private liftZ = 0;
  /** The desired heading (unit vector on the ground); started from the pelvis at the first control step. */
  private readonly h: Heading = { hx: 1, hz: 0 };
  private started = false;
  /** Whether it walked toward a flag at the last control step (readStepState). */
  private walkNow = false;
  /** Ankle target offset (rad) per newton-metre of one ankle's torque. */
  private readonly perTorque: number;
  /** The ankle law's integral of the centre of mass's offset (m, forward and sideways). */
  private intF = 0;
  private intS = 0;
  // Scratch.
  private readonly ax = new Float64Array(9);
  private readonly pelvisAx = new Float64Array(9);
  private readonly ankL = new Float64Array(3);
  private readonly ankR = new Float64Array(3);
  private readonly ik: LegAngles = { hipFlex: 0, hipSide: 0, knee: 0 };

  constructor(
    genome: Float32Array,
    task: Pick<ControlTask<CaptureSettings>, 'stepHz' | 'gravity' | 'target' | 'waypoints' | 'encoding' | 'body'>,
  ) {
    const full = CAPTURE_PARAM_COUNT + CAPTURE_WALK_PARAM_COUNT,
      recover = full + CAPTURE_RECOVER_PARAM_COUNT;
    if (genome.length !== CAPTURE_PARAM_COUNT && genome.length !== full && genome.length !== recover)
      throw new RangeError(
        `capture genome has ${genome.length} floats; it needs ${CAPTURE_PARAM_COUNT} (capture), ${full} (capture-walk) or ${recover} (capture-recover)`,
      );
    this.q = decodeCapture(genome);
    this.ranges = jointRanges(task.body);
    this.w = genome.length >= full ? decodeCaptureWalk(genome, CAPTURE_PARAM_COUNT) : null;
    this.x = genome.length === recover ? decodeCaptureRecover(genome, full) : null;
    this.dt = 1 / task.stepHz;
    this.gravity = -task.gravity;
    this.route = new FlagRoute(
      [
        ...(task.waypoints ?? []).map((w) => ({ ...w })),
        { x: task.target.x, z: task.target.z, radius: task.target.radius },
      ],
      task.encoding.targetSpeed ?? 0,
      task.encoding.standRadius ?? 0,
    );
    const torqueScale = (task.encoding as { torqueScale?: number }).torqueScale ?? 1;
    this.perTorque = MOTOR_SATURATION / (torqueScale * PARTS[PART.footL].maxTorque);
  }

  /** Play mode: a new flag and wanted speed (null: 0, stand where it is). */
  steer(target: { x: number; z: number } | null, speed?: number | null): void {
    if (target) this.route.retarget(target.x, target.z);
    if (speed !== undefined) this.route.speed = speed ?? 0;
  }

  get zoneIndex(): number {
    return this.route.leg;
  }

  control(s: Sensors, out: ActionFrame): boolean {
    const q = this.q;
    const P = PART.pelvis;
    partAxes(s.rot, P, this.pelvisAx);
    if (!this.started) {
      const a = this.pelvisAx,
        n = Math.sqrt(a[0] * a[0] + a[2] * a[2]);
      if (n > 1e-9) {
        this.h.hx = a[0] / n;
        this.h.hz = a[2] / n;
      }
      this.started = true;
    }
    this.route.nextZone(s);
    const walk = this.route.walking(s);
    this.walkNow = walk;
    if (walk) this.route.turn(s, this.h, this.dt);
    const h = this.h;
    anklePos(s.pos, s.rot, PART.footL, this.ax, this.ankL);
    anklePos(s.pos, s.rot, PART.footR, this.ax, this.ankR);
    const l = this.ankL,
      r = this.ankR;
    // Ground level under the feet, the centre of mass's height over it and its capture point.
    const ground = (l[1] < r[1] ? l[1] : r[1]) - ANKLE_HEIGHT;
    let height = s.com[1] - ground;
    if (height < 0.3) height = 0.3;
    const g = this.gravity > 0 ? this.gravity : 9.81;
    const tc = Math.sqrt(height / g);
    const vf = fwdOf(h, s.comVel[0], s.comVel[2]),
      vs = rightOf(h, s.comVel[0], s.comVel[2]);
    const cf = fwdOf(h, s.com[0], s.com[2]),
      cs = rightOf(h, s.com[0], s.com[2]);
    const xiF = cf + vf * tc,
      xiS = cs + vs * tc;
    this.xiF = xiF;
    const w = this.w;
    let want = walk ? this.route.wantedSpeed(s) : 0;
    if (w) {
      // The wanted speed ramps up from standing at accel (it drops at once: stopping is the stand's job).
      const up = this.wantNow + w.accel * this.dt;
      this.wantNow = want < up ? want : up;
      want = this.wantNow;
    }

    // Transitions.
    if (this.mode === Mode.stand) {
      if (walk || !insideFeet(this.h, this.ankL, this.ankR, xiF, xiS, q.stepMargin, q.stepMarginSide))
        this.startStep(s, firstLeg(this.h, this.ankL, this.ankR, xiS, cs));
    } else if (w) {
      this.stepTransitions(s, w, xiS, walk);
    } else {
      const elapsed = (s.step - this.stepStart) * this.dt;
      const contact = this.swing === 0 ? s.contactL : s.contactR;
      if (!contact) this.airborne = true;
      // A touchdown: the swing foot back on the ground after leaving it, past half the step.
      const touchdown = contact && this.airborne && elapsed >= TOUCHDOWN_AFTER * this.stepTime;
      if (touchdown || elapsed >= STEP_TIMEOUT * this.stepTime) {
        if (
          !walk &&
          insideFeet(this.h, this.ankL, this.ankR, xiF, xiS, 0, 0) &&
          feetUnderHips(this.h, this.ankL, this.ankR, q.stepWidth)
        )
          this.mode = Mode.stand;
        else this.startStep(s, 1 - this.swing);
      }
    }

    const t = out.target;
    t.fill(0);
    const pelvisPitch = limbPitch(h, this.pelvisAx),
      pelvisRoll = limbRoll(h, this.pelvisAx),
      pelvisYaw = yawOf(this.pelvisAx);
    const wantYaw = atan2(-h.hz, h.hx);
    const tg = 1 + q.torsoGain;

    if (this.mode === Mode.stand) {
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
    } else {
      const sw = this.swing === 0 ? PART.thighL : PART.thighR,
        st = this.swing === 0 ? PART.thighR : PART.thighL;
      const side = this.swing === 0 ? -1 : 1; // the swing leg's outward direction along "right"
      const stAnk = this.swing === 0 ? r : l;
      const elapsed = (s.step - this.stepStart) * this.dt;
      const phase = w ? this.phase : elapsed / this.stepTime;
      // Where the swing ankle should land: the inverted-pendulum step from the centre of mass.
      const g2 = 4 * g * g;
      const gainS = w && walk ? w.walkStepGainSide : q.stepGainSide;
      let stepF = q.stepGainFwd * vf * Math.sqrt(height / g + (vf * vf) / g2) - q.walkPlaceShare * want;
      let stepS = gainS * vs * Math.sqrt(height / g + (vs * vs) / g2) + (side * q.stepWidth) / 2;
      if (w) {
        // Step timing: the farther the target lies out of reach, the sooner the step ends (never later).
        const out =
          (stepF > q.stepMax ? stepF - q.stepMax : stepF < -q.stepMax ? -q.stepMax - stepF : 0) +
          (stepS > q.stepMax ? stepS - q.stepMax : stepS < -q.stepMax ? -q.stepMax - stepS : 0);
        this.phase += (this.dt / this.stepTime) * (1 + w.hurry * out);
      }
      stepF = stepF > q.stepMax ? q.stepMax : stepF < -q.stepMax ? -q.stepMax : stepF;
      stepS = stepS > q.stepMax ? q.stepMax : stepS < -q.stepMax ? -q.stepMax : stepS;
      let pf = cf + stepF,
        ps = cs + stepS;
      const stS = rightOf(h, stAnk[0], stAnk[2]);
      // A crossing step (recovery genes only) once the capture point passes the stance foot's outer edge.
      const minW = this.x ? crossWidth(this.x.crossStep, side, xiS, stS, SOLE.halfWidth) : MIN_WIDTH;
      if (side * (ps - stS) < minW) ps = stS + side * minW;
      if (w && this.landNow) {
        pf = this.landF;
        ps = this.landS;
      }
      this.targetF = pf;
      // The swing ankle's path: from lift-off toward the landing point, lifted mid-step.
      const liftF = fwdOf(h, this.liftX, this.liftZ),
        liftS = rightOf(h, this.liftX, this.liftZ);
      const reach = w && walk ? w.swingReach : SWING_REACH;
      const blend = phase >= reach ? 1 : phase / reach;
      const af = liftF + (pf - liftF) * blend,
        as = liftS + (ps - liftS) * blend;
      const up = phase < 0.3 ? phase / 0.3 : phase < 0.7 ? 1 : phase < 1 ? (1 - phase) / 0.3 : 0;
      const ay = ground + ANKLE_HEIGHT + (phase < 1 ? q.liftHeight * up : -REACH_DOWN);
      // World point -> the hip's frame -> two-link IK.
      const wx = af * h.hx - as * h.hz,
        wz = af * h.hz + as * h.hx;
      const pa = this.pelvisAx,
        hipSide = this.swing === 0 ? -HIP_SIDE : HIP_SIDE;
      const hx = s.pos[P * 3] + HIP_DOWN * pa[3] + hipSide * pa[6],
        hy = s.pos[P * 3 + 1] + HIP_DOWN * pa[4] + hipSide * pa[7],
        hz = s.pos[P * 3 + 2] + HIP_DOWN * pa[5] + hipSide * pa[8];
      const dx = wx - hx,
        dy = ay - hy,
        dz = wz - hz;
      legIk(
        dx * pa[0] + dy * pa[1] + dz * pa[2],
        dx * pa[3] + dy * pa[4] + dz * pa[5],
        dx * pa[6] + dy * pa[7] + dz * pa[8],
        this.ik,
      );
      t[sw * 3 + 2] = this.ik.hipFlex;
      t[sw * 3] = this.ik.hipSide;
      t[(sw + 1) * 3 + 2] = -this.ik.knee;
      partAxes(s.rot, sw + 1, this.ax);
      t[(sw + 2) * 3 + 2] = -limbPitch(h, this.ax);
      t[(sw + 2) * 3] = -limbRoll(h, this.ax);
      if (w && walk) {
        // Swing knee flexion early in the swing, heel first at its end, push-off while the foot is still down.
        const bend = phase < 0.25 ? phase / 0.25 : phase < 0.6 ? (0.6 - phase) / 0.35 : 0;
        t[(sw + 1) * 3 + 2] -= w.swingKnee * bend;
        const heel = phase < 0.5 ? 0 : phase < 0.7 ? (phase - 0.5) / 0.2 : 1;
        t[(sw + 2) * 3 + 2] += w.heelStrike * heel;
        if (!this.airborne && phase < w.pushOffShare) t[(sw + 2) * 3 + 2] -= w.pushOff;
      }
      // Stance leg: the hip servoes the pelvis's lean, roll and heading.
      const lean = q.torsoLean + q.walkLean * want;
      partAxes(s.rot, st, this.ax);
      t[st * 3 + 2] = limbPitch(h, this.ax) - pelvisPitch + tg * (pelvisPitch + lean);
      t[st * 3] = limbRoll(h, this.ax) - pelvisRoll + tg * pelvisRoll;
      partAxes(s.rot, st + 2, this.ax);
      const footYaw = yawOf(this.ax);
      t[st * 3 + 1] = wrap(footYaw - pelvisYaw) + tg * wrap(pelvisYaw - wantYaw);
      t[(st + 1) * 3 + 2] = -q.stanceKnee;
      if (this.x) t[(st + 1) * 3 + 2] -= stanceYieldBend(this.x.stanceYield, phase);
      partAxes(s.rot, st + 1, this.ax);
      const ef = cf - fwdOf(h, stAnk[0], stAnk[2]) - q.comAhead;
      t[(st + 2) * 3 + 2] = -limbPitch(h, this.ax) - q.stanceAnkleKp * this.perTorque * BODY_MASS * g * ef;
      if (w && walk) {
        // The stance ankle regulates the speed (toe down when faster than wanted) and pushes off
        // over the step's last pushOffShare.
        const late = phase - (1 - w.pushOffShare);
        const push = late <= 0 ? 0 : late >= w.pushOffShare ? 1 : late / w.pushOffShare;
        t[(st + 2) * 3 + 2] -= w.ankleSpeed * this.perTorque * BODY_MASS * g * (vf - want) * tc + w.pushOff * push;
      }
      t[(st + 2) * 3] = -limbRoll(h, this.ax);
    }
    this.upperBody(t);
    clampTargets(t, this.ranges);
    return true;
  }

  /** Read-only step state for a layer over this controller (gait-style.ts): swing leg (-1 standing), phase (walking genes), foot up yet, walking. */
  readStepState(out: { swing: number; phase: number; airborne: boolean; walking: boolean }): void {
    out.swing = this.mode === Mode.step ? this.swing : -1;
    out.phase = this.phase;
    out.airborne = this.airborne;
    out.walking = this.walkNow;
  }

  private upperBody(t: Float32Array): void {
    const q = this.q;
    t[PART.upperArmL * 3] = q.armOut;
    t[PART.upperArmR * 3] = -q.armOut;
    t[PART.forearmL * 3 + 2] = q.elbow;
    t[PART.forearmR * 3 + 2] = q.elbow;
  }

  /**
   * A step's end with the walking genes: timed by its phase (which hurries when the capture point
   * runs away), ended by a loaded touchdown (contact with the ankle down near its standing height)
   * past half the step, or at once when the swing foot lands now; a push toward the stance side
   * (the capture point beyond the stance foot's outer edge) lands the swing foot now, or, if it
   * has not left the ground yet, ends the step so the outer leg swings.
   */
  private stepTransitions(s: Sensors, w: CaptureWalkParams, xiS: number, walk: boolean): void {
    const contact = this.swing === 0 ? s.contactL : s.contactR;
    if (!contact) this.airborne = true;
    const sw = this.swing === 0 ? this.ankL : this.ankR,
      st = this.swing === 0 ? this.ankR : this.ankL;
    const h = this.h;
    const side = this.swing === 0 ? -1 : 1;
    const beyond = -side * (xiS - rightOf(h, st[0], st[2])) - SOLE.halfWidth;
    // With the recovery genes a swing foot not yet lifted keeps its step (crossing, crossWidth): the
    // outer foot has just landed and bears the body, so a step of it never leaves the ground.
    if (!this.landNow && beyond > w.abortMargin && !(this.x && !this.airborne)) {
      if (!this.airborne) {
        this.startStep(s, 1 - this.swing);
        return;
      }
      this.landNow = true;
      this.landF = fwdOf(h, sw[0], sw[2]);
      this.landS = rightOf(h, sw[0], sw[2]);
      if (this.phase < 1) this.phase = 1;
    }
    const ground = (sw[1] < st[1] ? sw[1] : st[1]) - ANKLE_HEIGHT;
    const loaded = contact && this.airborne && sw[1] - ground - ANKLE_HEIGHT <= w.landHeight;
    // Before its time is up, a touchdown counts only near the landing point (not a foot dragged short of it).
    const near = this.phase >= 1 || fwdOf(h, sw[0], sw[2]) >= this.targetF - LAND_SHORT;
    const touchdown = loaded && (this.landNow || (this.phase >= TOUCHDOWN_AFTER && near));
    if (touchdown || this.phase >= STEP_TIMEOUT) {
      if (
        !walk &&
        insideFeet(h, this.ankL, this.ankR, this.xiF, xiS, 0, 0) &&
        feetUnderHips(h, this.ankL, this.ankR, this.q.stepWidth)
      )
        this.mode = Mode.stand;
      else this.startStep(s, 1 - this.swing);
    }
  }

  /** Starts a step of `leg` from the swing ankle's current place. */
  private startStep(s: Sensors, leg: number): void {
    this.phase = 0;
    this.landNow = false;
    this.mode = Mode.step;
    this.intF = this.intS = 0;
    this.airborne = false;
    this.swing = leg;
    this.stepStart = s.step;
    const a = leg === 0 ? this.ankL : this.ankR;
    this.liftX = a[0];
    this.liftZ = a[2];
    this.stepTime = this.route.walking(s) ? this.q.walkSwingTime : this.q.swingTime;
  }
}
