/**
 * The one controller interface: every encoding turns its genome into a Controller that, once
 * per control step, reads the sensors and writes joint motor targets and/or torques into an
 * ActionFrame. Open-loop encodings (the thesis's) are controllers that ignore their sensors.
 *
 * The simulator (src/sim) reads the sensors from the engine and passes them as plain numbers;
 * a controller never touches the engine, so it can be tested on hand-made sensor values.
 * Only + - * / sqrt abs min max fround on these paths.
 */
import { PART_COUNT } from '../body/model.ts';
import type { BodyConfig } from '../body/ranges.ts';

/** What a controller may read at a control step (world frame, SI units). */
export interface Sensors {
  /** Physics step the actions apply from (0 = before the first step). */
  step: number;
  /** Per part: position x, y, z (PART_COUNT * 3). */
  pos: Float64Array;
  /** Per part: rotation quaternion x, y, z, w (PART_COUNT * 4). */
  rot: Float64Array;
  /** Per part: angular velocity x, y, z (rad/s, PART_COUNT * 3). */
  angvel: Float64Array;
  /** Centre of mass of the whole body: position and velocity (3 each). */
  com: Float64Array;
  comVel: Float64Array;
  /** Whether each foot touches the ground (from the engine's contact pairs). */
  contactL: boolean;
  contactR: boolean;
}

export function createSensors(): Sensors {
  return {
    step: 0,
    pos: new Float64Array(PART_COUNT * 3),
    rot: new Float64Array(PART_COUNT * 4),
    angvel: new Float64Array(PART_COUNT * 3),
    com: new Float64Array(3),
    comVel: new Float64Array(3),
    contactL: false,
    contactR: false,
  };
}

export interface Controller {
  /** Physics steps from one control step to the next (control steps are multiples of it). */
  readonly period: number;
  /** Whether control() reads the sensors; when false the simulator skips reading them (only `step` is set). */
  readonly closedLoop: boolean;
  /**
   * Writes the actions that hold from `sensors.step` until the next control step into `out`.
   * Returns whether `out` changed (the simulator re-sends motor targets and torques only then).
   */
  control(sensors: Sensors, out: ActionFrame): boolean;
}

/** Per-step actions, in newtons and newton-metres, 3 floats per part for force and torque. */
export interface ActionFrame {
  /** Always applied (world frame). */
  force: Float32Array;
  /** Vertical push-off (N, upward), applied only while the part touches the ground. */
  pushOff: Float32Array;
  /** World-frame torque. */
  torque: Float32Array;
  /**
   * Joint motor targets (rad, relative to the standing pose) of the joint between each part and
   * its parent, per local axis x, y, z; a hinge uses only z. Used by encodings with usesMotors.
   */
  target: Float32Array;
}

export function createActionFrame(): ActionFrame {
  return {
    force: new Float32Array(PART_COUNT * 3),
    pushOff: new Float32Array(PART_COUNT),
    torque: new Float32Array(PART_COUNT * 3),
    target: new Float32Array(PART_COUNT * 3),
  };
}

/** A zone on the ground: a flag to walk to. */
export interface Zone {
  x: number;
  z: number;
  radius: number;
}

/**
 * What a controller reads of its task (a TaskConfig is one): the episode's timing, gravity, where
 * to walk and its encoding's settings (E: the fields that encoding reads).
 */
export interface ControlTask<E> {
  episodeSeconds: number;
  stepHz: number;
  gravity: number;
  target: Zone;
  waypoints?: readonly Zone[];
  /** The body's joint ranges, when not the model's (body/ranges.ts; the targets' clamp follows them). */
  body?: BodyConfig;
  encoding: E;
}
