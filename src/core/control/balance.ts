/**
 * The 'balance' encoding's controller: a SIMBICON-style walker (Yin, Loken, van de Panne 2007),
 * written for this model and its joint motors.
 *
 * - A finite-state machine of two states per step: swing (ends after `stateTime`), then landing
 *   (ends when the swing foot touches the ground, or after `landingTime`); then the legs swap
 *   roles and the same two states run mirrored.
 * - Per state, targets for the swing hip, swing knee, swing ankle, stance knee and stance ankle.
 * - The pelvis (the torso's root) and the swing thigh are tracked in the world's heading frame:
 *   the swing hip's motor target is the thigh's desired world angle minus the pelvis's, and the
 *   stance hip's target is its current angle corrected by the pelvis's error from its desired
 *   lean, so the stance hip takes whatever torque keeps the pelvis upright (SIMBICON's
 *   tau_stance = -tau_torso - tau_swing, done by the position motor against the planted leg).
 * - Balance feedback on the swing hip: theta = theta0 + cd * d + cv * v, sagittal and coronal,
 *   d the centre of mass's horizontal offset from the stance ankle, v its velocity.
 * - Heading: the stance hip turns the pelvis toward the target, the swing hip points the swing
 *   thigh that way; arms swing against the legs.
 *
 * Angles come from the bodies' quaternions by plain arithmetic and exact-math's atan2.
 * Joint conventions (model.ts): about z (lateral) + flexes a hip, - bends a knee, + lifts the
 * toes; about x (forward) + abducts the left hip, - the right one.
 */
import type { ActionFrame, ControlTask, Controller, Sensors } from './controller.ts';
import { atan2 } from '../util/exact-math.ts';
import { clampTargets, JOINT_RANGES } from '../body/joints.ts';
import { JOINTS, PART, PARTS } from '../body/model.ts';

/** One controller parameter: gene value -1 maps to lo, 0 to nominal, +1 to hi (piecewise linear). */
export interface BalanceParam {
  name: BalanceParamName;
  lo: number;
  nominal: number;
  hi: number;
  description: string;
}

const p = (name: BalanceParamName, lo: number, nominal: number, hi: number, description: string): BalanceParam => ({
  name,
  lo,
  nominal,
  hi,
  description,
});

/**
 * The parameters, in genome order. The nominal values (the all-zero genome) are a hand-set
 * controller; ranges are wide enough for the GA to find other gaits. Angles in radians.
 */
/** Every parameter's name: a typed record of them (BalanceParams) is what the controller reads. */
export type BalanceParamName =
  | 'stateTime'
  | 'landingTime'
  | 'torsoLean'
  | 'chestLean'
  | 'swingHip0'
  | 'swingHip1'
  | 'swingKnee0'
  | 'swingKnee1'
  | 'swingAnkle0'
  | 'swingAnkle1'
  | 'stanceKnee0'
  | 'stanceKnee1'
  | 'stanceAnkle0'
  | 'stanceAnkle1'
  | 'cd0'
  | 'cd1'
  | 'cv0'
  | 'cv1'
  | 'hipAbduction'
  | 'cdSide'
  | 'cvSide'
  | 'pelvisRoll'
  | 'stanceAnkleSide'
  | 'stanceAnkleFwd'
  | 'ankleDamp'
  | 'heading'
  | 'armSwing'
  | 'armOut'
  | 'elbow'
  | 'neck'
  | 'landingMin'
  | 'torsoGain'
  | 'stanceHipDamp'
  | 'swingHipDamp';
export type BalanceParams = Record<BalanceParamName, number>;

export const BALANCE_PARAMS: readonly BalanceParam[] = [
  p('stateTime', 0.12, 0.3, 0.6, 'seconds of the swing state'),
  p('landingTime', 0.05, 0.3, 0.8, 'longest landing state (s); it ends earlier on swing-foot contact'),
  p('torsoLean', -0.2, 0.05, 0.4, 'pelvis forward lean held through the stance hip (world)'),
  p('chestLean', -0.3, 0, 0.4, 'spine forward bend (both spine joints)'),
  p('swingHip0', -0.4, 0.5, 1.2, 'swing state: swing thigh forward angle (world)'),
  p('swingHip1', -0.4, 0.2, 1.2, 'landing state: swing thigh forward angle (world)'),
  p('swingKnee0', 0, 1.0, 2.0, 'swing state: swing knee bend'),
  p('swingKnee1', 0, 0.05, 1.5, 'landing state: swing knee bend'),
  p('swingAnkle0', -0.4, 0.2, 0.7, 'swing state: swing foot toes-up angle (world)'),
  p('swingAnkle1', -0.4, 0, 0.7, 'landing state: swing foot toes-up angle (world)'),
  p('stanceKnee0', 0, 0.05, 1.0, 'swing state: stance knee bend'),
  p('stanceKnee1', 0, 0.1, 1.0, 'landing state: stance knee bend'),
  p('stanceAnkle0', -0.5, 0, 0.5, 'swing state: stance ankle toes-up angle (relative to the shin)'),
  p('stanceAnkle1', -0.5, 0, 0.5, 'landing state: stance ankle toes-up angle (relative to the shin)'),
  p('cd0', -1, 0, 3, 'swing state: sagittal swing-hip gain on the centre of mass offset (rad/m)'),
  p('cd1', -1, 2.2, 4, 'landing state: sagittal swing-hip gain on the centre of mass offset (rad/m)'),
  p('cv0', -1, 0.2, 2, 'swing state: sagittal swing-hip gain on the centre of mass velocity (rad s/m)'),
  p('cv1', -1, 0, 2, 'landing state: sagittal swing-hip gain on the centre of mass velocity (rad s/m)'),
  p('hipAbduction', -0.2, 0.05, 0.4, 'swing thigh outward angle (world, coronal)'),
  p('cdSide', -1, 1, 4, 'coronal swing-hip gain on the centre of mass offset (rad/m)'),
  p('cvSide', -1, 0.3, 2, 'coronal swing-hip gain on the centre of mass velocity (rad s/m)'),
  p('pelvisRoll', -0.2, 0, 0.2, 'pelvis tilt toward the stance side held through the stance hip (world)'),
  p('stanceAnkleSide', -2, 0, 2, 'stance ankle roll per metre of sideways centre of mass offset'),
  p('stanceAnkleFwd', -3, 0, 3, 'stance ankle toes-down per metre of forward centre of mass offset'),
  p('ankleDamp', 0, 0.2, 1, 'seconds of centre of mass velocity added to its offset in the ankle feedback'),
  p('heading', 0, 1, 2, 'gain of the turn toward the target (stance and swing hip twist)'),
  p('armSwing', -1, 0.5, 1.5, "shoulder swing per unit of the opposite thigh's angle"),
  p('armOut', 0, 0.1, 0.6, 'shoulder abduction'),
  p('elbow', 0, 0.3, 1.5, 'elbow bend'),
  p('neck', -0.3, 0, 0.3, 'neck and head bend, forward positive'),
  p('landingMin', 0, 0.0, 0.3, 'seconds the landing state lasts at least before contact can end it'),
  p('torsoGain', 0, 1, 4, "extra stance-hip stiffness on the pelvis lean error (multiples of the motor's own)"),
  p('stanceHipDamp', 0, 0, 1, 'pelvis angular velocity fed into the stance hip target (s)'),
  p('swingHipDamp', 0, 0, 1, 'swing thigh angular velocity fed into its target (s)'),
];

export const BALANCE_PARAM_COUNT = BALANCE_PARAMS.length;
const IDX: Readonly<Record<string, number>> = Object.fromEntries(BALANCE_PARAMS.map((q, i) => [q.name, i]));
{
  // Each name once, and every name of the type in the table (a missing one would read undefined).
  const names = new Set(BALANCE_PARAMS.map((q) => q.name));
  if (names.size !== BALANCE_PARAMS.length) throw new Error('BALANCE_PARAMS lists a parameter twice');
}

/** A genome's parameter values by name, decoded once per candidate (paramValue of each gene). */
export function decodeBalance(genome: Float32Array): BalanceParams {
  const out = {} as BalanceParams;
  for (let i = 0; i < BALANCE_PARAMS.length; i++) out[BALANCE_PARAMS[i].name] = paramValue(i, genome[i]);
  return out;
}

/** Gene value in [-1, 1] -> parameter value: 0 the nominal, -1 lo, +1 hi. */
export function paramValue(i: number, x: number): number {
  const q = BALANCE_PARAMS[i];
  // Written so that -1, 0 and +1 give lo, nominal and hi exactly.
  if (x === 0) return q.nominal;
  return x > 0 ? q.hi - (1 - x) * (q.hi - q.nominal) : q.lo + (1 + x) * (q.nominal - q.lo);
}

/**
 * The genome whose parameters take these values, the others their nominal (paramValue's
 * inverse, to float32 precision): how hand-set controllers are written.
 */
export function balanceGenome(values: Readonly<Partial<BalanceParams>>): Float32Array {
  const g = new Float32Array(BALANCE_PARAM_COUNT);
  for (const [name, v] of Object.entries(values) as [string, number][]) {
    const i = IDX[name];
    if (i === undefined) throw new RangeError(`unknown balance parameter "${name}"`);
    const q = BALANCE_PARAMS[i];
    if (!(v >= q.lo && v <= q.hi))
      throw new RangeError(`balance parameter ${name} = ${v} is outside its range [${q.lo}, ${q.hi}]`);
    g[i] =
      v === q.nominal ? 0 : v > q.nominal ? (v - q.nominal) / (q.hi - q.nominal) : (v - q.nominal) / (q.nominal - q.lo);
  }
  return g;
}

/**
 * A hand-set controller that stands (with a task's standRadius covering the start): the
 * nominal with straight knees and the ankles pushing the centre of mass back over the feet.
 * tests/balance.test.ts holds it upright through a 10 s episode and its judging second.
 */
export const STANDING: Readonly<Partial<BalanceParams>> = {
  stanceKnee1: 0,
  stanceAnkleFwd: 2,
  stanceAnkleSide: 1,
  ankleDamp: 0,
};

/** The ankle joint in a foot's local frame (x forward, y up): the anchor minus the foot's centre. */
const ANKLE_IN_FOOT = (() => {
  const j = JOINTS.find((x) => x.child === PART.footL)!,
    c = PARTS[PART.footL].center;
  return [j.anchor[0] - c[0], j.anchor[1] - c[1]] as const;
})();

/**
 * Standing, the coronal ankle feedback is this many times stanceAnkleSide: two ankles carry the
 * weight and no foot placement helps, so the walking range (±2 rad/m) is too weak to hold a
 * sideways drift (hand-set standing genomes fell within 3-13 s at 1x, stood through 11 s at 4x).
 */
const STAND_SIDE_GAIN = 4;

/** How far the toes reach ahead of the ankle joint (m): the front edge of the feet's support. */
const TOE_AHEAD_OF_ANKLE =
  PARTS[PART.footL].center[0] +
  (PARTS[PART.footL].shape as { hx: number }).hx -
  JOINTS.find((x) => x.child === PART.footL)!.anchor[0];

/** Physics steps between control steps. */
const PERIOD = 1;

/** A body's local axes in the world, from its quaternion (x, y, z, w at rot[o..o+3]). */
function axes(rot: Float64Array, part: number, out: Float64Array): void {
  const o = part * 4,
    x = rot[o],
    y = rot[o + 1],
    z = rot[o + 2],
    w = rot[o + 3];
  // local x (forward / along the foot)
  out[0] = 1 - 2 * (y * y + z * z);
  out[1] = 2 * (x * y + w * z);
  out[2] = 2 * (x * z - w * y);
  // local y (up / along a limb)
  out[3] = 2 * (x * y - w * z);
  out[4] = 1 - 2 * (x * x + z * z);
  out[5] = 2 * (y * z + w * x);
}

/** The controller's states: two per step (swing, then landing), and standing in double support. */
export const State = { swing: 0, landing: 1, standing: 2 } as const;
export type State = (typeof State)[keyof typeof State];

/**
 * Speed regulation (task.encoding.targetSpeed): extra swing-hip angle per m/s the centre of mass
 * moves faster than wanted (the foot lands further ahead and brakes, SIMBICON's cv feedback on
 * the speed error), and extra pelvis lean per m/s it moves slower (leaning into the walk).
 */
const SPEED_PLACE_GAIN = 0.25;
const SPEED_LEAN_GAIN = 0.1;
const SPEED_LEAN_MAX = 0.15;
/** Within this many metres of the final target the wanted speed falls linearly to 0 (arrive slowly). */
const SLOW_RADIUS = 1.5;
/** The wanted speed is at most this much (m/s) above the current one. */
const SPEED_RAMP = 0.3;

/** A flag to walk to: a course's waypoints, then the target. */
interface Zone {
  x: number;
  z: number;
  radius: number;
}

/**
 * Push recovery (task.encoding.recovery; absent: none of it, the controller as before):
 * - frame: the balance feedback's frame turns this share of the way from the pelvis's heading to
 *   the stance foot's (a planted foot does not yaw when a push twists the pelvis);
 * - aim: the same, toward the direction to the flag it heads for (which neither a push nor the
 *   pelvis's sway turns); with frame, the two shares add up (at most 1);
 * - quickStep: once the sideways capture point (offset + velocity * sqrt(height / g)) lies this
 *   many metres beyond the stance ankle on its outer side, the inner leg cannot catch it: its
 *   swing ends at once so the outer leg steps sooner;
 * - holdStep: while the sideways capture point lies more than this many metres beyond the swing
 *   ankle on its outer side, the landing swing foot stays lifted (the swing state's knee bend) and
 *   a touchdown does not end the step: the foot keeps going out until it can catch the body;
 * - rollAssist: the share of the swing hip's outward target beyond the joint's range that the
 *   stance hip adds to the pelvis's roll, so the swing foot still lands as far out as wanted;
 * - smooth: seconds; the balance feedback's frame is the pelvis's heading low-passed with this
 *   time constant (the first control step starts it at the pelvis's heading). A push, and the
 *   pelvis's step-to-step sway, swing the pelvis's yaw by up to 25 degrees, and in a frame that
 *   turns with it the forward speed reads as sideways velocity; a frame that follows only the
 *   slow turns keeps the two apart. With frame or aim, their shares turn this frame.
 */
export interface Recovery {
  frame?: number;
  aim?: number;
  quickStep?: number;
  rollAssist?: number;
  holdStep?: number;
  smooth?: number;
}

export class BalanceController implements Controller {
  readonly period = PERIOD;
  readonly closedLoop = true;
  /** The parameters by name, decoded once (a misspelt name is a compile error). */
  private readonly q: BalanceParams;
  /** Per-state parameters (index: State.swing or State.landing), looked up once. */
  private readonly swingHip: readonly [number, number];
  private readonly swingKnee: readonly [number, number];
  private readonly swingAnkle: readonly [number, number];
  private readonly stanceKnee: readonly [number, number];
  private readonly stanceAnkle: readonly [number, number];
  private readonly cd: readonly [number, number];
  private readonly cv: readonly [number, number];
  private readonly dt: number;
  /** Gravity's magnitude (m/s^2). */
  private readonly gravity: number;
  /** Where it walks: the waypoints in order, then the target; `leg` is the one it heads for. */
  private zones: Zone[];
  private leg = 0;
  /** Wanted walking speed (m/s); null: no speed regulation (the controller before it existed). */
  private speed: number | null;
  /** 0: the left leg swings, 1: the right one. */
  private swing = 0;
  private state: State = State.swing;
  /** Squared distance from the target within which the controller stands; 0: never. */
  private readonly standRadius2: number;
  private stateStart = 0;
  /** steer() moved the flag: a standing controller checks whether it is still there. */
  private moved = false;
  /** Scratch: a body's local x and y axes (0..5), an ankle's x and z (6, 7). */
  private readonly ax = new Float64Array(8);
  /** The heading frame (the pelvis's forward direction on the ground), set by heading(). */
  private hx = 1;
  private hz = 0;
  /** The balance feedback's frame (recovery.frame; the heading frame without it). */
  private fx = 1;
  private fz = 0;
  private readonly frameShare: number;
  private readonly aimShare: number;
  private readonly quickStep: number;
  private readonly rollAssist: number;
  private readonly holdStep: number;
  /** recovery.smooth: the low-pass filter's share per control step (dt / time constant, at most 1); 0: none. */
  private readonly smoothShare: number;
  /** The low-passed heading (recovery.smooth), unit length once started. */
  private sx = 0;
  private sz = 0;
  private smoothStarted = false;
  /** holdStep: the swing foot is still short of the capture point (a touchdown does not end the step). */
  private reaching = false;

  constructor(
    genome: Float32Array,
    task: Pick<
      ControlTask<{ standRadius?: number; targetSpeed?: number; recovery?: Recovery }>,
      'stepHz' | 'gravity' | 'target' | 'waypoints' | 'encoding'
    >,
  ) {
    if (genome.length !== BALANCE_PARAM_COUNT)
      throw new RangeError(`balance genome has ${genome.length} floats; it needs ${BALANCE_PARAM_COUNT}`);
    const q = (this.q = decodeBalance(genome));
    this.swingHip = [q.swingHip0, q.swingHip1];
    this.swingKnee = [q.swingKnee0, q.swingKnee1];
    this.swingAnkle = [q.swingAnkle0, q.swingAnkle1];
    this.stanceKnee = [q.stanceKnee0, q.stanceKnee1];
    this.stanceAnkle = [q.stanceAnkle0, q.stanceAnkle1];
    this.cd = [q.cd0, q.cd1];
    this.cv = [q.cv0, q.cv1];
    this.dt = 1 / task.stepHz;
    this.gravity = -task.gravity;
    this.zones = [
      ...(task.waypoints ?? []).map((w) => ({ ...w })),
      { x: task.target.x, z: task.target.z, radius: task.target.radius },
    ];
    this.speed = task.encoding.targetSpeed ?? null;
    const r = task.encoding.standRadius ?? 0;
    this.standRadius2 = r * r;
    const rec = task.encoding.recovery;
    this.frameShare = rec?.frame ?? 0;
    this.aimShare = rec?.aim ?? 0;
    this.quickStep = rec?.quickStep ?? 0;
    this.rollAssist = rec?.rollAssist ?? 0;
    this.holdStep = rec?.holdStep ?? 0;
    const tau = rec?.smooth ?? 0;
    this.smoothShare = tau > 0 ? Math.min(1, (PERIOD * this.dt) / tau) : 0;
  }

  /**
   * Play mode: a new flag (replacing the course) and wanted speed (null: unregulated), from the
   * next control step. Standing ends when the flag moves away.
   */
  steer(target: { x: number; z: number } | null, speed?: number | null): void {
    if (target) {
      const last = this.zones[this.zones.length - 1];
      this.zones = [{ x: target.x, z: target.z, radius: last.radius }];
      this.leg = 0;
      this.moved = true;
    }
    if (speed !== undefined) this.speed = speed;
  }

  /** Index of the zone it heads for (waypoints first, then the target). */
  get zoneIndex(): number {
    return this.leg;
  }

  control(s: Sensors, out: ActionFrame): boolean {
    this.nextZone(s);
    this.advance(s);
    if (this.state === State.standing && this.stand(s, out)) return true;
    const q = this.q;
    const swingThigh = this.swing === 0 ? PART.thighL : PART.thighR;
    const stanceThigh = this.swing === 0 ? PART.thighR : PART.thighL;
    const swingShin = swingThigh + 1,
      swingFoot = swingThigh + 2,
      stanceShin = stanceThigh + 1,
      stanceFoot = stanceThigh + 2;
    // Outward is -z for the left leg: side turns "outward" angles into the joint's x sign.
    const swingSide = this.swing === 0 ? 1 : -1;

    this.heading(s);
    if (this.smoothShare > 0) this.smoothHeading();
    const pelvisPitch = this.pitchOf(s, PART.pelvis),
      pelvisRoll = this.rollOf(s, PART.pelvis);
    const swingPitch = this.pitchOf(s, swingThigh);
    const stancePitch = this.pitchOf(s, stanceThigh),
      stanceRoll = this.rollOf(s, stanceThigh);
    const swingShinPitch = this.pitchOf(s, swingShin);

    // Balance feedback: centre of mass relative to the stance ankle, and its velocity.
    const a = this.ax;
    this.ankle(s, stanceFoot);
    const dx = s.com[0] - a[6],
      dz = s.com[2] - a[7];
    let d: number, dSide: number, vel: number, velSide: number;
    if (this.frameShare > 0 || this.aimShare > 0 || this.smoothShare > 0) {
      this.feedbackFrame(s, stanceFoot);
      d = dx * this.fx + dz * this.fz;
      dSide = -dx * this.fz + dz * this.fx;
      vel = s.comVel[0] * this.fx + s.comVel[2] * this.fz;
      velSide = -s.comVel[0] * this.fz + s.comVel[2] * this.fx;
    } else {
      d = this.fwd(dx, dz);
      dSide = this.right(dx, dz);
      vel = this.fwd(s.comVel[0], s.comVel[2]);
      velSide = this.right(s.comVel[0], s.comVel[2]);
    }
    if (this.quickStep > 0 && this.state === State.swing && this.gravity > 0) {
      // Outward for the stance leg: +right for the right leg (the left one swings), -right for the left.
      const out = this.swing === 0 ? 1 : -1;
      if (out * (dSide + velSide * Math.sqrt(s.com[1] / this.gravity)) > this.quickStep) {
        this.state = State.landing;
        this.stateStart = s.step;
      }
    }

    const st = this.state as 0 | 1;
    const t = out.target;
    t.fill(0);
    if (this.holdStep > 0 && this.gravity > 0) {
      this.ankle(s, swingFoot);
      const cp =
        this.right(s.com[0], s.com[2]) + this.right(s.comVel[0], s.comVel[2]) * Math.sqrt(s.com[1] / this.gravity);
      this.reaching = -swingSide * (cp - this.right(a[6], a[7])) > this.holdStep;
    }

    // Swing hip, world frame: thigh angle = theta0 + cd d + cv v; the joint target is relative to the pelvis.
    let swingWorld = this.swingHip[st] + this.cd[st] * d + this.cv[st] * vel;
    let lean = -q.torsoLean;
    if (this.speed !== null) {
      // Never more than SPEED_RAMP below the current speed: it speeds up gently (a standing start
      // would otherwise throw the swing foot far back and the pelvis forward at once).
      const want = Math.min(this.wantedSpeed(s), (vel > 0 ? vel : 0) + SPEED_RAMP);
      const err = vel - want;
      swingWorld += SPEED_PLACE_GAIN * err;
      // Forward lean is a negative pitch here: slower than wanted leans further forward.
      const extra = SPEED_LEAN_GAIN * err;
      lean += extra > SPEED_LEAN_MAX ? SPEED_LEAN_MAX : extra < -SPEED_LEAN_MAX ? -SPEED_LEAN_MAX : extra;
    }
    t[swingThigh * 3 + 2] = swingWorld - pelvisPitch - q.swingHipDamp * this.pitchRate(s, swingThigh);
    // Coronal: outward by hipAbduction; toward where the centre of mass drifts (+right moves the foot right).
    const swingSideWorld = swingSide * q.hipAbduction - (q.cdSide * dSide + q.cvSide * velSide);
    t[swingThigh * 3] = swingSideWorld - pelvisRoll;

    // Stance hip: correct the pelvis toward its lean.
    const tg = 1 + q.torsoGain;
    this.stanceHip(
      t,
      stanceThigh,
      stancePitch - pelvisPitch,
      pelvisPitch,
      lean,
      tg,
      q.stanceHipDamp * this.pitchRate(s, PART.pelvis),
    );
    let rollWant = -swingSide * q.pelvisRoll;
    if (this.rollAssist > 0) {
      // The part of the swing hip's target beyond its range: rolling the pelvis by it lets the foot land there.
      const j = t[swingThigh * 3],
        lo = JOINT_RANGES[swingThigh * 6],
        hi = JOINT_RANGES[swingThigh * 6 + 1];
      rollWant += this.rollAssist * (j < lo ? j - lo : j > hi ? j - hi : 0);
    }
    t[stanceThigh * 3] = stanceRoll - pelvisRoll + tg * (pelvisRoll - rollWant);

    // Heading: yaw error from the pelvis's forward direction to the zone it heads for.
    const z = this.zones[this.leg];
    const tx = z.x - s.pos[PART.pelvis * 3],
      tz = z.z - s.pos[PART.pelvis * 3 + 2];
    const yawErr = atan2(-this.right(tx, tz), this.fwd(tx, tz));
    t[stanceThigh * 3 + 1] = -q.heading * yawErr;
    t[swingThigh * 3 + 1] = q.heading * yawErr;

    // Knees (a negative angle bends), ankles.
    t[swingShin * 3 + 2] = -(this.reaching && st === State.landing ? this.swingKnee[State.swing] : this.swingKnee[st]);
    t[stanceShin * 3 + 2] = -this.stanceKnee[st];
    // A swing foot on the ground (double support) pushes against the lean like the stance foot.
    const swingDown = this.swing === 0 ? s.contactL : s.contactR;
    const ankleLean = q.stanceAnkleFwd * (d + q.ankleDamp * vel);
    t[swingFoot * 3 + 2] = swingDown ? this.stanceAnkle[st] - ankleLean : this.swingAnkle[st] - swingShinPitch;
    t[stanceFoot * 3 + 2] = this.stanceAnkle[st] - ankleLean;
    t[stanceFoot * 3] = q.stanceAnkleSide * dSide;

    // Arms against the legs.
    const thighL = this.swing === 0 ? swingPitch : stancePitch,
      thighR = this.swing === 0 ? stancePitch : swingPitch;
    this.upperBody(t, q.armSwing * thighR, q.armSwing * thighL);

    clampTargets(t);
    return true;
  }

  /**
   * The stance-hip law (SIMBICON's tau_stance = -tau_torso - tau_swing, done by the position
   * motor against the planted leg): the hip's current angle (thigh minus pelvis pitch) corrected
   * by tg times the pelvis's error from its lean, plus the pelvis-rate damping.
   */
  private stanceHip(
    t: Float32Array,
    thigh: number,
    hipAngle: number,
    pelvisPitch: number,
    lean: number,
    tg: number,
    damp: number,
  ): void {
    t[thigh * 3 + 2] = hipAngle + tg * (pelvisPitch - lean) + damp;
  }

  /** The speed it wants now: the target speed, falling to 0 over the last SLOW_RADIUS metres to the final flag. */
  private wantedSpeed(s: Sensors): number {
    const v = this.speed ?? 0;
    if (this.leg < this.zones.length - 1) return v;
    const z = this.zones[this.leg];
    const x = z.x - s.pos[PART.pelvis * 3],
      y = z.z - s.pos[PART.pelvis * 3 + 2];
    const dist = Math.sqrt(x * x + y * y);
    return dist >= SLOW_RADIUS ? v : (v * dist) / SLOW_RADIUS;
  }

  /** A course: on to the next zone once the pelvis is inside the current waypoint. */
  private nextZone(s: Sensors): void {
    if (this.leg >= this.zones.length - 1) return;
    const z = this.zones[this.leg];
    const x = z.x - s.pos[PART.pelvis * 3],
      y = z.z - s.pos[PART.pelvis * 3 + 2];
    if (x * x + y * y < z.radius * z.radius) this.leg++;
  }

  /** Spine and neck bends (forward is -z), shoulders out, elbows bent, arms swung forward by swingL / swingR. */
  private upperBody(t: Float32Array, swingL: number, swingR: number): void {
    const q = this.q;
    const chest = -q.chestLean / 2,
      neck = -q.neck / 2;
    t[PART.abdomen * 3 + 2] = chest;
    t[PART.chest * 3 + 2] = chest;
    t[PART.neck * 3 + 2] = neck;
    t[PART.head * 3 + 2] = neck;
    t[PART.upperArmL * 3 + 2] = swingL;
    t[PART.upperArmR * 3 + 2] = swingR;
    t[PART.upperArmL * 3] = q.armOut;
    t[PART.upperArmR * 3] = -q.armOut;
    t[PART.forearmL * 3 + 2] = q.elbow;
    t[PART.forearmR * 3 + 2] = q.elbow;
  }

  /** Sets the heading frame from the pelvis's forward direction on the ground. */
  private heading(s: Sensors): void {
    const a = this.ax;
    axes(s.rot, PART.pelvis, a);
    let hx = a[0],
      hz = a[2];
    const hn = Math.sqrt(hx * hx + hz * hz);
    if (hn > 1e-9) {
      hx /= hn;
      hz /= hn;
    } else {
      hx = 1;
      hz = 0;
    }
    this.hx = hx;
    this.hz = hz;
  }

  /**
   * The feedback frame: the heading frame turned frameShare of the way toward the stance foot's
   * forward axis and aimShare of the way toward the direction to the flag it heads for.
   */
  private feedbackFrame(s: Sensors, foot: number): void {
    // The frame the shares turn: the pelvis's heading, or its low-passed copy (recovery.smooth).
    const bx = this.smoothShare > 0 ? this.sx : this.hx,
      bz = this.smoothShare > 0 ? this.sz : this.hz;
    let x = bx,
      z = bz;
    if (this.frameShare > 0) {
      const a = this.ax;
      axes(s.rot, foot, a);
      const n = Math.sqrt(a[0] * a[0] + a[2] * a[2]);
      if (n > 1e-9) {
        x = a[0] / n;
        z = a[2] / n;
      }
    }
    const zone = this.zones[this.leg];
    let gx = zone.x - s.pos[PART.pelvis * 3],
      gz = zone.z - s.pos[PART.pelvis * 3 + 2];
    const gn = Math.sqrt(gx * gx + gz * gz);
    if (gn > 1e-9) {
      gx /= gn;
      gz /= gn;
    } else {
      gx = bx;
      gz = bz;
    }
    const f = this.frameShare,
      g = this.aimShare,
      h = 1 - f - g > 0 ? 1 - f - g : 0;
    let fx = h * bx + f * x + g * gx,
      fz = h * bz + f * z + g * gz;
    const m = Math.sqrt(fx * fx + fz * fz);
    if (m > 1e-9) {
      fx /= m;
      fz /= m;
    } else {
      fx = bx;
      fz = bz;
    }
    this.fx = fx;
    this.fz = fz;
  }

  /** recovery.smooth: moves the low-passed heading its share of the way to the pelvis's heading (set by heading()). */
  private smoothHeading(): void {
    if (!this.smoothStarted) {
      this.sx = this.hx;
      this.sz = this.hz;
      this.smoothStarted = true;
      return;
    }
    const k = this.smoothShare;
    let x = this.sx + k * (this.hx - this.sx),
      z = this.sz + k * (this.hz - this.sz);
    const n = Math.sqrt(x * x + z * z);
    // A half turn within one time constant (n near 0) cannot happen to a walking pelvis; keep the pelvis's then.
    if (n > 1e-6) {
      x /= n;
      z /= n;
    } else {
      x = this.hx;
      z = this.hz;
    }
    this.sx = x;
    this.sz = z;
  }

  /** Heading coordinates of a world vector: forward = (hx, hz), right = (-hz, hx). */
  private fwd(x: number, z: number): number {
    return x * this.hx + z * this.hz;
  }
  private right(x: number, z: number): number {
    return -x * this.hz + z * this.hx;
  }

  /**
   * Pitch (about the lateral axis, + tilts a limb's lower end forward) and roll (about the
   * forward axis, + tilts a limb's lower end to the left) of a limb whose long axis is local y.
   */
  private pitchOf(s: Sensors, part: number): number {
    const a = this.ax;
    axes(s.rot, part, a);
    return atan2(-this.fwd(a[3], a[5]), a[4]);
  }

  private rollOf(s: Sensors, part: number): number {
    const a = this.ax;
    axes(s.rot, part, a);
    return atan2(this.right(a[3], a[5]), a[4]);
  }

  /** Angular velocity about the heading frame's lateral axis (+z when facing +x): the pitch rate. */
  private pitchRate(s: Sensors, part: number): number {
    return -s.angvel[part * 3] * this.hz + s.angvel[part * 3 + 2] * this.hx;
  }

  /** A foot's ankle joint on the ground plane, into ax[6] (x) and ax[7] (z). */
  private ankle(s: Sensors, foot: number): void {
    const a = this.ax;
    axes(s.rot, foot, a);
    a[6] = s.pos[foot * 3] + ANKLE_IN_FOOT[0] * a[0] + ANKLE_IN_FOOT[1] * a[3];
    a[7] = s.pos[foot * 3 + 2] + ANKLE_IN_FOOT[0] * a[2] + ANKLE_IN_FOOT[1] * a[5];
  }

  /**
   * Standing: both legs in stance. Each hip keeps the pelvis at its lean (the stance-hip law)
   * and holds the legs parallel side to side (a pelvis on two free legs is a four-bar linkage
   * that folds sideways); the ankles push the centre of mass back over the point between them
   * (stanceAnkleFwd, stanceAnkleSide, ankleDamp); no heading control (at the target its direction
   * is undefined); knees, stance ankle offset, spine, neck and elbows keep their landing-state
   * values, arms hang.
   *
   * The ankles can hold the centre of mass only while its capture point (where it would come
   * to rest, offset + velocity * sqrt(height / g)) stays over the feet. Arriving at walking
   * speed it does not: then the rear leg takes a step (the walking states, whose foot placement
   * feedback brakes), stand() returns false and writes nothing, and at that step's touchdown the
   * controller stands again. A flag moved away (play mode) ends standing the same way.
   */
  private stand(s: Sensors, out: ActionFrame): boolean {
    const a = this.ax,
      t = out.target,
      q = this.q;
    this.heading(s);
    this.ankle(s, PART.footL);
    const lx = a[6],
      lz = a[7];
    this.ankle(s, PART.footR);
    const rx = a[6],
      rz = a[7];
    if (this.gravity > 0) {
      const l = this.fwd(lx, lz),
        r = this.fwd(rx, rz);
      const cp = this.fwd(s.com[0], s.com[2]) + this.fwd(s.comVel[0], s.comVel[2]) * Math.sqrt(s.com[1] / this.gravity);
      const gone = this.moved && !this.nearTarget(s);
      this.moved = false;
      if (cp > Math.max(l, r) + TOE_AHEAD_OF_ANKLE || gone) {
        this.state = State.swing;
        this.swing = l < r ? 0 : 1;
        this.stateStart = s.step;
        return false;
      }
    }
    const pelvisPitch = this.pitchOf(s, PART.pelvis);
    const dx = s.com[0] - (lx + rx) / 2,
      dz = s.com[2] - (lz + rz) / 2;
    const d = this.fwd(dx, dz),
      dSide = this.right(dx, dz);
    const vel = this.fwd(s.comVel[0], s.comVel[2]),
      velSide = this.right(s.comVel[0], s.comVel[2]);
    t.fill(0);
    const lean = -q.torsoLean,
      tg = 1 + q.torsoGain,
      damp = q.ankleDamp;
    const hipDamp = q.stanceHipDamp * this.pitchRate(s, PART.pelvis);
    const ankleFwd = q.stanceAnkle1 - q.stanceAnkleFwd * (d + damp * vel);
    const ankleSide = STAND_SIDE_GAIN * q.stanceAnkleSide * (dSide + damp * velSide);
    for (let leg = 0; leg < 2; leg++) {
      const thigh = leg === 0 ? PART.thighL : PART.thighR;
      this.stanceHip(t, thigh, this.pitchOf(s, thigh) - pelvisPitch, pelvisPitch, lean, tg, hipDamp);
      t[thigh * 3] = 0;
      t[(thigh + 1) * 3 + 2] = -q.stanceKnee1;
      t[(thigh + 2) * 3 + 2] = ankleFwd;
      t[(thigh + 2) * 3] = ankleSide;
    }
    this.upperBody(t, 0, 0);
    clampTargets(t);
    return true;
  }

  /** Whether the pelvis is within standRadius of the final target (a course's last flag). */
  private nearTarget(s: Sensors): boolean {
    if (this.leg < this.zones.length - 1) return false;
    const z = this.zones[this.zones.length - 1];
    const x = z.x - s.pos[PART.pelvis * 3],
      y = z.z - s.pos[PART.pelvis * 3 + 2];
    return x * x + y * y < this.standRadius2;
  }

  /**
   * The state machine: swing for stateTime, then landing until contact (after landingMin) or
   * landingTime. Standing begins at the start or at a touchdown within standRadius of the
   * target, and lasts while the flag stays there.
   */
  private advance(s: Sensors): void {
    if (this.state === State.standing) return;
    if (s.step === 0 && this.nearTarget(s)) {
      this.state = State.standing;
      return;
    }
    const elapsed = (s.step - this.stateStart) * this.dt;
    const q = this.q;
    if (this.state === State.swing) {
      if (elapsed >= q.stateTime) {
        this.state = State.landing;
        this.stateStart = s.step;
      }
      return;
    }
    const contact = this.swing === 0 ? s.contactL : s.contactR;
    if ((contact && elapsed >= q.landingMin && !this.reaching) || elapsed >= q.landingTime) {
      if (contact && this.nearTarget(s)) {
        this.state = State.standing;
        return;
      }
      this.state = State.swing;
      this.swing = 1 - this.swing;
      this.stateStart = s.step;
    }
  }
}
