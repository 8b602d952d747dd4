/** Solver settings shared by several encodings (each entry names its own). */
import type { SolverConfig } from '../schema.ts';

/**
 * Raw torques on the parts: at fewer iterations the joints open further and the angular limits
 * give way under sustained maximal torque (tests/model.test.ts: with 4-6 iterations, or 8-10
 * iterations of 1 PGS iteration, an elbow twists past its tolerance). Raw torques slam hands and
 * feet into the ground as motors do (MOTOR_SOLVER), and the same remedies but the motor damping
 * hold them: on hard episodes 12 iterations at engine defaults give a per-step gap of
 * p99 3.1 cm, worst 8.8 cm; 7 x 2 PGS iterations with 0.1 m prediction 1.4 / 2.6 cm.
 */
export const TORQUE_SOLVER_ITERATIONS = 7;
export const TORQUE_SOLVER: SolverConfig = { pgsIterations: 2, predictionDistance: 0.1, distalArmature: 0.02 };
/**
 * Joint motors are solved with the joints; more iterations barely change their gaps (they come
 * from ground impacts), but they do make the motors track their targets more stiffly: a
 * controller is tuned at its encoding's count.
 */
export const MOTOR_SOLVER_ITERATIONS = 4;
/**
 * Adult-strength motors swing light hands and feet into the ground at several m/s, and the
 * body's weight then lands on a part 1/100 of its mass: at engine defaults a joint opens for a
 * step by 5 cm at the 99th percentile, at any iteration count. Two velocity iterations per solver
 * iteration, contacts solved from 10 cm before they touch, armature on the hands and feet and
 * 1.5x the motor damping (slower swings, softer impacts) hold it to 1.6 cm
 * (tests/joint-integrity.test.ts; docs/physics.md has each option's share).
 */
export const MOTOR_SOLVER: SolverConfig = {
  pgsIterations: 2,
  predictionDistance: 0.1,
  distalArmature: 0.02,
  motorDamping: 0.12,
};
