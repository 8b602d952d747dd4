import { PART_COUNT } from '../../body/model.ts';
import type { Rng } from '../../util/rng.ts';
import type { ControlTask } from '../controller.ts';
import type { CaptureSettings } from '../capture.ts';
import {
  CAPTURE_HUMAN_LENGTH,
  CAPTURE_NATURAL_LENGTH,
  CAPTURE_WALK_LENGTH,
  GaitStyleController,
} from '../gait-style.ts';
import { CAPTURE_SETTINGS, captureWalk } from './capture.ts';
import { defineEncoding } from './encoding.ts';

/** Where the style genes' random values are drawn (uniform, then mapped by gait-style-params.ts). */
const STYLE_INIT = 0.25;

/** One random gene of `length` floats: capture-walk's random gene (drawn by its own entry), then the style genes. */
function draw(rng: Rng, length = CAPTURE_NATURAL_LENGTH): Float32Array {
  const g = new Float32Array(length);
  captureWalk.randomGene(rng, g, 0);
  for (let i = CAPTURE_WALK_LENGTH; i < length; i++) g[i] = rng.range(-STYLE_INIT, STYLE_INIT);
  return g;
}

/**
 * The entry fields a gait-style layout of `length` floats has (one gene; its header, then the
 * per-part values): the capture-walk entry's solver and GA defaults, the same controller.
 */
function styleLayout(length: number) {
  const partSize = Math.floor(length / PART_COUNT),
    header = length - partSize * PART_COUNT;
  return {
    headerSize: header,
    partSize,
    usesForces: false,
    usesMotors: true,
    randomGene(rng: Rng, genome: Float32Array, gene: number) {
      genome.set(draw(rng, length), gene * length);
    },
    randomPart(rng: Rng, genome: Float32Array, gene: number, part: number) {
      const fresh = draw(rng, length),
        at = header + part * partSize;
      for (let i = at; i < at + partSize; i++) genome[gene * length + i] = fresh[i];
    },
    solverIterations: captureWalk.solverIterations,
    solver: captureWalk.solver,
    ga: captureWalk.ga,
    steerable: true,
    genes: () => 1,
    controller: (genome: Float32Array, task: ControlTask<CaptureSettings>) => new GaitStyleController(genome, task),
  };
}

/**
 * The capture-walk controller with a gait-style layer over it (core/control/gait-style.ts): its
 * 36 genes, then the style genes (gait-style-params.ts: arm swing against the hips, elbow bend,
 * swing knee extension before touchdown, ankles relative to the shin, the trunk upright). Same
 * settings, solver and GA defaults as capture-walk; all-zero style genes are capture-walk's
 * controller to the bit. capture-walk's files are not this layout and keep their behaviour.
 */
export const captureNatural = defineEncoding('capture-natural', CAPTURE_SETTINGS, {
  description:
    'capture-walk with a gait-style layer: arm swing against the legs, elbow bend, swing knee straightening before touchdown, ankles relative to the shin, trunk upright (closed loop)',
  ...styleLayout(CAPTURE_NATURAL_LENGTH),
});

/**
 * capture-natural with a second gait-style block (gait-human-params.ts): a push-off that
 * plantarflexes the trailing ankle relative to the shin through toe-off and an extra swing knee
 * bend shaped over the swing. The same controller (GaitStyleController over CaptureController),
 * settings, solver and GA defaults; its 44 first genes are capture-natural's layout, and an
 * all-zero second block is capture-natural's controller to the bit.
 */
export const captureHuman = defineEncoding('capture-human', CAPTURE_SETTINGS, {
  description:
    'capture-natural with a push-off relative to the shin through toe-off and a swing knee bend shaped over the swing (closed loop)',
  ...styleLayout(CAPTURE_HUMAN_LENGTH),
});
