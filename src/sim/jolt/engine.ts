/**
 * The Jolt family behind the engine contract (sim/engine.ts): the vendored single-thread WASM
 * SIMD, cross-platform-deterministic build (vendor/jolt/, made by scripts/jolt/build.sh) and
 * the ragdoll built in it (ragdoll.ts). Not registered in ENGINE_BUILDS yet: it has no golden
 * vectors, no browser cross-checks and only flat ground, and it must first earn its place by
 * measurement (issue 20's keep-or-drop rule; bench/jolt-lab.ts, docs/physics.md "Jolt").
 */
import type { TaskConfig } from '../../core/task.ts';
import type { Engine } from '../engine.ts';
import { buildJoltRagdoll, loadJolt, type JoltSolver } from './ragdoll.ts';

/** What an engine id would name: the vendored build is no npm package. */
export const JOLT_PACKAGE = 'jolt-physics-simd-det';
/** JoltPhysics.js and Jolt versions and the compiler that made the build (vendor/jolt/build.json). */
export const JOLT_VERSION = '1.0.1+jolt-5.5.0+emcc-3.1.6';

/**
 * Jolt's iterations for a task: as many velocity steps as Rapier's solver iterations times its
 * internal PGS iterations (both are velocity-level passes), and Jolt's default 2 position steps.
 * Provisional: joint integrity at these settings is checked only by tests/jolt-ragdoll.test.ts.
 */
export function joltSolverFor(task: TaskConfig): JoltSolver {
  return { velocitySteps: task.solverIterations * (task.solver?.pgsIterations ?? 1), positionSteps: 2 };
}

/** Loads and initialises the build: the contract's Engine. */
export async function loadJoltEngine(): Promise<Engine> {
  const J = await loadJolt();
  return { family: 'jolt', version: JOLT_VERSION, buildRagdoll: (task) => buildJoltRagdoll(J, task, joltSolverFor(task)) };
}
