/**
 * The engine contract: what an episode (sim/episode.ts) needs from a physics engine, and nothing more. An engine
 * family (Rapier today) implements it once; each of its builds is then data in ENGINE_BUILDS
 * (sim/engines.ts), named in run files and loaded on demand. Everything here is in model order
 * (core/body/model.ts PARTS and JOINTS) and in SI units; a family builds the ragdoll from the
 * model data and the task config alone, in a fixed creation order, so that a (genome, task,
 * build) triple gives one trajectory bit for bit.
 */
import type { TaskConfig } from '../core/task.ts';
import type { GroundModel } from '../core/scenario/ground.ts';

export interface Vec3 {
  x: number;
  y: number;
  z: number;
}
export interface Quat {
  x: number;
  y: number;
  z: number;
  w: number;
}

/** One part's rigid body. Readers return fresh objects; the writers copy their argument. */
export interface SimBody {
  translation(): Vec3;
  rotation(): Quat;
  linvel(): Vec3;
  angvel(): Vec3;
  /** Adds an angular impulse (N·m·s, world frame) for the next step. */
  applyTorqueImpulse(impulse: Vec3, wake: boolean): void;
  /** Adds a linear impulse (N·s, world frame) at the centre of mass for the next step. */
  applyImpulse(impulse: Vec3, wake: boolean): void;
}

/** A ragdoll in its own world, built for one episode. */
export interface RagdollSim {
  /** Per part, in model order. */
  readonly bodies: readonly SimBody[];
  /** Motor encodings: stiffness and damping per joint (model order, pairs); null otherwise. */
  readonly motorGains: Float64Array | null;
  /** The ground it was built on (core/scenario/ground.ts groundModel of the task). */
  readonly groundModel: GroundModel;
  /**
   * Points every joint motor at its target: per part, the joint to its parent's target (rad,
   * relative to the standing pose) about local x, y, z (a hinge uses only z).
   */
  setMotorTargets(target: Float32Array): void;
  /** Whether a part touches the ground (an active contact within 1 cm). */
  touchesGround(part: number): boolean;
  /** One fixed step (1 / task.stepHz). */
  step(): void;
  /** Releases the engine memory (WASM memory is never garbage-collected). */
  free(): void;
}

/**
 * A loaded, initialised engine build (sim/engines.ts loadEngine). Passed to whatever simulates
 * (evaluate(), an Episode): which build a result comes from is an argument, never a thread's state.
 */
export interface Engine {
  /** The family's name ("rapier"). */
  readonly family: string;
  /** The build's version, as its package states it: part of the engine id. */
  readonly version: string;
  /** "package@version": what a run file names, and part of what a fitness is a function of. */
  readonly id: string;
  /** Builds the ragdoll for one episode; throws (having freed what it made) on a task it cannot build. */
  buildRagdoll(task: TaskConfig): RagdollSim;
}
