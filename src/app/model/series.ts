/**
 * Curves over an episode from its recorded trajectory, for the replay's "terms over time" chart:
 * each fitness term of the task "so far" (the value it would have if the episode ended there,
 * computed with the simulator's own term functions via LiveTerms), the head height relative to
 * standing, and the pelvis's distance to the target.
 *
 * Derived from the recorded float32 poses (foot contact estimated from height), so they show
 * the shape of the episode; the exact final values come from the simulation result.
 */
import { clamp01, type TermName, type TermValues } from '../../core/fitness/terms.ts';
import { PART, STANDING_HEAD_Y } from '../../core/body/model.ts';
import type { TaskConfig } from '../../core/task.ts';
import { LiveTerms } from './live-terms.ts';
import { FRAME_FLOATS, POSE_STRIDE, frameCount } from '../../core/body/pose.ts';

/** Points per second of episode: smooth enough for a small chart, cheap to compute. */
const POINTS_PER_SECOND = 20;

export interface SeriesCurve {
  key: TermName | 'fitness' | 'head' | 'distance';
  label: string;
  values: Float64Array;
  axis: 'unit' | 'metres';
}

export interface EpisodeSeries {
  /** Seconds since the start, per point. */
  time: Float64Array;
  /** Recorded frame of each point. */
  frame: Int32Array;
  curves: SeriesCurve[];
}

/** Position of `part` in frame `frame` of a recording. */
export function partPosition(poses: Float32Array, frame: number, part: number): [number, number, number] {
  const o = frame * FRAME_FLOATS + part * POSE_STRIDE;
  return [poses[o], poses[o + 1], poses[o + 2]];
}

export function episodeSeries(poses: Float32Array, task: TaskConfig): EpisodeSeries {
  const frames = frameCount(poses);
  const every = Math.max(1, Math.round(task.stepHz / POINTS_PER_SECOND));
  const picks: number[] = [];
  for (let f = 0; f < frames; f += every) picks.push(f);
  if (frames > 0 && picks[picks.length - 1] !== frames - 1) picks.push(frames - 1);
  const n = picks.length;
  const time = new Float64Array(n),
    frame = Int32Array.from(picks);
  const termNames = task.fitness.terms.map((t) => t.term);
  const termCurves = termNames.map((t) => new Float64Array(n));
  const fitness = new Float64Array(n),
    head = new Float64Array(n),
    distance = new Float64Array(n);
  const live = new LiveTerms();
  const out: TermValues = {};
  picks.forEach((f, i) => {
    time[i] = f / task.stepHz;
    fitness[i] = live.compute(poses, f, task, out);
    termNames.forEach((t, k) => {
      termCurves[k][i] = out[t] ?? 0;
    });
    head[i] = clamp01(partPosition(poses, f, PART.head)[1] / STANDING_HEAD_Y);
    const [x, , z] = partPosition(poses, f, PART.pelvis);
    const dx = x - task.target.x,
      dz = z - task.target.z;
    distance[i] = Math.sqrt(dx * dx + dz * dz);
  });
  const curves: SeriesCurve[] = termNames.map((t, k) => ({
    key: t,
    label: `${t} so far`,
    values: termCurves[k],
    axis: 'unit' as const,
  }));
  if (termNames.length > 1) curves.push({ key: 'fitness', label: 'fitness so far', values: fitness, axis: 'unit' });
  if (!termNames.includes('headHeight')) curves.push({ key: 'head', label: 'head height', values: head, axis: 'unit' });
  curves.push({ key: 'distance', label: 'pelvis to target', values: distance, axis: 'metres' });
  return { time, frame, curves };
}
