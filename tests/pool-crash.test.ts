/**
 * Workers that die mid-batch (process.exit, a genuine Rapier panic, an exception) are replaced
 * and their batch retried, with results identical to an undisturbed run; a batch that always
 * fails is given up naming its candidates; an aborted call rejects with an AbortError and the
 * pool works again afterwards.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask } from '../src/core/task.ts';
import { evaluate, type EvalResult } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool, spawnNodeWorker } from '../src/workers/node-pool.ts';
import { SimPool, SimPoolError } from '../src/workers/pool.ts';
import { recordOne } from '../src/workers/evaluator.ts';
import type { CrashWorkerData } from './pool-crash-worker.ts';

let engine: Engine;

const CRASH_ENTRY = new URL('./pool-crash-worker.ts', import.meta.url);
const task = resolveTask({ preset: 'reach', episodeSeconds: 1 });
const rng = Rng.from(9, 'pool-crash');
const gs = Array.from({ length: 6 }, () => randomGenome(task, rng));
let local: EvalResult[];

/** A pool of crash workers that counts how many workers it had to start. */
function crashPool(mode: CrashWorkerData['mode'], victim: number, once: boolean, maxRetries?: number) {
  const sab = once ? new SharedArrayBuffer(8) : null;
  const data: CrashWorkerData = { trigger: [gs[victim][0], gs[victim][1]], mode, once: sab };
  let spawned = 0;
  const pool = new SimPool({
    size: 2,
    batchSize: 3,
    maxRetries,
    spawn: () => {
      spawned++;
      return spawnNodeWorker(CRASH_ENTRY, data);
    },
  });
  return { pool, spawned: () => spawned, counters: () => (sab ? [...new Int32Array(sab)] : null) };
}

describe('SimPool failure handling', () => {
  beforeAll(async () => {
    engine = await loadEngine();
    local = gs.map((g) => evaluate(g, task, engine));
  });

  for (const mode of ['exit', 'panic', 'throw'] as const) {
    it(`a worker failing mid-batch (${mode}) is replaced and the batch retried with identical results`, async () => {
      // Candidate 4 sits in the middle of the second batch (3, 4, 5).
      const { pool, spawned, counters } = crashPool(mode, 4, true);
      try {
        const results = await pool.evaluate(task, gs);
        expect(results).toEqual(local);
        expect(counters()).toEqual([1, 2]); // failed once, succeeded on the retry
        // The dead worker's slot is refilled when work next needs it (the retry itself may have
        // gone to the surviving worker): a second job uses both slots, so three were started.
        expect(await pool.evaluate(task, gs)).toEqual(local);
        expect(spawned()).toBe(3);
      } finally {
        await pool.close();
      }
    });
  }

  it('a replay (recorded episode) whose engine panics is re-simulated on a fresh engine, bit for bit', async () => {
    // The page replays in a worker of its own pool for this reason: a panicked WASM instance
    // cannot be re-created in the page, a worker's can (by replacing the worker).
    const { pool, spawned, counters } = crashPool('panic', 4, true);
    try {
      const replayed = await recordOne(pool, task, gs[4]);
      expect(counters()).toEqual([1, 2]);
      expect(spawned()).toBe(2);
      expect(replayed).toEqual(evaluate(gs[4], task, engine, { record: true }));
    } finally {
      await pool.close();
    }
  });

  it('a batch that fails on every attempt rejects naming its candidates and the cause', async () => {
    const { pool, spawned } = crashPool('exit', 1, false, 1);
    try {
      const err = await pool.evaluate(task, gs).then(
        () => null,
        (e: unknown) => e,
      );
      expect(err).toBeInstanceOf(SimPoolError);
      expect((err as SimPoolError).candidates).toEqual([0, 1, 2]);
      expect((err as Error).message).toMatch(
        /^candidates 0-2 could not be simulated after 2 attempts: attempt 1: worker exited unexpectedly with code 7; attempt 2: worker exited unexpectedly with code 7$/,
      );
      expect(spawned()).toBeGreaterThanOrEqual(3);
    } finally {
      await pool.close();
    }
  });

  it('a worker error message reaches the rejection (panic, no retries left)', async () => {
    const { pool } = crashPool('panic', 5, false, 0);
    try {
      await expect(pool.evaluate(task, gs)).rejects.toThrow(
        /candidates 3-5 could not be simulated after 1 attempt: attempt 1: RuntimeError: unreachable/,
      );
    } finally {
      await pool.close();
    }
  });

  it('an aborted call rejects with an AbortError and the pool works again afterwards', async () => {
    const pool = createNodePool(2, { batchSize: 1 });
    try {
      const long = resolveTask({ preset: 'reach', episodeSeconds: 4 });
      const lr = Rng.from(3, 'pool-cancel');
      const many = Array.from({ length: 12 }, () => randomGenome(long, lr));
      let arrived = 0;
      const ctl = new AbortController();
      const running = pool.evaluate(long, many, {
        signal: ctl.signal,
        onResult: () => {
          arrived++;
          if (arrived === 1) ctl.abort();
        },
      });
      const err = await running.then(
        () => null,
        (e: unknown) => e,
      );
      expect((err as Error)?.name).toBe('AbortError');
      expect(arrived).toBeLessThan(many.length);
      expect(await pool.evaluate(task, gs)).toEqual(local);
    } finally {
      await pool.close();
    }
  });

  it('close() refuses further work', async () => {
    const pool = createNodePool(1);
    await pool.close();
    await expect(pool.evaluate(task, gs)).rejects.toThrow(/closed/);
  });
});
