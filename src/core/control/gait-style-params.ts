/**
 * The gait-style genes (core/control/gait-style.ts), appended after the capture-walk encoding's 36
 * genes by the `capture-natural` encoding. They shape how the capture controller's steps look,
 * not where they go: arm swing against the legs, elbow bend, a swing knee that straightens before
 * touchdown, ankles held relative to the shin instead of foot flat to the ground, and the trunk
 * held upright by the spine. Mapped like capture-params.ts: -1, 0 and +1 give lo, nominal and hi
 * exactly. Every blend and gain is 0 at its nominal (and at lo when lo is 0): an all-zero style
 * gene block changes no target, so the capture-walk controller runs exactly as it does alone.
 *
 * - armSwing: each shoulder's flexion target per radian of the other hip's flexion over its own
 *   (half their difference), so an arm swings back as its own leg swings forward (people: the
 *   shoulder 30-40 degrees peak to peak against the same-side hip).
 * - elbowBend: extra elbow flexion over the capture controller's elbow gene.
 * - kneeExtend, kneeExtendFrom: the swing knee's target blended by this share toward near straight
 *   (LAND_KNEE) from this phase of the step on, fully by its nominal end (SIMBICON's second swing
 *   state: people land on a knee flexed about 5 degrees).
 * - stanceAnkleShin, stanceAnkleAngle: the share of the stance ankle's foot-flat target (the foot
 *   level on the ground under any shin) replaced by a target relative to the shin, this many
 *   radians of dorsiflexion; the capture controller's balance, speed and push-off terms stay.
 * - swingAnkleShin: the same share for the swing ankle, toward neutral relative to the shin (the
 *   heel strike and push-off terms stay).
 * - trunkServo: the spine's pitch and roll targets per radian of the chest's lean from vertical
 *   (split over the two spine joints), so the chest stays upright while the pelvis rocks.
 */

import { decodeGeneParams, geneParam, geneParamGenes, geneParamValue, type GeneParam } from './gene-params.ts';

export type GaitStyleParamName =
  | 'armSwing'
  | 'elbowBend'
  | 'kneeExtend'
  | 'kneeExtendFrom'
  | 'stanceAnkleShin'
  | 'stanceAnkleAngle'
  | 'swingAnkleShin'
  | 'trunkServo';

export type GaitStyleParam = GeneParam<GaitStyleParamName>;

const p: (name: GaitStyleParamName, lo: number, nominal: number, hi: number, description: string) => GaitStyleParam =
  geneParam;

/** In genome order after the capture-walk genes. Appending is a new layout: never reorder or rename. */
export const GAIT_STYLE_PARAMS: readonly GaitStyleParam[] = [
  p(
    'armSwing',
    0,
    0,
    2,
    "style: shoulder flexion per rad of the other hip's flexion over its own (half the difference)",
  ),
  p('elbowBend', -0.3, 0, 1, 'style: extra elbow bend (rad)'),
  p('kneeExtend', 0, 0, 1, "style: share of the swing knee's target blended toward straight by the step's end"),
  p('kneeExtendFrom', 0.3, 0.6, 0.95, 'style: the step phase the swing knee starts straightening at'),
  p(
    'stanceAnkleShin',
    0,
    0,
    1,
    "style: share of the stance ankle's foot-flat target replaced by one relative to the shin",
  ),
  p('stanceAnkleAngle', -0.3, 0, 0.3, 'style: the stance ankle target relative to the shin (rad, dorsiflexion +)'),
  p('swingAnkleShin', 0, 0, 1, "style: share of the swing ankle's foot-flat target replaced by neutral to the shin"),
  p('trunkServo', 0, 0, 2, "style: spine pitch and roll targets per rad of the chest's lean from vertical"),
];
export type GaitStyleParams = Record<GaitStyleParamName, number>;
export const GAIT_STYLE_PARAM_COUNT = GAIT_STYLE_PARAMS.length;

/** Gene value in [-1, 1] -> parameter value. */
export function gaitStyleParamValue(i: number, x: number): number {
  return geneParamValue(GAIT_STYLE_PARAMS[i], x);
}

/** The style parameters from genome[at .. at + GAIT_STYLE_PARAM_COUNT). */
export function decodeGaitStyle(genome: Float32Array, at: number): GaitStyleParams {
  return decodeGeneParams(GAIT_STYLE_PARAMS, genome, at);
}

/** Normalised gene values of these parameter values (the others 0, their nominal). */
export function gaitStyleGenes(values: Readonly<Partial<GaitStyleParams>>): Float32Array {
  return geneParamGenes(GAIT_STYLE_PARAMS, values, 'gait-style');
}
