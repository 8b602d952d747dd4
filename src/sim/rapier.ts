/**
 * The physics engine: Rapier built with enhanced determinism, WASM inlined (the "compat" build),
 * so the same module loads in Node, in browsers and in workers without fetching a .wasm file.
 * `initPhysics()` is idempotent; call it once per thread before building a world.
 */
import RAPIER from '@dimforge/rapier3d-deterministic-compat';

export { RAPIER };
export const ENGINE_PACKAGE = '@dimforge/rapier3d-deterministic-compat';

let ready: Promise<typeof RAPIER> | null = null;

export function initPhysics(): Promise<typeof RAPIER> {
  if (!ready) {
    ready = RAPIER.init().then(() => RAPIER);
  }
  return ready;
}

/** "name@version" of the engine build: part of what a fitness is a function of. */
export function engineId(): string {
  return `${ENGINE_PACKAGE}@${RAPIER.version()}`;
}
