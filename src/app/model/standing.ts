/**
 * The ragdoll as it stands before its first step: every part at its rest centre, unrotated, at the
 * task's start (what the simulator builds, without its small spawn lift). One frame of poses, so
 * the page can show the body before Evolve is pressed.
 */
import { FRAME_FLOATS, POSE_STRIDE } from '../../core/body/pose.ts';
import { PARTS } from '../../core/body/model.ts';
import type { TaskConfig } from '../../core/task.ts';

export function standingPose(task: Pick<TaskConfig, 'start'>): Float32Array {
  const out = new Float32Array(FRAME_FLOATS);
  PARTS.forEach((p, i) => {
    const o = i * POSE_STRIDE;
    out[o] = p.center[0] + task.start.x;
    out[o + 1] = p.center[1];
    out[o + 2] = p.center[2] + task.start.z;
    out[o + 6] = 1;
  });
  return out;
}
