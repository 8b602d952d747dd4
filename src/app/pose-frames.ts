/**
 * Layout of recorded poses, as `sim/evaluate.ts` writes them: frames of PART_COUNT parts x
 * (px, py, pz, qx, qy, qz, qw). Repeated here (and pinned to the simulator's constants by a
 * unit test) because the main thread must not import `src/sim`: that would bundle Rapier's
 * WASM into the page next to the worker's copy.
 */
import { PART_COUNT } from '../core/model.ts';

export const POSE_STRIDE = 7;
export const FRAME_FLOATS = PART_COUNT * POSE_STRIDE;

/** Frames in a recording (frame 0 is the spawn pose). */
export function frameCount(poses: Float32Array): number {
  return Math.floor(poses.length / FRAME_FLOATS);
}
