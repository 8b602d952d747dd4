/**
 * Poses out of the engine, in the recording layout of core/body/pose.ts (FRAME_FLOATS floats a
 * frame: per part its position and rotation quaternion, model order).
 */
import { FRAME_FLOATS, POSE_STRIDE } from '../core/body/pose.ts';
import { PART_COUNT, PARTS } from '../core/body/model.ts';
import type { TaskConfig } from '../core/task.ts';
import type { RagdollSim } from './engine.ts';
import { SPAWN_LIFT } from './world.ts';

/** Every body's pose now into frame `frame` of `out`. */
export function writePose(sim: Pick<RagdollSim, 'bodies'>, out: Float32Array, frame: number): void {
  let o = frame * FRAME_FLOATS;
  for (const b of sim.bodies) {
    const p = b.translation(),
      q = b.rotation();
    out[o++] = p.x;
    out[o++] = p.y;
    out[o++] = p.z;
    out[o++] = q.x;
    out[o++] = q.y;
    out[o++] = q.z;
    out[o++] = q.w;
  }
}

/** One frame: every part at its spawn position, unrotated (what the world builder creates), without an engine. */
export function spawnPose(task: TaskConfig): Float32Array {
  const out = new Float32Array(FRAME_FLOATS);
  for (let i = 0; i < PART_COUNT; i++) {
    const c = PARTS[i].center,
      o = i * POSE_STRIDE;
    out[o] = c[0] + task.start.x;
    out[o + 1] = c[1] + SPAWN_LIFT;
    out[o + 2] = c[2] + task.start.z;
    out[o + 6] = 1;
  }
  return out;
}
