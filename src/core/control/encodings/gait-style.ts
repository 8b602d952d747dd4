import { PART_COUNT } from '../../body/model.ts';
import type { Rng } from '../../util/rng.ts';
import type { ControlTask } from '../controller.ts';
import type { CaptureSettings } from '../capture.ts';
import { CAPTURE_NATURAL_LENGTH, CAPTURE_WALK_LENGTH, GaitStyleController } from '../gait-style.ts';
import { captureWalk } from './capture.ts';
import { defineEncoding } from './encoding.ts';

/** Where the style genes' random values are drawn (uniform, then mapped by gait-style-params.ts). */
const STYLE_INIT = 0.25;
const PART_SIZE = Math.floor(CAPTURE_NATURAL_LENGTH / PART_COUNT);
const HEADER = CAPTURE_NATURAL_LENGTH - PART_SIZE * PART_COUNT;

/** One random gene: capture-walk's random gene (drawn by its own entry), then the style genes. */
function draw(rng: Rng): Float32Array {
  const g = new Float32Array(CAPTURE_NATURAL_LENGTH);
  captureWalk.randomGene(rng, g, 0);
  for (let i = CAPTURE_WALK_LENGTH; i < CAPTURE_NATURAL_LENGTH; i++) g[i] = rng.range(-STYLE_INIT, STYLE_INIT);
  return g;
}

/**
 * The capture-walk controller with a gait-style layer over it (core/control/gait-style.ts): its
 * 36 genes, then the style genes (gait-style-params.ts: arm swing against the hips, elbow bend,
 * swing knee extension before touchdown, ankles relative to the shin, the trunk upright). Same
 * settings, solver and GA defaults as capture-walk; all-zero style genes are capture-walk's
 * controller to the bit. capture-walk's files are not this layout and keep their behaviour.
 */
export const captureNatural = defineEncoding(
  'capture-natural',
  { standRadius: captureWalk.schema.shape.standRadius, targetSpeed: captureWalk.schema.shape.targetSpeed },
  {
    description:
      'capture-walk with a gait-style layer: arm swing against the legs, elbow bend, swing knee straightening before touchdown, ankles relative to the shin, trunk upright (closed loop)',
    headerSize: HEADER,
    partSize: PART_SIZE,
    usesForces: false,
    usesMotors: true,
    randomGene(rng: Rng, genome: Float32Array, gene: number) {
      genome.set(draw(rng), gene * CAPTURE_NATURAL_LENGTH);
    },
    randomPart(rng: Rng, genome: Float32Array, gene: number, part: number) {
      const fresh = draw(rng),
        at = HEADER + part * PART_SIZE;
      for (let i = at; i < at + PART_SIZE; i++) genome[gene * CAPTURE_NATURAL_LENGTH + i] = fresh[i];
    },
    solverIterations: captureWalk.solverIterations,
    solver: captureWalk.solver,
    ga: captureWalk.ga,
    steerable: true,
    genes: () => 1,
    controller: (genome: Float32Array, task: ControlTask<CaptureSettings>) => new GaitStyleController(genome, task),
  },
);
