/**
 * A pool of real worker threads whose batch messages and terminations are logged at the
 * endpoint, so a test sees what the pool did (which worker was sent which batch, which workers
 * it stopped), not how long it took. Shared by the pool's cancellation and scenario-unit tests.
 */
import type { Endpoint } from 'comlink';
import type { TaskConfig } from '../src/core/task.ts';
import { spawnNodeWorker } from '../src/workers/node-pool.ts';
import { SimPool } from '../src/workers/pool.ts';

/** One batch message: which worker, the batch's task, how many genomes, whether it records. */
export interface Posted {
  worker: number;
  task: TaskConfig;
  count: number;
  record: boolean;
}

export function watchedPool(
  size: number,
  opts: { batchSize?: number; idleMs?: number; onPost?: (p: Posted) => void } = {},
) {
  const posted: Posted[] = [];
  const terminated: number[] = [];
  const waiting: Array<{ n: number; resolve: () => void }> = [];
  let spawned = 0;
  const pool = new SimPool({
    size,
    batchSize: opts.batchSize,
    idleMs: opts.idleMs,
    spawn: () => {
      const worker = spawned++;
      const h = spawnNodeWorker();
      const ep = h.endpoint;
      const endpoint: Endpoint = {
        postMessage(
          msg: { type?: string; path?: string[]; argumentList?: Array<{ value: unknown }> },
          transfer?: Transferable[],
        ) {
          ep.postMessage(msg, transfer);
          if (msg?.type === 'APPLY' && msg.path?.[0] === 'evaluateBatch') {
            const [t, , count, o] = msg.argumentList!.map((a) => a.value);
            const p = {
              worker,
              task: t as TaskConfig,
              count: count as number,
              record: (o as { record?: boolean } | undefined)?.record === true,
            };
            posted.push(p);
            opts.onPost?.(p);
          }
        },
        addEventListener: ep.addEventListener.bind(ep),
        removeEventListener: ep.removeEventListener.bind(ep),
        start: ep.start?.bind(ep),
      };
      return {
        endpoint,
        onCrash: h.onCrash,
        terminate: () => {
          terminated.push(worker);
          for (const w of waiting.filter((x) => terminated.length >= x.n)) w.resolve();
          return h.terminate();
        },
      };
    },
  });
  return {
    pool,
    posted,
    terminated,
    spawned: () => spawned,
    /** Resolves once `n` workers have been terminated. */
    untilTerminated: (n: number) =>
      new Promise<void>((resolve) => {
        if (terminated.length >= n) resolve();
        else waiting.push({ n, resolve });
      }),
  };
}
