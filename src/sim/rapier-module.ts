/**
 * The active Rapier build's module, set by initPhysics (rapier.ts) when it selects a build. The
 * world builder reads it from here rather than from the build registry, which imports the world
 * builder (so neither imports the other). Read it at call time, not at import.
 */
import type RAPIER_T from '@dimforge/rapier3d-deterministic-compat';

export let RAPIER: typeof RAPIER_T = undefined as unknown as typeof RAPIER_T;

export function setRapierModule(m: typeof RAPIER_T): void {
  RAPIER = m;
}
