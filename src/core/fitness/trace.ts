/** What the fitness terms read: an episode's samples and gait trace, and the task around them. */
import type { GaitTrace } from './gait-report.ts';

export type V3 = readonly [number, number, number];

/** The state the terms look at, at one moment of an episode. */
export interface Sample {
  /** Physics step after which it was taken (0 = before the first step). */
  step: number;
  pelvis: V3;
  head: V3;
  footL: V3;
  footR: V3;
  /** Whether each foot touches the ground. */
  contactL: boolean;
  contactR: boolean;
}

export interface Trace {
  /** The state before the first step. */
  initial: Sample;
  /** Samples every task.sampleSeconds, in order; the last one is the final state. */
  samples: Sample[];
  /** The gait report's trace at the control rate, through the judging second (absent: no gait terms). */
  gait?: GaitTrace;
}

/** A zone on the ground: the target or a course's flag. */
export interface Zone {
  x: number;
  z: number;
  radius: number;
}

/**
 * What the terms read of a task (a TaskConfig is one). Structural, so that this module never
 * imports task.ts, which composes the terms' schemas into the task's.
 */
export interface TermTask {
  episodeSeconds: number;
  stepHz: number;
  sampleSeconds: number;
  endOnFall: boolean;
  start: { x: number; z: number };
  target: Zone;
  waypoints?: readonly Zone[];
}

export const clamp01 = (x: number) => (x < 0 ? 0 : x > 1 ? 1 : x);

export function planarDistance(x: number, z: number, tx: number, tz: number): number {
  const dx = x - tx,
    dz = z - tz;
  return Math.sqrt(dx * dx + dz * dz);
}

/** Samples a whole episode of the task has (every sample interval, and the last step): the mean terms' divisor under endOnFall. */
export function episodeSamples(task: TermTask): number {
  const steps = Math.round(task.episodeSeconds * task.stepHz),
    every = Math.max(1, Math.round(task.sampleSeconds * task.stepHz));
  return Math.floor(steps / every) + (steps % every === 0 ? 0 : 1);
}
