/**
 * Records what the gait lab's fitness terms read (core/fitness/gait-report.ts GaitLabFrames,
 * core/gait/natural.ts): every part's pose and the joint motors' targets, a frame whenever the
 * gait trace takes one (frame 0 and every GAIT_EVERY steps). Made only for a task whose terms
 * need it (termsNeed(task, 'gaitLab')): it reads every body at the gait trace's rate.
 */
import { PART_COUNT } from '../core/body/model.ts';
import { FRAME_FLOATS } from '../core/body/pose.ts';
import { partStrengths } from '../core/control/encodings.ts';
import { GAIT_EVERY, type GaitLabFrames } from '../core/fitness/gait-report.ts';
import type { TaskConfig } from '../core/task.ts';
import type { RagdollSim } from './engine.ts';
import type { Controller } from '../core/control/controller.ts';

const TARGETS = PART_COUNT * 3;

export class LabRecorder {
  private readonly poses: Float32Array;
  private readonly targets: Float32Array | null;
  private readonly gains: Float64Array | null;
  private readonly limits: Float32Array | null;
  private n = 0;

  /** Room for `steps + judgeSteps` steps; `gains` the ragdoll's motor gains (null: no motors, no targets). */
  constructor(task: TaskConfig, steps: number, judgeSteps: number, gains: Float64Array | null) {
    const total = Math.floor((steps + judgeSteps) / GAIT_EVERY) + 1;
    this.poses = new Float32Array(total * FRAME_FLOATS);
    this.gains = gains;
    this.targets = gains ? new Float32Array(total * TARGETS) : null;
    this.limits = gains ? partStrengths(task.encoding).motor : null;
  }

  /**
   * Adds a frame: the poses now and, into the frame before, `target` (the motor targets in force
   * over the last step, so frame k holds the targets that drove the ragdoll toward frame k + 1).
   */
  record(sim: RagdollSim, target: Float32Array | null): void {
    let o = this.n * FRAME_FLOATS;
    const a = this.poses;
    for (const b of sim.bodies) {
      const p = b.translation(),
        q = b.rotation();
      a[o++] = p.x;
      a[o++] = p.y;
      a[o++] = p.z;
      a[o++] = q.x;
      a[o++] = q.y;
      a[o++] = q.z;
      a[o++] = q.w;
    }
    if (this.targets && target && this.n > 0) this.targets.set(target, (this.n - 1) * TARGETS);
    this.n++;
  }

  frames(): GaitLabFrames {
    return {
      poses: this.poses.subarray(0, this.n * FRAME_FLOATS),
      targets: this.targets ? this.targets.subarray(0, this.n * TARGETS) : null,
      gains: this.gains,
      limits: this.limits,
    };
  }
}

/**
 * The controller as it is, with its last motor targets kept for the recorders: the same calls
 * with the same arguments and results, so the episode is bit for bit what it would be.
 */
export function watchTargets(c: Controller): { controller: Controller; current(): Float32Array | null } {
  let last: Float32Array | null = null;
  return {
    controller: {
      period: c.period,
      closedLoop: c.closedLoop,
      control(sensors, out) {
        last = out.target;
        return c.control(sensors, out);
      },
    },
    current: () => last,
  };
}
