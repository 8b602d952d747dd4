/**
 * The weight-shift genes of the capture controller (core/control/capture.ts), appended after the
 * capture-recover genome's 38 by the `capture-shift` encoding. Genomes of `capture`,
 * `capture-walk` and `capture-recover` do not hold them and run exactly as before. Mapped like
 * capture-params.ts: -1, 0 and +1 give lo, nominal and hi exactly.
 *
 * - shiftGate, shiftMax: lift-off gated by load (cartwheel-3d gates the touchdown by foot load;
 *   this gates the lift-off the same way). A step's leg stays down, held as a support, until the
 *   capture point lies within shiftGate of the way from the stance foot to it (the load has moved
 *   off it), its foot leaves the ground, or shiftMax seconds pass. If instead the capture point
 *   runs to within shiftGate of the swing foot (the stance foot unloads: a push toward the swing
 *   foot's side in double support), the legs swap and the unloaded one steps. Without it a leg
 *   bearing half the body after a wide recovery step was told to swing, its knee folded and the
 *   pelvis sank 0.3 m (docs/walking.md). shiftMax 0: lifts at once, as capture-recover does.
 * - placeSpeed: the walking step shortened by this many seconds of the speed shortfall (wanted
 *   minus actual forward speed; longer when faster than wanted), so the speed comes from where
 *   the foot lands rather than from leaning the trunk.
 */

import { decodeGeneParams, geneParam, type GeneParam } from './gene-params.ts';
import { fwdOf, rightOf, type Heading } from './frames.ts';

export type CaptureShiftParamName = 'shiftGate' | 'shiftMax' | 'placeSpeed';

/** In genome order after CAPTURE_RECOVER_PARAMS. Appending is a new layout: never reorder or rename. */
export const CAPTURE_SHIFT_PARAMS: readonly GeneParam<CaptureShiftParamName>[] = [
  geneParam(
    'shiftGate',
    0,
    0.3,
    0.5,
    'share of the way from the stance foot to the swing foot the capture point may lie at lift-off',
  ),
  geneParam('shiftMax', 0, 0.03, 0.3, 's a loaded swing foot is held down at most before it lifts'),
  geneParam('placeSpeed', 0, 0.1, 0.6, 's of the speed shortfall the walking step is shortened by'),
];
export type CaptureShiftParams = Record<CaptureShiftParamName, number>;
export const CAPTURE_SHIFT_PARAM_COUNT = CAPTURE_SHIFT_PARAMS.length;

/** The weight-shift parameters from genome[at .. at + CAPTURE_SHIFT_PARAM_COUNT). */
export function decodeCaptureShift(genome: Float32Array, at: number): CaptureShiftParams {
  return decodeGeneParams(CAPTURE_SHIFT_PARAMS, genome, at);
}

/**
 * Where the capture point (xiF, xiS, heading frame) lies along the line from the stance ankle to
 * the swing ankle (world positions): 0 over the stance foot, 1 over the swing foot, clamped to
 * [0, 1]; 0 when the feet are within 5 cm of each other (nothing to shift).
 */
export function swingShare(h: Heading, stance: Float64Array, swing: Float64Array, xiF: number, xiS: number): number {
  const sf = fwdOf(h, stance[0], stance[2]),
    ss = rightOf(h, stance[0], stance[2]);
  const df = fwdOf(h, swing[0], swing[2]) - sf,
    ds = rightOf(h, swing[0], swing[2]) - ss;
  const d2 = df * df + ds * ds;
  if (!(d2 > 0.0025)) return 0;
  const k = ((xiF - sf) * df + (xiS - ss) * ds) / d2;
  return k < 0 ? 0 : k > 1 ? 1 : k;
}

/** What a held step's leg does this control step (liftDecision). */
export const Lift = { hold: 0, lift: 1, swap: 2 } as const;

/**
 * A step's leg held down since `seconds` ago, the capture point at `share` of the way from the
 * stance foot to it (swingShare), its foot `down` or not: held on while loaded (share beyond
 * shiftGate) and down, for up to shiftMax; lifted once unloaded; swapped for the other leg (which
 * then lifts) when the capture point runs within shiftGate of this foot instead.
 */
export function liftDecision(sh: CaptureShiftParams, share: number, down: boolean, seconds: number): number {
  if (!(down && share > sh.shiftGate && seconds < sh.shiftMax)) return Lift.lift;
  return share < 1 - sh.shiftGate ? Lift.hold : Lift.swap;
}
