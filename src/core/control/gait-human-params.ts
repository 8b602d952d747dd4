/**
 * The second gait-style genes (core/control/gait-style.ts), appended after capture-natural's 44
 * genes by the `capture-human` encoding. The capture-natural walkers missed two human figures
 * for want of a feature: they had no push-off dip (the ankle dorsiflexed 11-13 degrees at toe-off,
 * people plantarflex to about -15) and their swing knee peaked at 44-49 degrees (people 60-65).
 * Mapped like capture-params.ts: -1, 0
 * and +1 give lo, nominal and hi exactly; every blend and gain is 0 at its nominal, so an all-zero
 * block changes no target and capture-natural's controller runs exactly as it does alone.
 *
 * - toeOff, toeOffAngle, toeOffPre, toeOffRelease: the trailing ankle's target blended toward
 *   toeOffAngle relative to the shin (plantarflexion -) from the other foot's touchdown (its step's
 *   start) on: while the foot is still down by a share rising from 0 to toeOffPre over the step's
 *   first 0.3, and from its lift-off by the share toeOff, falling to 0 over the next toeOffRelease
 *   of the step (people: about +10 degrees as the other heel strikes, -15 just after toe-off a
 *   tenth of a cycle later, about 0 by mid swing). Plantarflexed while still down, the toe keeps
 *   the foot on the ground longer (double support), hence the two shares.
 * - swingFlex, swingFlexAt: extra swing knee bend, rising from 0 at the step's start to swingFlex
 *   at phase swingFlexAt and back to 0 over the next 0.35 of the step (people: the swing knee's
 *   60-65 degree peak about a third of the way through the swing).
 */

import { decodeGeneParams, geneParam, geneParamGenes, geneParamValue, type GeneParam } from './gene-params.ts';

export type GaitHumanParamName = 'toeOff' | 'toeOffAngle' | 'toeOffPre' | 'toeOffRelease' | 'swingFlex' | 'swingFlexAt';

export type GaitHumanParam = GeneParam<GaitHumanParamName>;

const p: (name: GaitHumanParamName, lo: number, nominal: number, hi: number, description: string) => GaitHumanParam =
  geneParam;

/** In genome order after the capture-natural genes. Appending is a new layout: never reorder or rename. */
export const GAIT_HUMAN_PARAMS: readonly GaitHumanParam[] = [
  p('toeOff', 0, 0, 1, "human: share of the swing ankle's target blended toward toeOffAngle at lift-off"),
  p('toeOffAngle', -0.6, -0.25, 0.2, 'human: the push-off ankle angle relative to the shin (rad, dorsiflexion +)'),
  p('toeOffPre', 0, 0, 1, "human: share of the trailing ankle's target blended toward toeOffAngle while still down"),
  p(
    'toeOffRelease',
    0.05,
    0.25,
    0.7,
    "human: the step phase span after lift-off over which toeOff's blend is released",
  ),
  p('swingFlex', -0.3, 0, 1, 'human: extra swing knee bend peaking at swingFlexAt (rad)'),
  p('swingFlexAt', 0.1, 0.35, 0.65, 'human: the step phase of the extra swing knee bend peak'),
];
export type GaitHumanParams = Record<GaitHumanParamName, number>;
export const GAIT_HUMAN_PARAM_COUNT = GAIT_HUMAN_PARAMS.length;

/** Gene value in [-1, 1] -> parameter value. */
export function gaitHumanParamValue(i: number, x: number): number {
  return geneParamValue(GAIT_HUMAN_PARAMS[i], x);
}

/** The parameters from genome[at .. at + GAIT_HUMAN_PARAM_COUNT). */
export function decodeGaitHuman(genome: Float32Array, at: number): GaitHumanParams {
  return decodeGeneParams(GAIT_HUMAN_PARAMS, genome, at);
}

/** Normalised gene values of these parameter values (the others 0, their nominal). */
export function gaitHumanGenes(values: Readonly<Partial<GaitHumanParams>>): Float32Array {
  return geneParamGenes(GAIT_HUMAN_PARAMS, values, 'gait-human');
}
