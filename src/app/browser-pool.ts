/**
 * The simulation pool of the page: SimPool with Web Workers. Each worker is an ES module worker
 * (it imports Rapier with its WASM inlined); Vite bundles it from the `new URL(...)` below.
 */
import { SimPool, type WorkerHandle } from '../workers/pool.ts';

export function spawnBrowserWorker(): WorkerHandle {
  const worker = new Worker(new URL('../workers/sim-worker.browser.ts', import.meta.url), { type: 'module', name: 'ragdoll-sim' });
  let crashed: ((err: Error) => void) | null = null;
  let terminated = false;
  const report = (err: Error) => {
    if (terminated || !crashed) return;
    const cb = crashed;
    crashed = null; // once
    cb(err);
  };
  worker.addEventListener('error', (e) => {
    // Handled here (the pool replaces the worker and retries): keep it off the console as an uncaught error.
    e.preventDefault();
    report(new Error(`simulation worker failed: ${e.message || 'error while loading or running the worker'}`));
  });
  worker.addEventListener('messageerror', () => report(new Error('simulation worker sent a message that could not be read')));
  return {
    endpoint: worker,
    terminate() { terminated = true; worker.terminate(); },
    onCrash(cb) { crashed = cb; },
  };
}

export function createBrowserPool(size: number): SimPool {
  return new SimPool({ size, spawn: spawnBrowserWorker });
}

/**
 * A pool that starts its workers only when first used and can be swapped: the runs panel's
 * replays get one of these, so they neither wait for nor get cancelled with the evolution's pool.
 */
export function lazyPool(make: () => SimPool): SimPool {
  let pool: SimPool | null = null;
  const get = () => (pool ??= make());
  const facade = {
    get size() { return pool?.size ?? 1; },
    evaluate: ((task, genomes, onResult) => get().evaluate(task, genomes, onResult)) as SimPool['evaluate'],
    evaluateRecorded: (task, genome, engine) => get().evaluateRecorded(task, genome, engine),
    useEngine: (engine) => get().useEngine(engine),
    warmUp: () => get().warmUp(),
    cancel: () => pool?.cancel(),
    close: async () => { const p = pool; pool = null; await p?.close(); },
  } satisfies Partial<Record<keyof SimPool, unknown>> & Pick<SimPool, 'evaluateRecorded' | 'useEngine' | 'cancel' | 'close' | 'warmUp'>;
  // SimPool has private members, so a structural stand-in needs the cast; every public member is forwarded.
  return facade as unknown as SimPool;
}
