/**
 * The Jolt family behind the engine contract (sim/engine.ts): the vendored single-thread WASM
 * SIMD, cross-platform-deterministic build (vendor/jolt/, made by scripts/jolt/build.sh) and
 * the ragdoll built in it (ragdoll.ts), registered in ENGINE_BUILDS (sim/engines.ts) as an opt-in
 * build; docs/physics.md "Jolt" has its measurements.
 */
import type { EncodingName } from '../../core/control/encodings.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { Engine, RagdollSim } from '../engine.ts';
import { hashString } from '../../core/util/hash.ts';
import { buildJoltRagdoll, loadJolt, type JoltModule, type JoltSolver } from './ragdoll.ts';

import { JOLT_VERSION } from './package.ts';
export { JOLT_PACKAGE, JOLT_VERSION } from './package.ts';

/**
 * Jolt's steps per encoding: the cheapest setting of a grid (bench/jolt-solver.ts; the table is
 * in docs/physics.md "Jolt: settings per encoding") that holds the joints on the encoding's hard
 * episodes (tests/joint-integrity.test.ts: per-step worst anchor gap p99 <= 2 cm, worst <= 12 cm)
 * with margin (within 0.8 of both bounds), also on ten genome seeds the tests do not run.
 * Iterations alone hold the walking setup only from 30 / 6 (p99 1.88 cm, no margin); two half
 * steps of 8 / 2 hold it at 1.08 cm for less CPU. The torque encodings need three or four steps
 * a physics step (with fewer, their gaps exceed 2 cm), and even then the hinges twist off their
 * axis under sustained maximal torque more than Rapier's (tests/model.test.ts's Jolt bounds).
 * A Record over the encodings' names, so a new encoding does not typecheck until it has its
 * Jolt setting.
 */
export const JOLT_SOLVERS: Readonly<Record<EncodingName, JoltSteps>> = {
  motor: { velocitySteps: 8, positionSteps: 2, substeps: 2 },
  balance: { velocitySteps: 8, positionSteps: 2, substeps: 2 },
  gait: { velocitySteps: 12, positionSteps: 3, substeps: 1 },
  torque: { velocitySteps: 10, positionSteps: 2, substeps: 3 },
  'force-torque': { velocitySteps: 8, positionSteps: 2, substeps: 4 },
};

/**
 * Jolt's solver iterations, and how many Jolt steps of 1 / (stepHz * substeps) make one physics
 * step: a joint chain converges faster in two half steps than in twice the iterations.
 */
export interface JoltSteps extends JoltSolver { substeps: number }

/**
 * Measurement only (bench/jolt-solver.ts): while `run` runs (synchronously), Jolt ragdolls are
 * built with `solver` instead of the encoding's. Restored before it returns or throws, so no
 * evaluation outside `run` sees it, and nothing a run file or task names can reach it.
 */
let measuring: JoltSteps | null = null;
export function withJoltSolver<T>(solver: JoltSteps, run: () => T): T {
  if (measuring) throw new Error('sim/jolt: withJoltSolver does not nest');
  measuring = solver;
  try {
    return run();
  } finally {
    measuring = null;
  }
}

/**
 * Jolt's iterations for a task: its encoding's (JOLT_SOLVERS). The task's Rapier solver
 * settings (`task.solverIterations`, the PGS iterations and prediction distance in
 * `task.solver`) do not apply to Jolt and are ignored; of `task.solver` Jolt honours what
 * describes the ragdoll rather than the solver (selfContacts, distalArmature, motorDamping:
 * ragdoll.ts).
 */
export function joltSolverFor(task: TaskConfig): JoltSteps {
  const s = JOLT_SOLVERS[task.encoding.name];
  if (!s) throw new Error(`sim/jolt: no Jolt solver setting for encoding "${task.encoding.name}" (src/sim/jolt/engine.ts JOLT_SOLVERS)`);
  return s;
}

/**
 * The ragdoll of a task at a setting. With substeps > 1 the ragdoll is built for a rate of
 * stepHz * substeps (its step length is all ragdoll.ts takes from stepHz) and one physics step
 * runs that many of its steps; impulses applied before a physics step act once, as in one
 * step, and a part touches the ground when it did in any of them (as in one step, where the
 * contact listener reports every contact of the step).
 */
export function buildJoltSteps(J: JoltModule, task: TaskConfig, s: JoltSteps): RagdollSim {
  if (!(Number.isInteger(s.substeps) && s.substeps >= 1)) throw new Error(`sim/jolt: substeps must be a whole number >= 1, got ${s.substeps}`);
  const solver = { velocitySteps: s.velocitySteps, positionSteps: s.positionSteps };
  if (s.substeps === 1) return buildJoltRagdoll(J, task, solver);
  const rd = buildJoltRagdoll(J, { ...task, stepHz: task.stepHz * s.substeps }, solver);
  const touched = new Uint8Array(rd.bodies.length);
  return {
    bodies: rd.bodies,
    motorGains: rd.motorGains,
    groundModel: rd.groundModel,
    setMotorTargets: (target) => rd.setMotorTargets(target),
    touchesGround: (part) => touched[part] === 1,
    step(): void {
      touched.fill(0);
      for (let k = 0; k < s.substeps; k++) {
        rd.step();
        for (let i = 0; i < touched.length; i++) if (rd.touchesGround(i)) touched[i] = 1;
      }
    },
    free: () => rd.free(),
  };
}

/**
 * The engine version a run file names: the build's, plus a digest of JOLT_SOLVERS. A task
 * records Rapier's solver settings, but Jolt's come from this table, so a change to it is a
 * change of engine: runs made before it are refused by name ("not installed") rather than
 * replayed on other physics.
 */
export const JOLT_ENGINE_VERSION = `${JOLT_VERSION}+steps-${hashString(JSON.stringify(JOLT_SOLVERS)).slice(0, 8)}`;

/** Loads and initialises the build: the contract's Engine. */
export async function loadJoltEngine(): Promise<Engine> {
  const J = await loadJolt();
  return { family: 'jolt', version: JOLT_ENGINE_VERSION, buildRagdoll: (task) => buildJoltSteps(J, task, measuring ?? joltSolverFor(task)) };
}
