/**
 * The recovery genes of the capture controller (core/control/capture.ts), appended after its 25
 * standing and stepping genes and 11 walking genes by the `capture-recover` encoding. Genomes of
 * `capture` and `capture-walk` do not hold them and run exactly as before. Mapped like
 * capture-params.ts: -1, 0 and +1 give lo, nominal and hi exactly.
 *
 * - crossStep: a push toward the stance side, once the capture point lies beyond the stance
 *   foot's outer edge: the swing (inner) leg may land across the stance foot by up to this much
 *   (a crossing step; without it the swing foot stays at least 0.1 m on its own side, and a walker
 *   pushed there falls over its stance foot while the inner foot hangs beside it).
 * - stanceYield: a swing foot still in the air when its step's time is up: the stance knee bends
 *   by up to this much (over the next 0.3 of the step) so the body sinks and the foot lands,
 *   instead of swinging on while the stance leg's straight length holds it off the ground.
 */

import { decodeGeneParams, geneParamValue, type GeneParam } from './gene-params.ts';

export type CaptureRecoverParamName = 'crossStep' | 'stanceYield';

export type CaptureRecoverParam = GeneParam<CaptureRecoverParamName>;

/** In genome order after CAPTURE_WALK_PARAMS. Appending is a new layout: never reorder or rename. */
export const CAPTURE_RECOVER_PARAMS: readonly CaptureRecoverParam[] = [
  {
    name: 'crossStep',
    lo: 0,
    nominal: 0.05,
    hi: 0.3,
    description:
      "m the swing foot may land across the stance foot when the capture point passes the stance foot's outer edge",
  },
  {
    name: 'stanceYield',
    lo: 0,
    nominal: 0.1,
    hi: 1,
    description: 'stance knee bend (rad) while the swing foot is still in the air after its step time',
  },
];
export type CaptureRecoverParams = Record<CaptureRecoverParamName, number>;
export const CAPTURE_RECOVER_PARAM_COUNT = CAPTURE_RECOVER_PARAMS.length;

/** Gene value in [-1, 1] -> parameter value. */
export function captureRecoverParamValue(i: number, x: number): number {
  return geneParamValue(CAPTURE_RECOVER_PARAMS[i], x);
}

/** The recovery parameters from genome[at .. at + CAPTURE_RECOVER_PARAM_COUNT). */
export function decodeCaptureRecover(genome: Float32Array, at: number): CaptureRecoverParams {
  return decodeGeneParams(CAPTURE_RECOVER_PARAMS, genome, at);
}

/** Ramp over which the crossing allowance grows as the capture point passes the stance foot's outer edge (m). */
const CROSS_RAMP = 0.05;
/** The swing foot never lands closer than this to the stance foot side to side without crossing genes (m). */
export const MIN_WIDTH = 0.1;

/**
 * The least distance (m, positive: on the swing leg's own side) the swing foot keeps from the
 * stance foot side to side: MIN_WIDTH, falling to -crossStep as the capture point xiS passes the
 * stance foot's outer edge (stanceS its side coordinate, `side` the swing leg's outward sign,
 * halfWidth the sole's).
 */
export function crossWidth(crossStep: number, side: number, xiS: number, stanceS: number, halfWidth: number): number {
  const beyond = -side * (xiS - stanceS) - halfWidth;
  if (!(beyond > 0)) return MIN_WIDTH;
  const k = beyond >= CROSS_RAMP ? 1 : beyond / CROSS_RAMP;
  return MIN_WIDTH - k * (MIN_WIDTH + crossStep);
}

/** The stance knee's extra bend (rad) at step phase `phase` while the swing foot has not landed. */
export function stanceYieldBend(stanceYield: number, phase: number): number {
  if (!(phase > 1)) return 0;
  const late = (phase - 1) / 0.3;
  return stanceYield * (late >= 1 ? 1 : late);
}
