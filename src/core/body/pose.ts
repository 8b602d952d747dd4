/**
 * Recorded poses and the fitness sampling schedule, one definition for the simulator (which
 * writes poses and samples the episode) and the page (which reads poses and re-derives the terms
 * from them). Pure data: the page imports this without pulling the physics engine in.
 *
 * A recording is frames of PART_COUNT parts x (px, py, pz, qx, qy, qz, qw), float32: frame 0 is
 * the spawn pose, frame k the pose after physics step k.
 */
import { usesGaitTrace, type Sample, type Trace } from '../fitness/terms.ts';
import {
  CONTACT_L,
  CONTACT_R,
  GAIT_EVERY,
  GAIT_FRAME,
  GF,
  targetDirection,
  type GaitTrace,
} from '../fitness/gait-report.ts';
import { PART, PART_COUNT } from './model.ts';
import { POSTURE_FRAME, writePosture } from './posture.ts';
import { groundHeight, groundModel } from '../scenario/ground.ts';

/** The parts writePosture reads, in its order (as the simulator's recorder). */
const POSTURE_PARTS = [PART.chest, PART.thighL, PART.shinL, PART.thighR, PART.shinR];
import type { TaskConfig } from '../task.ts';

/** Floats per part per frame: position xyz, rotation quaternion xyzw. */
export const POSE_STRIDE = 7;
export const FRAME_FLOATS = PART_COUNT * POSE_STRIDE;

/** Frames in a recording. */
export function frameCount(poses: Float32Array): number {
  return Math.floor(poses.length / FRAME_FLOATS);
}

/** Offset of `part`'s pose in frame `frame`. */
export function poseOffset(frame: number, part: number): number {
  return frame * FRAME_FLOATS + part * POSE_STRIDE;
}

/** Physics steps between fitness samples. */
export function sampleInterval(task: TaskConfig): number {
  return Math.max(1, Math.round(task.sampleSeconds * task.stepHz));
}

/** Whether the state after step `step` (1..steps) is a fitness sample: every interval, and the last step. */
export function isSampleStep(step: number, steps: number, interval: number): boolean {
  return step % interval === 0 || step === steps;
}

type MutableV3 = [number, number, number];
/** A Sample whose arrays are filled in place (reused frame after frame). */
export interface SampleBuffer extends Sample {
  pelvis: MutableV3;
  head: MutableV3;
  footL: MutableV3;
  footR: MutableV3;
}

export function sampleBuffer(): SampleBuffer {
  return {
    step: 0,
    pelvis: [0, 0, 0],
    head: [0, 0, 0],
    footL: [0, 0, 0],
    footR: [0, 0, 0],
    contactL: false,
    contactR: false,
  };
}

/**
 * The Sample of recorded frame `frame`. A recording has no contacts: a foot counts as touching
 * when its centre is below `footContactY`.
 */
export function readSample(
  poses: Float32Array,
  frame: number,
  footContactY: number,
  out: SampleBuffer = sampleBuffer(),
): SampleBuffer {
  const at = (part: number, v: MutableV3) => {
    const o = poseOffset(frame, part);
    v[0] = poses[o];
    v[1] = poses[o + 1];
    v[2] = poses[o + 2];
  };
  out.step = frame;
  at(PART.pelvis, out.pelvis);
  at(PART.head, out.head);
  at(PART.footL, out.footL);
  at(PART.footR, out.footR);
  out.contactL = out.footL[1] < footContactY;
  out.contactR = out.footR[1] < footContactY;
  return out;
}

/**
 * The trace the simulator would have sampled had the episode ended after step `last` (the last
 * recorded frame at most): frame 0, then every sample interval, then `last` itself. Buffers from
 * `pool` are reused (and added to), so a caller drawing every frame allocates nothing.
 */
export function traceFromPoses(
  poses: Float32Array,
  task: TaskConfig,
  last: number,
  footContactY: number,
  pool: SampleBuffer[] = [],
  initial: SampleBuffer = sampleBuffer(),
): Trace {
  const end = Math.max(0, Math.min(last, frameCount(poses) - 1));
  const every = sampleInterval(task);
  readSample(poses, 0, footContactY, initial);
  const samples: Sample[] = [];
  const take = (frame: number) => {
    if (samples.length >= pool.length) pool.push(sampleBuffer());
    samples.push(readSample(poses, frame, footContactY, pool[samples.length]));
  };
  for (let f = every; f <= end; f += every) take(f);
  // The last frame counts as the final sample, as the episode's last step does (a 0-step view samples frame 0).
  if (end % every !== 0 || end === 0) take(end);
  // A recording that stops short of the episode ended there at a fall (endOnFall): the simulator
  // scores it against the whole episode's length (the share of it before the fall), not as an
  // episode that was planned to end at that frame.
  const planned = Math.round(task.episodeSeconds * task.stepHz);
  const episode = end === frameCount(poses) - 1 && end < planned ? planned : end;
  // The gait trace costs a pass over the recording: only for a task whose terms read it.
  return usesGaitTrace(task)
    ? { initial, samples, gait: gaitTraceFromPoses(poses, task, end, footContactY, episode) }
    : { initial, samples };
}

/**
 * The gait report's trace (core/fitness/gait-report.ts) read from a recording up to frame `last`, as the
 * simulator records it (a frame every GAIT_EVERY steps, direction from start to target), with
 * foot contact estimated from height and no judging second: the report "if it ended now".
 */
export function gaitTraceFromPoses(
  poses: Float32Array,
  task: TaskConfig,
  last: number,
  footContactY: number,
  episodeSteps = last,
): GaitTrace {
  const n = Math.floor(last / GAIT_EVERY) + 1;
  const frames = new Float64Array(n * GAIT_FRAME),
    contacts = new Uint8Array(n),
    posture = new Float64Array(n * POSTURE_FRAME);
  const dir = targetDirection(task);
  const ground = groundModel(task),
    flat = ground.kind === 'flat';
  // Heights above the ground under each point (flat: the recorded y itself).
  const above = (o: number) => (flat ? poses[o + 1] : poses[o + 1] - groundHeight(ground, poses[o], poses[o + 2]));
  const q = new Float64Array(POSTURE_PARTS.length * 4);
  for (let k = 0; k < n; k++) {
    const f = k * GAIT_EVERY,
      o = k * GAIT_FRAME;
    const h = poseOffset(f, PART.head),
      p = poseOffset(f, PART.pelvis),
      l = poseOffset(f, PART.footL),
      r = poseOffset(f, PART.footR);
    frames[o + GF.headY] = above(h);
    frames[o + GF.pelvisX] = poses[p];
    frames[o + GF.pelvisZ] = poses[p + 2];
    frames[o + GF.footLX] = poses[l];
    frames[o + GF.footLZ] = poses[l + 2];
    frames[o + GF.footRX] = poses[r];
    frames[o + GF.footRZ] = poses[r + 2];
    contacts[k] = (above(l) < footContactY ? CONTACT_L : 0) | (above(r) < footContactY ? CONTACT_R : 0);
    for (let j = 0; j < POSTURE_PARTS.length; j++) {
      const b = poseOffset(f, POSTURE_PARTS[j]) + 3;
      q[j * 4] = poses[b];
      q[j * 4 + 1] = poses[b + 1];
      q[j * 4 + 2] = poses[b + 2];
      q[j * 4 + 3] = poses[b + 3];
    }
    writePosture(q, dir.x, dir.z, posture, k * POSTURE_FRAME);
  }
  return {
    stepHz: task.stepHz,
    every: GAIT_EVERY,
    episodeFrames: Math.floor(episodeSteps / GAIT_EVERY) + 1,
    frames,
    contacts,
    dirX: dir.x,
    dirZ: dir.z,
    posture,
  };
}
