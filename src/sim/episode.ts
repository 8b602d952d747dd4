/**
 * One episode: a ragdoll in a fresh world of the engine it is given, driven by a controller and
 * pushed as the task (and, in play mode, the user) says. The one step loop of the project:
 * evaluate() scores an Episode's steps, play mode's live session steps one for as long as the
 * page plays, a recording is evaluate() with poses. What each step does, in this order:
 * the pushes acting at this step, the controller when its period comes round (reading the
 * sensors first when it is closed-loop), the held actions (motor targets, or torques and
 * forces), then one fixed engine step.
 */
import { PART_COUNT, PARTS } from '../core/body/model.ts';
import { createActionFrame, createSensors, type Controller, type Sensors } from '../core/control/controller.ts';
import { getEncoding } from '../core/control/encodings.ts';
import { pushSteps, resolvePushes, type PushSteps } from '../core/scenario/pushes.ts';
import type { TaskConfig } from '../core/task.ts';
import type { Engine, RagdollSim } from './engine.ts';
import { readSensors } from './sensors.ts';

/** A push acting now or later: [from, to) in physics steps, newtons in world axes, on a part. */
export type EpisodePush = PushSteps;

export class Episode {
  readonly task: TaskConfig;
  /** The ragdoll, for readers (sensors, poses, the gait trace); stepped only by step(). */
  readonly sim: RagdollSim;
  readonly controller: Controller;
  /** The controller's sensor buffer: what it read at its last control step. */
  readonly sensors: Sensors = createSensors();
  /** Physics steps simulated so far: the index of the next step. */
  steps = 0;
  private readonly frame = createActionFrame();
  private readonly net = new Float64Array(PART_COUNT * 3);
  // One scratch vector for every impulse call: the engine copies it into its memory.
  private readonly v = { x: 0, y: 0, z: 0 };
  private readonly dt: number;
  private readonly usesMotors: boolean;
  private readonly usesForces: boolean;
  private readonly reaction: boolean;
  /** Pushes not yet over (the task's in time order, then any added), unordered by start. */
  private readonly pushes: EpisodePush[];
  private closed = false;

  /** Builds the task's ragdoll in `engine`; `controller` drives it (an encoding's, from a genome). */
  constructor(engine: Engine, task: TaskConfig, controller: Controller) {
    const enc = getEncoding(task.encoding.name);
    this.task = task;
    this.controller = controller;
    this.dt = 1 / task.stepHz;
    this.usesMotors = enc.usesMotors;
    this.usesForces = enc.usesForces;
    this.reaction = task.encoding.torqueReaction;
    this.pushes = pushSteps(resolvePushes(task.pushes), task.stepHz);
    this.sim = engine.buildRagdoll(task);
  }

  /** Simulates one physics step (see the order above). */
  step(): void {
    if (this.closed) throw new Error('this episode was closed');
    const s = this.steps,
      { sim, controller, frame, dt, v } = this;
    const bodies = sim.bodies;
    const pushes = this.pushes;
    // From the last to the first: the task's pushes act in reverse start order, as they always have.
    for (let k = pushes.length - 1; k >= 0; k--) {
      const p = pushes[k];
      if (s >= p.to) {
        pushes.splice(k, 1);
        continue;
      }
      if (s < p.from) continue;
      v.x = p.fx * dt;
      v.y = p.fy * dt;
      v.z = p.fz * dt;
      bodies[p.part].applyImpulse(v, true);
    }
    if (s % controller.period === 0) {
      const sensors = this.sensors;
      sensors.step = s;
      if (controller.closedLoop) readSensors(sim, sensors);
      if (controller.control(sensors, frame)) {
        if (sim.motorGains) sim.setMotorTargets(frame.target);
        else netTorques(frame.torque, this.reaction, this.net);
      }
    }
    if (!this.usesMotors) {
      const net = this.net,
        forces = this.usesForces;
      for (let i = 0; i < PART_COUNT; i++) {
        const o = i * 3;
        const b = bodies[i];
        // Impulses (torque * dt) rather than addTorque: they act for this step only, no reset calls.
        v.x = net[o] * dt;
        v.y = net[o + 1] * dt;
        v.z = net[o + 2] * dt;
        b.applyTorqueImpulse(v, true);
        if (forces) {
          const push = frame.pushOff[i] > 0 && sim.touchesGround(i) ? frame.pushOff[i] : 0;
          v.x = frame.force[o] * dt;
          v.y = (frame.force[o + 1] + push) * dt;
          v.z = frame.force[o + 2] * dt;
          b.applyImpulse(v, true);
        }
      }
    }
    sim.step();
    this.steps = s + 1;
  }

  /** Adds a push (play mode's); it acts from its `from` step on, after the task's own at each step. */
  addPush(p: EpisodePush): void {
    this.pushes.push(p);
  }

  /** Pushes not over yet that act at some step in [from, to). */
  pushesActing(from: number, to: number): EpisodePush[] {
    return this.pushes.filter((p) => p.from < to && p.to > from);
  }

  /** Every sensor now into `out` (sensors.ts), without disturbing the controller's buffer. */
  readSensors(out: Sensors = createSensors()): Sensors {
    readSensors(this.sim, out);
    return out;
  }

  /** Releases the engine memory; the episode is unusable after. Idempotent. */
  close(): void {
    if (this.closed) return;
    this.closed = true;
    this.sim.free();
  }

  get isClosed(): boolean {
    return this.closed;
  }
}

/**
 * Torque on each part: its own and, with reaction on, minus its children's, so a torque that
 * turns a part turns its parent the other way, as a muscle across the joint would.
 */
function netTorques(torque: Float32Array, reaction: boolean, net: Float64Array): void {
  net.fill(0);
  for (let i = 0; i < PART_COUNT; i++) {
    const o = i * 3,
      p = PARTS[i].parent;
    net[o] += torque[o];
    net[o + 1] += torque[o + 1];
    net[o + 2] += torque[o + 2];
    if (reaction && p >= 0) {
      net[p * 3] -= torque[o];
      net[p * 3 + 1] -= torque[o + 1];
      net[p * 3 + 2] -= torque[o + 2];
    }
  }
}
