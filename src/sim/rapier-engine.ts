/**
 * The Rapier family behind the engine contract (sim/engine.ts): each build is a module of the same
 * API, and its Engine builds the ragdoll with that module (world.ts), held by the Engine itself.
 * Two builds loaded in one thread are two Engines that never share state.
 */
import type { Engine } from './engine.ts';
import { buildWorld, type Rapier } from './world.ts';

export type { Rapier };

/** A Rapier build's Engine: the contract, and the module (for tests and benches that reach past it). */
export interface RapierEngine extends Engine {
  readonly family: 'rapier';
  readonly module: Rapier;
}

/** The Engine of an initialised Rapier module published as npm package `pkg`. */
export function rapierEngine(pkg: string, R: Rapier): RapierEngine {
  const version = R.version();
  return {
    family: 'rapier',
    version,
    id: `${pkg}@${version}`,
    module: R,
    buildRagdoll: (task) => buildWorld(R, task),
  };
}

/** The Rapier module of an engine of the Rapier family; throws naming the family otherwise. */
export function rapierModule(engine: Engine): Rapier {
  if (engine.family !== 'rapier' || !('module' in engine))
    throw new Error(`engine ${engine.id} is of the ${engine.family} family, not rapier`);
  return (engine as RapierEngine).module;
}
