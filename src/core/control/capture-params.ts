/**
 * The capture controller's genes (core/control/capture.ts): one gene of normalised parameters,
 * each mapped piecewise linearly so that -1, 0 and +1 give lo, nominal and hi exactly. The
 * all-zero genome is the hand-set controller, which stands and steps by construction; evolution
 * tunes around it. Angles in radians, lengths in metres, times in seconds.
 */

import { decodeGeneParams, geneParam, geneParamGenes, geneParamValue, type GeneParam } from './gene-params.ts';

export type CaptureParamName =
  | 'comAhead'
  | 'ankleKp'
  | 'ankleKd'
  | 'ankleSideKp'
  | 'ankleSideKd'
  | 'ankleKi'
  | 'hipStrategy'
  | 'torsoLean'
  | 'torsoGain'
  | 'standKnee'
  | 'stepMargin'
  | 'swingTime'
  | 'liftHeight'
  | 'stepGainFwd'
  | 'stepGainSide'
  | 'stepMax'
  | 'stepWidth'
  | 'stanceKnee'
  | 'stanceAnkleKp'
  | 'walkPlaceShare'
  | 'walkLean'
  | 'walkSwingTime'
  | 'armOut'
  | 'elbow'
  | 'stepMarginSide';

export type CaptureParam = GeneParam<CaptureParamName>;

const p: (name: CaptureParamName, lo: number, nominal: number, hi: number, description: string) => CaptureParam =
  geneParam;

/** The parameters, in genome order. Appending is a new layout: never reorder or rename. */
export const CAPTURE_PARAMS: readonly CaptureParam[] = [
  p('comAhead', 0, 0.05, 0.12, 'standing: where the centre of mass is held, metres ahead of the ankles'),
  p(
    'ankleKp',
    2,
    9,
    25,
    "standing: the ankles' forward stiffness on the centre of mass, as omega^2 of the held pendulum (1/s^2)",
  ),
  p('ankleKd', 0, 6, 12, "standing: the ankles' forward damping of the centre of mass, as 2 zeta omega (1/s)"),
  p('ankleSideKp', 2, 9, 25, 'standing: the same, sideways (1/s^2)'),
  p('ankleSideKd', 0, 6, 12, 'standing: the same, sideways (1/s)'),
  p('ankleKi', 0, 1, 8, "standing: integral of the centre of mass's offset (1/s): what the motors' sag leaves"),
  p('hipStrategy', 0, 0.5, 3, 'standing: pelvis forward lean per metre of forward capture point error (rad/m)'),
  p('torsoLean', -0.2, 0.02, 0.3, 'pelvis forward lean held through the stance hips (world)'),
  p(
    'torsoGain',
    0,
    3,
    6,
    "stance-hip stiffness on the pelvis's lean, roll and heading error (multiples of the motor's)",
  ),
  p('standKnee', 0, 0.05, 0.4, 'standing: knee bend'),
  p('stepMargin', 0, 0.02, 0.1, 'metres the capture point may lie beyond the feet before a step'),
  p('swingTime', 0.2, 0.35, 0.6, 'seconds of a recovery step'),
  p('liftHeight', 0.02, 0.07, 0.2, "swing ankle's lift at mid-step (m)"),
  p('stepGainFwd', 0.6, 1.1, 1.8, 'forward step per unit of the inverted-pendulum step (Coros 2010 sagittal gain)'),
  p('stepGainSide', 0.4, 1, 2, 'sideways step per unit of the inverted-pendulum step (coronal gain)'),
  p('stepMax', 0.2, 0.4, 0.6, 'longest step from the centre of mass per axis (m)'),
  p('stepWidth', 0.1, 0.18, 0.3, 'nominal distance between the ankles side to side (m)'),
  p('stanceKnee', 0, 0.08, 0.4, 'stepping: stance knee bend'),
  p(
    'stanceAnkleKp',
    0,
    0.5,
    2,
    "stepping: stance ankle toe-down on the centre of mass's offset ahead of it (multiples of gravity's)",
  ),
  p('walkPlaceShare', 0, 0.15, 0.5, 'walking: the step shortened by this many seconds of the wanted speed (Coros)'),
  p('walkLean', 0, 0.08, 0.3, 'walking: extra pelvis forward lean per m/s of wanted speed'),
  p('walkSwingTime', 0.25, 0.4, 0.6, 'seconds of a walking step'),
  p('armOut', 0, 0.15, 0.6, 'shoulder abduction'),
  p('elbow', 0, 0.3, 1.5, 'elbow bend'),
  p(
    'stepMarginSide',
    -0.1,
    -0.03,
    0.1,
    "metres the capture point may lie beyond the feet's outer edges sideways before a step (negative: inside them, stepping before the body's weight is over one foot)",
  ),
];
export type CaptureParams = Record<CaptureParamName, number>;
export const CAPTURE_PARAM_COUNT = CAPTURE_PARAMS.length;

if (new Set(CAPTURE_PARAMS.map((q) => q.name)).size !== CAPTURE_PARAMS.length)
  throw new Error('CAPTURE_PARAMS lists a parameter twice');

/** Gene value in [-1, 1] -> parameter value: 0 the nominal, -1 lo, +1 hi. */
export function captureParamValue(i: number, x: number): number {
  return geneParamValue(CAPTURE_PARAMS[i], x);
}

export function decodeCapture(genome: Float32Array): CaptureParams {
  return decodeGeneParams(CAPTURE_PARAMS, genome, 0);
}

/** The genome whose parameters take these values, the others their nominal (to float32 precision). */
export function captureGenome(values: Readonly<Partial<CaptureParams>>): Float32Array {
  return geneParamGenes(CAPTURE_PARAMS, values, 'capture');
}
