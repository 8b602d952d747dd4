/**
 * What a replay plays: the episode's poses followed by the judging second after it (the gait
 * report's extra second), one recording. Shared by the replay view and the script that ships the
 * walker's recorded motion with the page (scripts/walker-poses.ts), so both lay it out alike.
 */
import { FRAME_FLOATS } from '../../core/body/pose.ts';

export interface PlayedPoses {
  poses: Float32Array;
  /** Last frame index (episode steps + judged steps). */
  lastFrame: number;
  /** Judged frames after the episode (0: none). */
  judged: number;
}

export function playedPoses(r: { poses: Float32Array; extraPoses: Float32Array; steps: number }): PlayedPoses {
  // extraPoses starts with the episode's last frame: it is skipped, not repeated.
  const judged = Math.max(0, r.extraPoses.length / FRAME_FLOATS - 1);
  if (judged === 0) return { poses: r.poses, lastFrame: r.steps, judged };
  const poses = new Float32Array(r.poses.length + judged * FRAME_FLOATS);
  poses.set(r.poses);
  poses.set(r.extraPoses.subarray(FRAME_FLOATS), r.poses.length);
  return { poses, lastFrame: r.steps + judged, judged };
}

/** Whether two recordings are the same floats, bit for bit. */
export function samePoses(a: Float32Array, b: Float32Array): boolean {
  if (a.length !== b.length) return false;
  const ua = new Uint32Array(a.buffer, a.byteOffset, a.length),
    ub = new Uint32Array(b.buffer, b.byteOffset, b.length);
  for (let i = 0; i < ua.length; i++) if (ua[i] !== ub[i]) return false;
  return true;
}

/**
 * The walker's recorded motion shipped beside the page (src/app/runs/assets/walker-poses.*): which candidate
 * of which run it is, so the page plays it only for that candidate.
 */
export interface ShippedPosesMeta {
  /** The run's task (what the motion is played on before the run file is read). */
  task: unknown;
  generation: number;
  candidate: number;
  stateHash: string;
  lastFrame: number;
  judged: number;
  frameFloats: number;
}
