/**
 * Closed-loop gait controller for the 'gait' encoding: a symmetric keyframe cycle plus balance
 * reflexes, turning (genome, step, pelvis sensors) into joint motor targets.
 *
 * - Phase clock: the genome holds `genes` keyframes for one half of the cycle; keyframe k drives
 *   steps [k*holdSteps, (k+1)*holdSteps), and targets are interpolated linearly toward the next
 *   keyframe (a piecewise-linear wave from the step counter, no trig).
 * - Mirror symmetry: the second half of the cycle is the first with left and right swapped (and
 *   the sideways/twist axes negated), so the genome encodes one step and the other leg repeats it
 *   half a period later.
 * - Reflexes, read once per control step: both ankles push against the body's lean over its feet
 *   (ankle strategy), both hips turn the pelvis upright (hip strategy), and the swing leg's hip
 *   places the foot toward where the body is falling (stepping strategy). Gains are the config's base gains times (1 + evolved factor).
 *
 * Only + - * / on this path (the pelvis's up vector comes from its quaternion by plain arithmetic).
 */
import { PART, PART_COUNT, PARTS } from '../body/model.ts';
import type { GaitConfig } from './schema.ts';
import type { ControlTask, Controller, Sensors } from './controller.ts';

/** What the gait controller reads of its task's encoding. */
type TaskConfig = ControlTask<{ holdSteps: number; gait?: GaitConfig }>;
import type { ActionFrame } from './controller.ts';
import { clampTargets, JOINT_RANGES } from '../body/joints.ts';

export const DEFAULT_GAIT: GaitConfig = {
  genes: 4,
  feedbackSteps: 2,
  ankleGain: 0,
  hipGain: 0,
  stepGain: 0,
  damping: 0.1,
};

/**
 * The reflex settings measured with the walk scene (`{ preset: 'walk', encoding: { name: 'gait',
 * gait: WALK_GAIT } }`): a zero genome then stands about 3x longer than open loop. Not a preset
 * of its own yet: in the runs so far it evolved standing, not stepping.
 */
export const WALK_GAIT: GaitConfig = {
  genes: 4,
  feedbackSteps: 2,
  ankleGain: 4,
  hipGain: 0,
  stepGain: 1,
  damping: 0.1,
};

/** Floats per part in a gait gene: target x, y, z (as the motor encoding) and a reflex factor. */
export const GAIT_PART_SIZE = 4;
/** Largest forward lean (up vector's x) a keyframe can ask the reflexes to hold. */
export const LEAN_RANGE = 0.15;

export function gaitConfig(task: TaskConfig): GaitConfig {
  return task.encoding.gait ?? DEFAULT_GAIT;
}

/** Gene value in [-1, 1] -> angle: 0 the standing pose, +1 the upper limit, -1 the lower one. */
export function geneToAngle(x: number, k: number): number {
  return x >= 0 ? x * JOINT_RANGES[k * 2 + 1] : -x * JOINT_RANGES[k * 2];
}

/** The part on the other side of the body (itself for the spine, neck and head). */
export const MIRROR_PART: Int32Array = (() => {
  const m = new Int32Array(PART_COUNT);
  for (let i = 0; i < PART_COUNT; i++) {
    const n = PARTS[i].name;
    const other = n.endsWith('L') ? n.slice(0, -1) + 'R' : n.endsWith('R') ? n.slice(0, -1) + 'L' : n;
    m[i] = PART[other as keyof typeof PART];
  }
  return m;
})();

/**
 * Reflection through the sagittal plane (z -> -z) maps a rotation about local x or y to its
 * negative and keeps one about z; the model's limits are mirror images, so a mirrored target
 * stays within the other side's limits.
 */
const MIRROR_SIGN = [-1, -1, 1] as const;

/** What the reflexes read, once per control step. */
export interface GaitSensors {
  /** Pelvis rotation quaternion. */
  qx: number;
  qy: number;
  qz: number;
  qw: number;
  /** Pelvis position on the ground plane. */
  px: number;
  pz: number;
  /** Midpoint of the two feet's centres on the ground plane (the middle of the support). */
  fx: number;
  fz: number;
}

/** Pelvis height standing: turns the pelvis's offset from the feet into a lean (~ sine of the angle). */
const PELVIS_Y = PARTS[PART.pelvis].center[1];
/** A foot's centre lies this far ahead of its ankle: standing, the pelvis is above the ankles. */
const FOOT_CENTER_X = PARTS[PART.footL].center[0] - PARTS[PART.pelvis].center[0];

export class GaitController implements Controller {
  readonly period: number;
  readonly closedLoop = true;
  private readonly sensed: GaitSensors = { qx: 0, qy: 0, qz: 0, qw: 1, px: 0, pz: 0, fx: 0, fz: 0 };
  private readonly n: number;
  private readonly hold: number;
  private readonly cfg: GaitConfig;
  /** 2n keyframes of PART_COUNT * 3 targets (rad): n from the genome, n mirrored. */
  private readonly keys: Float32Array;
  /** 2n keyframes of PART_COUNT reflex factors. */
  private readonly factors: Float32Array;
  /** 2n keyframes of the forward lean the reflexes hold. */
  private readonly lean: Float32Array;
  private prevUpX = 0;
  private prevUpZ = 0;
  private started = false;
  private readonly dtFeedback: number;

  constructor(genome: Float32Array, task: TaskConfig) {
    const cfg = gaitConfig(task);
    this.cfg = cfg;
    this.n = cfg.genes;
    this.hold = task.encoding.holdSteps;
    this.period = cfg.feedbackSteps;
    this.dtFeedback = cfg.feedbackSteps / task.stepHz;
    const n = this.n,
      per = PART_COUNT * GAIT_PART_SIZE;
    if (genome.length !== n * per)
      throw new RangeError(`gait genome has ${genome.length} floats; ${n} keyframes need ${n * per}`);
    this.keys = new Float32Array(2 * n * PART_COUNT * 3);
    this.factors = new Float32Array(2 * n * PART_COUNT);
    this.lean = new Float32Array(2 * n);
    for (let k = 0; k < n; k++) {
      for (let i = 0; i < PART_COUNT; i++) {
        const src = k * per + i * GAIT_PART_SIZE,
          m = MIRROR_PART[i];
        for (let a = 0; a < 3; a++) {
          const t = geneToAngle(genome[src + a], i * 3 + a);
          this.keys[(k * PART_COUNT + i) * 3 + a] = t;
          this.keys[((k + n) * PART_COUNT + m) * 3 + a] = MIRROR_SIGN[a] * t;
        }
        this.factors[k * PART_COUNT + i] = genome[src + 3];
        this.factors[(k + n) * PART_COUNT + m] = genome[src + 3];
      }
      // The pelvis has no joint: its first value is the keyframe's lean (same on both halves).
      this.lean[k] = this.lean[k + n] = genome[k * per + PART.pelvis * GAIT_PART_SIZE] * LEAN_RANGE;
    }
  }

  /** The four reads the reflexes need (pelvis rotation and position, both feet), then update(). */
  control(s: Sensors, out: ActionFrame): boolean {
    const g = this.sensed,
      o = PART.pelvis * 4,
      l = PART.footL * 3,
      r = PART.footR * 3;
    g.qx = s.rot[o];
    g.qy = s.rot[o + 1];
    g.qz = s.rot[o + 2];
    g.qw = s.rot[o + 3];
    g.px = s.pos[PART.pelvis * 3];
    g.pz = s.pos[PART.pelvis * 3 + 2];
    g.fx = (s.pos[l] + s.pos[r]) / 2;
    g.fz = (s.pos[l + 2] + s.pos[r + 2]) / 2;
    this.update(s.step, g, out.target);
    return true;
  }

  /** Joint targets (rad, PART_COUNT * 3, as ActionFrame.target) for physics step `step`. */
  update(step: number, s: GaitSensors, out: Float32Array): void {
    const n2 = 2 * this.n,
      cfg = this.cfg;
    const slot = Math.floor(step / this.hold);
    const k = slot % n2,
      k2 = (k + 1) % n2;
    const f = (step - slot * this.hold) / this.hold;
    const ka = k * PART_COUNT * 3,
      kb = k2 * PART_COUNT * 3;
    for (let j = 0; j < PART_COUNT * 3; j++) out[j] = this.keys[ka + j] + f * (this.keys[kb + j] - this.keys[ka + j]);
    const lean = this.lean[k] + f * (this.lean[k2] - this.lean[k]);

    // The body as an inverted pendulum over its feet: the pelvis's offset from the middle of the
    // support, per pelvis height (x forward, z to the right), plus its rate (damping).
    const leanX = (s.px - s.fx + FOOT_CENTER_X) / PELVIS_Y,
      leanZ = (s.pz - s.fz) / PELVIS_Y;
    const dX = this.started ? (leanX - this.prevUpX) / this.dtFeedback : 0;
    const dZ = this.started ? (leanZ - this.prevUpZ) / this.dtFeedback : 0;
    this.prevUpX = leanX;
    this.prevUpZ = leanZ;
    this.started = true;
    const pitch = leanX - lean + cfg.damping * dX,
      roll = leanZ + cfg.damping * dZ;
    // Pelvis up vector (rotation of +y): x its forward tilt, z its tilt to the right.
    const { qx, qy, qz, qw } = s;
    const upX = 2 * (qx * qy - qw * qz),
      upZ = 2 * (qy * qz + qw * qx);

    // Ankle strategy: toes press down when leaning forward, the outer edge when leaning sideways;
    // the reaction turns the shin back upright.
    for (const foot of FEET) {
      const g = cfg.ankleGain * this.factor(k, k2, f, foot);
      out[foot * 3 + 2] -= g * pitch;
      out[foot * 3] += g * roll;
    }
    // Hip strategy: both hips turn the pelvis back upright (the legs are the lever).
    for (const t of THIGHS) {
      out[t * 3 + 2] -= cfg.hipGain * upX;
      out[t * 3] += cfg.hipGain * upZ;
    }
    // Stepping strategy: the swing hip (left in the first half-cycle) moves the foot toward the fall.
    const thigh = k < this.n ? PART.thighL : PART.thighR;
    const g = cfg.stepGain * this.factor(k, k2, f, thigh);
    out[thigh * 3 + 2] += g * pitch;
    out[thigh * 3] -= g * roll;

    clampTargets(out);
  }

  /** A part's reflex gain multiplier, 1 + the evolved factor interpolated between keyframes. */
  private factor(k: number, k2: number, f: number, part: number): number {
    const a = this.factors[k * PART_COUNT + part];
    return 1 + a + f * (this.factors[k2 * PART_COUNT + part] - a);
  }
}

const FEET = [PART.footL, PART.footR] as const;
const THIGHS = [PART.thighL, PART.thighR] as const;
