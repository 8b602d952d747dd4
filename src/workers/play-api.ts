/**
 * Play mode's worker API (types only: the page imports it without Rapier). One worker holds one
 * live session (sim/live-session.ts); the page asks it for a few steps per drawn frame.
 */
import type { TaskConfig } from '../core/task.ts';

/** A push acting on the walker: the part and the force (N, world axes). */
export interface ActivePush {
  part: number;
  fx: number;
  fy: number;
  fz: number;
}

export interface PlayFrame {
  /** Every part's pose (core/body/pose.ts FRAME_FLOATS floats). */
  pose: Float32Array;
  /** Physics steps simulated since the start (or the last reset). */
  step: number;
  /** Whether the head is below the upright line (core/fitness/gait-report.ts). */
  fallen: boolean;
  /** Pushes that acted during the steps of this call. */
  pushes: ActivePush[];
  /** The zone the controller heads for (a course's waypoints, then the flag). */
  zone: number;
  /** Worker milliseconds the steps of this call took (to tell a slow machine from a slow page). */
  simMs: number;
}

export interface PlayWorkerApi {
  /** Loads the engine build and builds the session; throws a one-line error for what it cannot play. */
  start(engine: string, task: TaskConfig, genome: Float32Array, scenario: number): Promise<{ engine: string }>;
  /** Simulates `steps` physics steps (0: none) and returns the frame after them. */
  advance(steps: number): Promise<PlayFrame>;
  push(part: number, force: { x: number; y: number; z: number }, seconds: number): Promise<void>;
  /** A new flag (null: keep it) and target speed (null: unregulated; undefined: keep it). */
  steer(target: { x: number; z: number } | null, speed?: number | null): Promise<void>;
  /** Back to the spawn pose, the task's flag and speed. */
  reset(): Promise<void>;
  stop(): Promise<void>;
}
