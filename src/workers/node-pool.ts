/**
 * SimPool over Node worker_threads. Node only (the CLI, benches and tests use it).
 *
 * TypeScript entries: this project runs its .ts sources directly (tsx, vitest). Under Node 20 a
 * worker given `execArgv: ['--import', 'tsx']` cannot load a .ts entry, so a .ts entry is started
 * through ts-worker-boot.mjs, which registers tsx inside the worker and then imports the entry.
 * A compiled .js entry is started directly.
 */
import { availableParallelism } from 'node:os';
import { Worker } from 'node:worker_threads';
import nodeEndpoint from 'comlink/dist/esm/node-adapter.mjs';
import { SimPool, type SimPoolOptions, type WorkerHandle } from './pool.ts';

const BOOT = new URL('./ts-worker-boot.mjs', import.meta.url);

/** The simulation worker entry next to this module (.ts under tsx/vitest, .js once compiled). */
export const SIM_WORKER_ENTRY = new URL(
  `./sim-worker.node${import.meta.url.endsWith('.ts') ? '.ts' : '.js'}`,
  import.meta.url,
);

/** Starts a worker thread running `entry` and adapts it to the pool's WorkerHandle. */
export function spawnNodeWorker(entry: URL = SIM_WORKER_ENTRY, workerData?: unknown): WorkerHandle {
  const isTs = /\.[cm]?ts$/.test(entry.pathname);
  const worker = isTs ? new Worker(BOOT, { argv: [entry.href], workerData }) : new Worker(entry, { workerData });
  let terminated: Promise<number> | null = null;
  let crashed = false;
  const crashListeners: ((err: Error) => void)[] = [];
  const crash = (err: Error) => {
    if (terminated || crashed) return;
    crashed = true;
    for (const cb of crashListeners) cb(err);
  };
  worker.on('error', (err) => crash(err instanceof Error ? err : new Error(String(err))));
  worker.on('exit', (code) => crash(new Error(`worker exited unexpectedly with code ${code}`)));
  worker.on('messageerror', (err) => crash(err instanceof Error ? err : new Error(String(err))));
  return {
    endpoint: nodeEndpoint(worker),
    terminate: () => (terminated ??= worker.terminate()),
    onCrash: (cb) => {
      crashListeners.push(cb);
    },
  };
}

/** Default pool size: one worker per core the process may use. */
export function defaultPoolSize(): number {
  return availableParallelism();
}

export function createNodePool(
  size: number = defaultPoolSize(),
  opts: Omit<SimPoolOptions, 'size' | 'spawn'> & { spawn?: () => WorkerHandle } = {},
): SimPool {
  return new SimPool({
    size,
    spawn: opts.spawn ?? (() => spawnNodeWorker()),
    batchSize: opts.batchSize,
    maxRetries: opts.maxRetries,
    engine: opts.engine,
    idleMs: opts.idleMs,
    units: opts.units,
  });
}
