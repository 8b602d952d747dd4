/**
 * The walking genes of the capture controller (core/control/capture.ts), appended after its 25
 * standing and stepping genes (capture-params.ts) by the `capture-walk` encoding. The `capture`
 * encoding's genomes do not hold them: it runs without any of these features, exactly as before.
 * Mapped like capture-params.ts: -1, 0 and +1 give lo, nominal and hi exactly.
 *
 * - accel: the wanted speed rises from standing at most this fast (a walk starts in a few steps,
 *   not with one step planted behind a body at rest).
 * - ankleSpeed: the stance ankle regulates the speed (toe down when faster than wanted).
 * - pushOff, pushOffShare: the stance ankle's plantarflexion over the last share of a step, and
 *   the new swing foot's while it still touches the ground (push-off at the end of stance).
 * - heelStrike: the swing ankle's dorsiflexion over the second half of the swing (heel first).
 * - swingKnee: extra knee bend early in the swing (clearance; human swing knee ~60 degrees).
 * - hurry: step timing (Khadiv et al. 2016): a step whose foot target lies beyond stepMax (the
 *   capture point runs away) ends sooner, by this much per metre out of reach; never later.
 * - abortMargin: a push toward the stance side: once the capture point lies this far beyond the
 *   stance foot's outer edge, the swing foot lands now (where it is) so the outer leg swings next.
 * - walkStepGainSide: the coronal step gain while walking (Coros: about 1.3).
 * - landHeight: a contact ends the step only with the swing ankle within this of its height over
 *   the ground standing (the foot loaded flat, not a toe scuffing the ground mid-swing).
 * - swingReach: the share of the step by which the swing ankle's target is over the landing point
 *   (the capture encoding: half): early, the hip swings the leg through at once instead of the
 *   foot trailing a target that moves, and dragging short of it after a push.
 */

import { decodeGeneParams, geneParam, geneParamGenes, geneParamValue, type GeneParam } from './gene-params.ts';

export type CaptureWalkParamName =
  | 'accel'
  | 'ankleSpeed'
  | 'pushOff'
  | 'pushOffShare'
  | 'heelStrike'
  | 'swingKnee'
  | 'hurry'
  | 'abortMargin'
  | 'walkStepGainSide'
  | 'landHeight'
  | 'swingReach';

export type CaptureWalkParam = GeneParam<CaptureWalkParamName>;

const p: (
  name: CaptureWalkParamName,
  lo: number,
  nominal: number,
  hi: number,
  description: string,
) => CaptureWalkParam = geneParam;

/** In genome order after CAPTURE_PARAMS. Appending is a new layout: never reorder or rename. */
export const CAPTURE_WALK_PARAMS: readonly CaptureWalkParam[] = [
  p('accel', 0.2, 0.6, 2, 'walking: the wanted speed rises at most this fast from standing (m/s^2)'),
  p('ankleSpeed', -0.3, 0, 1.5, "walking: stance ankle toe-down per capture offset of excess speed (x gravity's)"),
  p('pushOff', 0, 0.02, 0.6, 'walking: stance ankle plantarflexion at the end of stance (rad)'),
  p('pushOffShare', 0.1, 0.3, 0.6, 'walking: the last share of a step the push-off acts over'),
  p('heelStrike', -0.1, 0, 0.4, "walking: swing ankle dorsiflexion over the swing's second half (rad)"),
  p('swingKnee', -0.2, 0, 1, 'walking: extra swing knee bend early in the swing (rad)'),
  p('hurry', 0, 0.5, 15, 'a step ends sooner by this factor per metre its target lies out of reach'),
  p('abortMargin', -0.1, 0, 0.2, "m the capture point may pass the stance foot's outer edge before the swing lands"),
  p('walkStepGainSide', 0.6, 1, 2, 'walking: sideways step per unit of the inverted-pendulum step'),
  p('landHeight', 0.02, 0.15, 0.3, 'a touchdown needs the swing ankle within this of its standing height (m)'),
  p('swingReach', 0.05, 0.1, 0.6, "walking: share of the step by which the swing ankle's target is over the landing"),
];
export type CaptureWalkParams = Record<CaptureWalkParamName, number>;
export const CAPTURE_WALK_PARAM_COUNT = CAPTURE_WALK_PARAMS.length;

/** Gene value in [-1, 1] -> parameter value. */
export function captureWalkParamValue(i: number, x: number): number {
  return geneParamValue(CAPTURE_WALK_PARAMS[i], x);
}

/** The walking parameters from genome[at .. at + CAPTURE_WALK_PARAM_COUNT). */
export function decodeCaptureWalk(genome: Float32Array, at: number): CaptureWalkParams {
  return decodeGeneParams(CAPTURE_WALK_PARAMS, genome, at);
}

/** Normalised gene values of these parameter values (the others 0, their nominal). */
export function captureWalkGenes(values: Readonly<Partial<CaptureWalkParams>>): Float32Array {
  return geneParamGenes(CAPTURE_WALK_PARAMS, values, 'capture-walk');
}
