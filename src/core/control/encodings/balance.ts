import { z } from 'zod';
import { PART_COUNT } from '../../body/model.ts';
import { finite } from '../../validate.ts';
import { BALANCE_PARAM_COUNT, BalanceController } from '../balance.ts';
import { defineEncoding } from './encoding.ts';
import { MOTOR_SOLVER, MOTOR_SOLVER_ITERATIONS } from './solvers.ts';

/** The balance encoding's initial genomes lie within this of the nominal (all-zero) controller. */
const BALANCE_INIT = 0.25;

/**
 * SIMBICON-style balance controller (core/control/balance.ts): one gene of BALANCE_PARAM_COUNT
 * normalised parameters, read as PART_COUNT pairs so partial mutation re-draws one pair. The
 * all-zero genome is the hand-set controller; random genomes are drawn around it.
 */
export const balance = defineEncoding(
  'balance',
  {
    /**
     * Metres from the target within which the controller stops stepping and stands in double
     * support (core/control/balance.ts), from the start or from the first touchdown there. Absent
     * or 0: it never stands (files made before it existed replay unchanged).
     */
    standRadius: finite().min(0).max(1000).optional(),
    /**
     * The walking speed (m/s) the controller regulates toward (core/control/balance.ts), slowing
     * near the target so it arrives with its feet under it. Absent: no speed regulation (files
     * made before it existed replay unchanged).
     */
    targetSpeed: finite().min(0).max(3).optional(),
    /** Push recovery (core/control/balance.ts Recovery). Absent: none (older files replay unchanged). */
    recovery: z
      .object({
        frame: finite().min(0).max(1).optional(),
        aim: finite().min(0).max(1).optional(),
        quickStep: finite().min(0).max(2).optional(),
        rollAssist: finite().min(0).max(2).optional(),
        holdStep: finite().min(0).max(2).optional(),
        smooth: finite().min(0).max(5).optional(),
      })
      .strict()
      .optional(),
  },
  {
    description:
      'SIMBICON-style walking controller: state machine, world-frame torso and swing hip, foot-placement feedback (closed loop)',
    headerSize: 0,
    partSize: BALANCE_PARAM_COUNT / PART_COUNT,
    usesForces: false,
    usesMotors: true,
    randomGene(rng, genome, gene) {
      for (let i = 0; i < BALANCE_PARAM_COUNT; i++)
        genome[gene * BALANCE_PARAM_COUNT + i] = rng.range(-BALANCE_INIT, BALANCE_INIT);
    },
    randomPart(rng, genome, gene, part) {
      const n = BALANCE_PARAM_COUNT / PART_COUNT;
      for (let i = 0; i < n; i++)
        genome[gene * BALANCE_PARAM_COUNT + part * n + i] = rng.range(-BALANCE_INIT, BALANCE_INIT);
    },
    solverIterations: MOTOR_SOLVER_ITERATIONS,
    solver: MOTOR_SOLVER,
    // The genome is one gene of a few dozen parameters: every child is perturbed a little
    // (gaussian, rate 1) rather than a gene re-drawn now and then (crossover, which cuts between
    // genes, cannot mix a one-gene genome).
    ga: { elitism: 4, mutation: { kind: 'gaussian', rate: 1, sigma: 0.08 } },
    steerable: true,
    genes: () => 1,
    controller: (genome, task) => new BalanceController(genome, task),
  },
);
