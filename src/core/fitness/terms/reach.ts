/** The terms toward the target: the thesis's reach (optionally judged upright) and a course of flags. */
import { z } from 'zod';
import { fallFrame, GAIT_FRAME, GF, JUDGE_SECONDS, type GaitTrace } from '../gait-report.ts';
import { defineTerm, weight } from '../term-entry.ts';
import { clamp01, planarDistance, type Sample, type Trace, type TermTask } from '../trace.ts';

/** 1 - d((x, z), target) / d((x0, z0), target), clamped; 0 if (x0, z0) is on the target. */
function reachScore(x0: number, z0: number, x: number, z: number, task: TermTask): number {
  const d0 = planarDistance(x0, z0, task.target.x, task.target.z);
  return d0 > 0 ? clamp01(1 - planarDistance(x, z, task.target.x, task.target.z) / d0) : 0;
}

/**
 * Thesis pathfinding: 1 - d(pelvis, target) / d(start, target), on the ground plane, clamped.
 * `upright`: arriving is not enough, the ragdoll must stay: the score is the lower of the
 * episode's and the judging second's end (the gait trace's last frame), scaled by the share of
 * that time before any fall (none: 1), so a dive into the zone, or walking on through it,
 * earns little.
 */
export function reach(trace: Trace, task: TermTask, mode: 'end' | 'mean', upright = false): number {
  const atEnd = thesisReach(trace, task, mode);
  if (!upright) return atEnd;
  const g = trace.gait;
  if (!g || g.contacts.length === 0) return 0;
  const last = (g.contacts.length - 1) * GAIT_FRAME;
  const after = reachScore(
    g.frames[GF.pelvisX],
    g.frames[GF.pelvisZ],
    g.frames[last + GF.pelvisX],
    g.frames[last + GF.pelvisZ],
    task,
  );
  return Math.min(atEnd, after) * uprightShare(g);
}

/** Share of the episode and its judging second before the head dropped (gait-report.ts); 1 if it never did. */
function uprightShare(g: GaitTrace): number {
  const fall = fallFrame(g);
  if (fall < 0) return 1;
  const total = g.episodeFrames - 1 + Math.round((JUDGE_SECONDS * g.stepHz) / g.every);
  return clamp01(fall / total);
}

/** The thesis's reach: at the last sample ('end') or the mean of the samples every 0.5 s ('mean'). */
function thesisReach(trace: Trace, task: TermTask, mode: 'end' | 'mean'): number {
  const p0 = trace.initial.pelvis;
  const score = (s: Sample) => reachScore(p0[0], p0[2], s.pelvis[0], s.pelvis[2], task);
  const samples = trace.samples;
  if (samples.length === 0) return 0;
  if (mode === 'end') return score(samples[samples.length - 1]);
  // Mean of the samples every 0.5 s (thesis 4.4).
  const every = Math.round(0.5 * task.stepHz);
  let sum = 0,
    n = 0;
  for (const s of samples)
    if (s.step % every === 0) {
      sum += score(s);
      n++;
    }
  return n === 0 ? score(samples[samples.length - 1]) : sum / n;
}

/**
 * A course (task.waypoints, then the target): the zones the pelvis entered in order before any
 * fall, then the stand at the last (the upright reach score of the target), 0.7 and 0.3 of the
 * value. A zone counts only after the one before it, so cutting a corner past a flag earns
 * nothing for it.
 */
export function course(trace: Trace, task: TermTask): number {
  const g = trace.gait;
  if (!g || g.contacts.length === 0) return 0;
  const zones = [...(task.waypoints ?? []), task.target];
  const fall = fallFrame(g);
  const last = fall < 0 ? g.contacts.length - 1 : fall;
  let reached = 0;
  for (let f = 0; f <= last && reached < zones.length; f++) {
    const z = zones[reached],
      o = f * GAIT_FRAME;
    const dx = g.frames[o + GF.pelvisX] - z.x,
      dz = g.frames[o + GF.pelvisZ] - z.z;
    if (dx * dx + dz * dz < z.radius * z.radius) reached++;
  }
  const stand = reached === zones.length ? reachFromLast(trace, task) : 0;
  return (7 * (reached / zones.length) + 3 * stand) / 10;
}

/** The upright reach of the target measured from the last waypoint (the final leg of a course). */
function reachFromLast(trace: Trace, task: TermTask): number {
  const w = task.waypoints;
  const from = w && w.length > 0 ? w[w.length - 1] : null;
  if (!from) return reach(trace, task, 'end', true);
  const g = trace.gait!;
  const lastF = (g.contacts.length - 1) * GAIT_FRAME;
  const atEnd = trace.samples.length > 0 ? trace.samples[trace.samples.length - 1].pelvis : trace.initial.pelvis;
  const end = reachScore(from.x, from.z, atEnd[0], atEnd[2], task);
  const after = reachScore(from.x, from.z, g.frames[lastF + GF.pelvisX], g.frames[lastF + GF.pelvisZ], task);
  return Math.min(end, after) * uprightShare(g);
}

export const reachTerm = defineTerm(
  z
    .object({
      term: z.literal('reach'),
      weight: weight(),
      /** 'end': distance at the end of the episode; 'mean': mean of samples every 0.5 s. */
      mode: z.enum(['end', 'mean']).default('end'),
      /**
       * true: the ragdoll has to stay: the score is the lower of the values at the episode's end
       * and at the end of the judging second after it, times the share of that time before a fall
       * (head below 60 % of its standing height), so a dive into the zone or walking on through it
       * earns little and arriving to stand there earns all. Absent or false (the thesis's): the
       * distance alone.
       */
      upright: z.boolean().optional(),
    })
    .strict(),
  {
    description:
      "pelvis distance to the target zone, relative to the start (thesis pathfinding); with upright, the lower of the values at the episode's end and a second later, scaled by the time before any fall",
    needs: (t) => ({ target: true, gaitTrace: t.upright === true }),
    // 'mean' reads the samples every 0.5 s: there must be one there.
    validate: (t, task) => {
      const half = 0.5 * task.stepHz,
        ss = Math.round(task.sampleSeconds * task.stepHz);
      return t.mode === 'mean' && (Math.abs(half - Math.round(half)) > 1e-9 || Math.round(half) % ss !== 0)
        ? [
            {
              path: ['sampleSeconds'],
              message:
                'reach with mode "mean" samples every 0.5 s: sampleSeconds must divide 0.5 s and 0.5 s must be a whole number of steps',
            },
          ]
        : [];
    },
    value: (t, trace, task) => reach(trace, task, t.mode, t.upright === true),
  },
);

export const courseTerm = defineTerm(z.object({ term: z.literal('course'), weight: weight() }).strict(), {
  description:
    'a course of flags (waypoints, then the target): zones entered in order before any fall, then standing at the last',
  needs: () => ({ gaitTrace: true }),
  value: (_t, trace, task) => course(trace, task),
});
