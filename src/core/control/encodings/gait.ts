import { PART_COUNT } from '../../body/model.ts';
import type { Rng } from '../../util/rng.ts';
import { gaitConfig, GAIT_PART_SIZE, GaitController } from '../gait.ts';
import { GaitSchema } from '../schema.ts';
import { defineEncoding } from './encoding.ts';

/** The gait encoding's reflex gains were tuned at 12; at 4 the ankle reflex loses most of its effect. */
const GAIT_SOLVER_ITERATIONS = 12;

/** Keyframes start near the standing pose (a fraction of each joint's range): a random pose at
 * full range throws the ragdoll over before the reflexes can matter, and mutation still reaches
 * the whole range by recombining and re-drawing. */
const GAIT_INIT = 0.3;

function fillGaitPart(rng: Rng, genome: Float32Array, at: number): void {
  genome[at] = rng.range(-GAIT_INIT, GAIT_INIT);
  genome[at + 1] = rng.range(-GAIT_INIT, GAIT_INIT);
  genome[at + 2] = rng.range(-GAIT_INIT, GAIT_INIT);
  genome[at + 3] = rng.range(-1, 1);
}

/**
 * Closed-loop gait (core/control/gait.ts): per gene, a keyframe of joint targets (as 'motor') and a
 * reflex factor per part, for one half of a mirrored cycle; balance reflexes from the pelvis's
 * lean are added to the targets once per control step (feedbackSteps).
 * Gene: per part [tx, ty, tz, reflex]; the pelvis's tx is the lean the reflexes hold.
 */
export const gait = defineEncoding(
  'gait',
  {
    /** The controller's reflexes (core/control/gait.ts); absent means DEFAULT_GAIT (open loop, 4 keyframes). */
    gait: GaitSchema.optional(),
  },
  {
    description: 'mirrored keyframe cycle of joint motor targets with evolved balance reflexes (closed loop)',
    headerSize: 0,
    partSize: GAIT_PART_SIZE,
    usesForces: false,
    usesMotors: true,
    solverIterations: GAIT_SOLVER_ITERATIONS,
    randomGene(rng, genome, gene) {
      for (let i = 0; i < PART_COUNT; i++) fillGaitPart(rng, genome, (gene * PART_COUNT + i) * GAIT_PART_SIZE);
    },
    randomPart(rng, genome, gene, part) {
      fillGaitPart(rng, genome, (gene * PART_COUNT + part) * GAIT_PART_SIZE);
    },
    // One half of the cycle; the other half replays it mirrored.
    genes: (task) => gaitConfig(task).genes,
    controller: (genome, task) => new GaitController(genome, task),
  },
);
