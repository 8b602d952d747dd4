/**
 * The Jolt family behind the engine contract (sim/engine.ts): the vendored single-thread WASM
 * SIMD, cross-platform-deterministic build (vendor/jolt/, made by scripts/jolt/build.sh) and
 * the ragdoll built in it (ragdoll.ts), registered in ENGINE_BUILDS (sim/engines.ts) as an opt-in
 * build; docs/physics.md "Jolt" has its measurements.
 */
import type { TaskConfig } from '../../core/task.ts';
import type { Engine } from '../engine.ts';
import { buildJoltRagdoll, loadJolt, type JoltSolver } from './ragdoll.ts';

import { JOLT_VERSION } from './package.ts';
export { JOLT_PACKAGE, JOLT_VERSION } from './package.ts';

/**
 * Jolt's iterations for a task. Provisional, one setting for every task: 20 velocity and 4
 * position steps, the cheapest tried whose joint gaps on the motor task are within the project's
 * 2 cm p99 (bench/jolt-lab.ts: p99 1.62 cm against Rapier's 1.44; Jolt's defaults, 10 / 2, give
 * 3.24 cm; 4 / 1, Rapier's iteration count, 5.97 cm). Per-encoding settings come with the
 * family's joint-integrity tests.
 */
export function joltSolverFor(_task: TaskConfig): JoltSolver {
  return { velocitySteps: 20, positionSteps: 4 };
}

/** Loads and initialises the build: the contract's Engine. */
export async function loadJoltEngine(): Promise<Engine> {
  const J = await loadJolt();
  return { family: 'jolt', version: JOLT_VERSION, buildRagdoll: (task) => buildJoltRagdoll(J, task, joltSolverFor(task)) };
}
