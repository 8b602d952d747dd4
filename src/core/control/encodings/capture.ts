import { PART_COUNT } from '../../body/model.ts';
import { finite } from '../../validate.ts';
import { CAPTURE_PARAM_COUNT } from '../capture-params.ts';
import { CaptureController } from '../capture.ts';
import type { SolverConfig } from '../schema.ts';
import { defineEncoding } from './encoding.ts';
import { MOTOR_SOLVER, MOTOR_SOLVER_ITERATIONS } from './solvers.ts';

/**
 * The capture controller's solver. At MOTOR_SOLVER's two PGS iterations the joint motors fall
 * far short of their strength under a standing body's sustained load: a stand sags (the head
 * 11-13 cm low), the ankles cannot hold the centre of mass over the feet, and the light feet rock
 * on their edges every few steps, which walks them backward (the balance encoding's hand-set
 * stand slid 3.6 cm/s and fell at 15 s). Eight PGS iterations hold the posture (head within 1 cm);
 * armature of 0.3 kg m^2 on the hands and feet stops the rocking: the nominal capture genome's
 * feet moved 2 cm in 120 s, against 17 cm in 60 s at 0.1 and 15 cm in 30 s at 0.02
 * (docs/walking.md, "Foot creep").
 */
const CAPTURE_SOLVER: SolverConfig = { ...MOTOR_SOLVER, pgsIterations: 8, distalArmature: 0.3 };

/** The capture encoding's initial genomes lie within this of the nominal (all-zero) controller. */
const CAPTURE_INIT = 0.25;
/** Its genome: one gene; the parameters beyond a whole number per part are the gene's header. */
const CAPTURE_PART_SIZE = Math.floor(CAPTURE_PARAM_COUNT / PART_COUNT);
const CAPTURE_HEADER = CAPTURE_PARAM_COUNT - CAPTURE_PART_SIZE * PART_COUNT;

/**
 * Capture-point standing and stepping (core/control/capture.ts): one gene of CAPTURE_PARAM_COUNT
 * normalised parameters (capture-params.ts). The all-zero genome is the hand-set controller, which
 * stands and recovers by construction; random genomes are drawn around it.
 */
export const capture = defineEncoding(
  'capture',
  {
    /** Metres from the final flag within which it stands; absent or 0: it walks on while targetSpeed > 0. */
    standRadius: finite().min(0).max(1000).optional(),
    /** The walking speed (m/s) it steps toward the flag at; absent or 0: it stands and steps only to recover. */
    targetSpeed: finite().min(0).max(3).optional(),
  },
  {
    description:
      'capture-point controller: ankle and hip strategy standing, recovery and walking steps placed from the capture point (closed loop)',
    headerSize: CAPTURE_HEADER,
    partSize: CAPTURE_PART_SIZE,
    usesForces: false,
    usesMotors: true,
    randomGene(rng, genome, gene) {
      for (let i = 0; i < CAPTURE_PARAM_COUNT; i++)
        genome[gene * CAPTURE_PARAM_COUNT + i] = rng.range(-CAPTURE_INIT, CAPTURE_INIT);
    },
    randomPart(rng, genome, gene, part) {
      const at = gene * CAPTURE_PARAM_COUNT + CAPTURE_HEADER + part * CAPTURE_PART_SIZE;
      for (let i = 0; i < CAPTURE_PART_SIZE; i++) genome[at + i] = rng.range(-CAPTURE_INIT, CAPTURE_INIT);
    },
    solverIterations: MOTOR_SOLVER_ITERATIONS,
    solver: CAPTURE_SOLVER,
    ga: { elitism: 4, mutation: { kind: 'gaussian', rate: 1, sigma: 0.08 } },
    steerable: true,
    genes: () => 1,
    controller: (genome, task) => new CaptureController(genome, task),
  },
);
