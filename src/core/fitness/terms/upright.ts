/** The terms read from the samples: head height, the thesis's refined walking function, progress made while upright. */
import { z } from 'zod';
import { PART, PARTS, STANDING_HEAD_Y } from '../../body/model.ts';
import { defineTerm, towardTarget, weight } from '../term-entry.ts';
import { clamp01, episodeSamples, planarDistance, type Sample, type Trace, type TermTask, type V3 } from '../trace.ts';

function horizontalDistance(a: V3, x: number, z: number): number {
  return planarDistance(a[0], a[2], x, z);
}

/**
 * Thesis walking v1: mean over samples of head height / standing head height, clamped. `expected`:
 * the samples of a whole episode; one that ended early (endOnFall) scores 0 for those it missed,
 * so falling early never raises a mean.
 */
export function headHeight(trace: Trace, expected = 0): number {
  const s = trace.samples;
  if (s.length === 0) return 0;
  let sum = 0;
  for (const x of s) sum += clamp01(x.head[1] / STANDING_HEAD_Y);
  return sum / Math.max(s.length, expected);
}

/** Height of a foot's centre when it stands flat on the ground. */
const FOOT_REST_Y = PARTS[PART.footL].center[1];
/** How far above rest a foot may be before "feet near the ground" scores 0. */
const FOOT_LIFT_RANGE = 0.4;
/**
 * Head-to-feet horizontal offset: within ALIGN_SLACK counts as aligned (standing upright the head
 * is ~7 cm behind the feet's centres, which sit forward of the ankles), ALIGN_SLACK + ALIGN_RANGE
 * scores 0.
 */
const ALIGN_SLACK = 0.1;
const ALIGN_RANGE = 0.4;

/**
 * One sample of the thesis's refined walking function (4.4), the mean of three parts:
 * - feet near the ground: 1 when both feet rest on it, 0 when they are FOOT_LIFT_RANGE above;
 * - head height, counted only while at least one foot touches the ground;
 * - head above the feet: 1 when the head is (nearly) straight above the feet's midpoint.
 * A sample scores 0 when either foot is above the head (the thesis's jump-and-flip exploit).
 */
export function thesisWalkSample(s: Sample): number {
  if (s.footL[1] > s.head[1] || s.footR[1] > s.head[1]) return 0;
  const lift = (Math.max(0, s.footL[1] - FOOT_REST_Y) + Math.max(0, s.footR[1] - FOOT_REST_Y)) / 2;
  const feet = clamp01(1 - lift / FOOT_LIFT_RANGE);
  const head = s.contactL || s.contactR ? clamp01(s.head[1] / STANDING_HEAD_Y) : 0;
  const mx = (s.footL[0] + s.footR[0]) / 2,
    mz = (s.footL[2] + s.footR[2]) / 2;
  const align = clamp01(1 - Math.max(0, horizontalDistance(s.head, mx, mz) - ALIGN_SLACK) / ALIGN_RANGE);
  return (feet + head + align) / 3;
}

/** The refined walking function's mean over samples; `expected` as for headHeight. */
export function thesisWalk(trace: Trace, expected = 0): number {
  const s = trace.samples;
  if (s.length === 0) return 0;
  let sum = 0;
  for (const x of s) sum += thesisWalkSample(x);
  return sum / Math.max(s.length, expected);
}

/** Head height (relative to standing) below which the ragdoll counts as fallen for `walk`. */
const UPRIGHT_LOW = 0.6;
/** Head height (relative to standing) from which it counts as fully upright. */
const UPRIGHT_HIGH = 0.9;

/**
 * Walking: progress toward the target made while upright. Each sample interval adds the pelvis's
 * advance along the start-to-target direction, weighted by how upright the ragdoll is (head
 * height between UPRIGHT_LOW and UPRIGHT_HIGH of standing maps to 0..1); the sum is divided by
 * the start-to-target distance and clamped. Falling forward earns almost nothing, moving back
 * while upright subtracts, so neither diving nor rocking pays.
 */
export function walk(trace: Trace, task: TermTask): number {
  const p0 = trace.initial.pelvis;
  const dx = task.target.x - p0[0],
    dz = task.target.z - p0[2];
  const d0 = Math.sqrt(dx * dx + dz * dz);
  if (!(d0 > 0)) return 0;
  const ux = dx / d0,
    uz = dz / d0;
  let prev = trace.initial,
    sum = 0;
  for (const s of trace.samples) {
    const upright = clamp01((s.head[1] / STANDING_HEAD_Y - UPRIGHT_LOW) / (UPRIGHT_HIGH - UPRIGHT_LOW));
    sum += upright * ((s.pelvis[0] - prev.pelvis[0]) * ux + (s.pelvis[2] - prev.pelvis[2]) * uz);
    prev = s;
  }
  return clamp01(sum / d0);
}

export const headHeightTerm = defineTerm(z.object({ term: z.literal('headHeight'), weight: weight() }).strict(), {
  description: 'mean head height relative to standing (thesis walking v1)',
  value: (_t, trace, task) => headHeight(trace, task.endOnFall ? episodeSamples(task) : 0),
});

export const thesisWalkTerm = defineTerm(z.object({ term: z.literal('thesisWalk'), weight: weight() }).strict(), {
  description:
    'feet on the ground, head up while a foot touches, head above feet, 0 when feet above head (thesis walking, refined)',
  needs: () => ({ contacts: true }),
  value: (_t, trace, task) => thesisWalk(trace, task.endOnFall ? episodeSamples(task) : 0),
});

export const walkTerm = defineTerm(z.object({ term: z.literal('walk'), weight: weight() }).strict(), {
  description: 'progress toward the target made while upright (falling forward earns nothing)',
  needs: towardTarget,
  value: (_t, trace, task) => walk(trace, task),
});
