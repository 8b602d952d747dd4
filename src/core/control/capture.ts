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
import { FlagRoute, type RouteSettings } from './capture-route.ts';
import { feetUnderHips, firstLeg, insideFeet, STAND_STAGGER, wrap } from './capture-support.ts';
import { atan2 } from '../util/exact-math.ts';
import { clampTargets } from '../body/joints.ts';
import { jointRanges } from '../body/ranges.ts';
import { BODY_MASS, JOINTS, PART, PARTS } from '../body/model.ts';
import { CAPTURE_PARAM_COUNT, decodeCapture, type CaptureParams } from './capture-params.ts';
import { CAPTURE_WALK_PARAM_COUNT, decodeCaptureWalk, type CaptureWalkParams } from './capture-walk-params.ts';
import { CAPTURE_RECOVER_PARAM_COUNT, crossWidth, decodeCaptureRecover, MIN_WIDTH } from './capture-recover-params.ts';
import { stanceYieldBend, type CaptureRecoverParams } from './capture-recover-params.ts';
import { CAPTURE_SHIFT_PARAM_COUNT, decodeCaptureShift, type CaptureShiftParams } from './capture-shift-params.ts';
import { Lift, liftDecision, swingShare } from './capture-shift-params.ts';
import { anklePos, fwdOf, limbPitch, limbRoll, partAxes, rightOf, SOLE, yawOf, type Heading } from './frames.ts';
import { type LegAngles } from './leg-ik.ts';
import { HIP_SIDE, swingLegTargets } from './capture-swing.ts';
import { StandLegs } from './capture-stand.ts';

/** The ankle joint's height above the sole (m). */
const ANKLE_HEIGHT = JOINTS.find((j) => j.child === PART.footL)!.anchor[1];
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

const Mode = { stand: 0, step: 1 } as const;
type Mode = (typeof Mode)[keyof typeof Mode];

/** The capture encodings' own settings (encodings/capture.ts): the route's (capture-route.ts) and the stand's. */
export interface CaptureSettings extends RouteSettings {
  standStagger?: number;
  unloadedStep?: number;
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
  /** The weight-shift genes (capture-shift-params.ts); null unless the genome holds them (capture-shift). */
  private readonly sh: CaptureShiftParams | null;
  /** Shift genes: the physics step since which the step's leg is held down (its load moving off); -1 lifted. */
  private holdFrom = -1;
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
  /** Standing's legs and its ankle law's integral (capture-stand.ts). */
  private readonly stand: StandLegs;
  /** How far apart fore and aft (m) the feet may be for a step to end in standing (feetUnderHips). */
  private readonly stagger: number;
  /** Fore-aft stagger (m) beyond which a recovery's first step is the unloaded foot's (firstLeg); -1: never. */
  private readonly unloadedStep: number;
  /** The walk back's direction to the flag (heading frame), when walkingBack. */
  private readonly toFlag = { f: 0, s: 0 };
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
      recover = full + CAPTURE_RECOVER_PARAM_COUNT,
      shift = recover + CAPTURE_SHIFT_PARAM_COUNT;
    if (![CAPTURE_PARAM_COUNT, full, recover, shift].includes(genome.length))
      throw new RangeError(
        `capture genome has ${genome.length} floats; it needs ${CAPTURE_PARAM_COUNT} (capture), ${full} (capture-walk), ${recover} (capture-recover) or ${shift} (capture-shift)`,
      );
    this.q = decodeCapture(genome);
    this.ranges = jointRanges(task.body);
    this.w = genome.length >= full ? decodeCaptureWalk(genome, CAPTURE_PARAM_COUNT) : null;
    this.x = genome.length >= recover ? decodeCaptureRecover(genome, full) : null;
    this.sh = genome.length === shift ? decodeCaptureShift(genome, recover) : null;
    this.dt = 1 / task.stepHz;
    this.gravity = -task.gravity;
    this.route = new FlagRoute(
      [
        ...(task.waypoints ?? []).map((w) => ({ ...w })),
        { x: task.target.x, z: task.target.z, radius: task.target.radius },
      ],
      task.encoding,
    );
    const torqueScale = (task.encoding as { torqueScale?: number }).torqueScale ?? 1;
    this.perTorque = MOTOR_SATURATION / (torqueScale * PARTS[PART.footL].maxTorque);
    this.stand = new StandLegs(this.perTorque, this.dt);
    this.stagger = task.encoding.standStagger ?? STAND_STAGGER;
    this.unloadedStep = task.encoding.unloadedStep ?? -1;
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
    const walk = this.route.walking(s, this.mode === Mode.stand);
    this.walkNow = walk;
    const back = walk && this.route.walkingBack(s, this.h, this.toFlag);
    if (walk && !back) this.route.turn(s, this.h, this.dt);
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
    // The walk back (walkBack): the wanted velocity toward the flag, forward and sideways.
    let wantS = 0;
    if (back) {
      wantS = want * this.toFlag.s;
      want *= this.toFlag.f;
    }

    // Transitions.
    if (this.mode === Mode.stand) {
      if (walk || !insideFeet(this.h, this.ankL, this.ankR, xiF, xiS, q.stepMargin, q.stepMarginSide))
        this.startStep(s, firstLeg(this.h, this.ankL, this.ankR, xiS, cs, cf, this.unloadedStep));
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
          feetUnderHips(this.h, this.ankL, this.ankR, q.stepWidth, this.stagger)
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
      // Ankle and hip strategy (capture-stand.ts).
      this.stand.targets(s, h, q, l, r, cf, cs, vf, vs, xiF, height, g, pelvisPitch, pelvisRoll, tg, t);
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
      if (this.sh && walk) stepF -= this.sh.placeSpeed * (want - vf);
      let stepS = gainS * vs * Math.sqrt(height / g + (vs * vs) / g2) + (side * q.stepWidth) / 2;
      if (back) stepS -= q.walkPlaceShare * wantS;
      if (w && this.holdFrom < 0) {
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
      // World point -> the hip's frame -> two-link IK (capture-swing.ts).
      const wx = af * h.hx - as * h.hz,
        wz = af * h.hz + as * h.hx;
      const hipSide = this.swing === 0 ? -HIP_SIDE : HIP_SIDE;
      swingLegTargets(s.pos, s.rot, h, this.pelvisAx, sw, hipSide, wx, ay, wz, this.ax, this.ik, t);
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
    if (this.holdFrom >= 0 && this.held(s, xiS)) return;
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
        feetUnderHips(h, this.ankL, this.ankR, this.q.stepWidth, this.stagger)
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
    this.stand.intF = this.stand.intS = 0;
    this.airborne = false;
    this.swing = leg;
    this.stepStart = s.step;
    const a = leg === 0 ? this.ankL : this.ankR;
    this.liftX = a[0];
    this.liftZ = a[2];
    this.stepTime = this.walkNow ? this.q.walkSwingTime : this.q.swingTime;
    if (this.sh && this.sh.shiftMax > 0) this.holdFrom = s.step;
  }

  /** Shift genes: whether the step's leg stays down while its load moves off it (liftDecision); else it lifts from where it is, or the other leg does. */
  private held(s: Sensors, xiS: number): boolean {
    const [sw, st] = this.swing === 0 ? [this.ankL, this.ankR] : [this.ankR, this.ankL];
    const down = this.swing === 0 ? s.contactL : s.contactR;
    const d = liftDecision(
      this.sh!,
      swingShare(this.h, st, sw, this.xiF, xiS),
      down,
      (s.step - this.holdFrom) * this.dt,
    );
    if (d === Lift.hold) return true;
    if (d === Lift.swap) this.swing = 1 - this.swing;
    const a = this.swing === 0 ? this.ankL : this.ankR;
    this.liftX = a[0];
    this.liftZ = a[2];
    this.holdFrom = -1;
    return false;
  }
}
