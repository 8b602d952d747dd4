/**
 * Per-call cancellation, priority, resizing and idle shutdown of the pool, on real worker
 * threads. The pool's messages to its workers are watched at the endpoint (which worker was sent
 * which batch) and its terminations counted, so the tests see what the pool did, not how long
 * it took.
 */
import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask } from '../src/core/task.ts';
import { evaluate, type EvalResult } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { SimPool } from '../src/workers/pool.ts';
import { recordOne } from '../src/workers/evaluator.ts';
import { watchedPool as watched } from './watched-pool.ts';

let engine: Engine;

const task = resolveTask({ preset: 'reach', episodeSeconds: 1 });
const rng = Rng.from(21, 'pool-cancel');
const gs = Array.from({ length: 8 }, () => randomGenome(task, rng));
let local: EvalResult[];

/** The shared watched pool (tests/watched-pool.ts), one genome a batch unless a test says otherwise. */
function watchedPool(size: number, opts: Parameters<typeof watched>[1] = {}) {
  return watched(size, { batchSize: 1, ...opts });
}

let open: SimPool[] = [];
function track<T extends { pool: SimPool }>(w: T): T {
  open.push(w.pool);
  return w;
}

describe('SimPool: per-call cancellation, priority, size and idle workers', () => {
  beforeAll(async () => {
    engine = await loadEngine();
    local = gs.map((g) => evaluate(g, task, engine));
  });
  afterEach(async () => {
    await Promise.all(open.map((p) => p.close()));
    open = [];
  });

  it("aborting a replay retires only the replay's worker: the evolution's batches run on to the same results", async () => {
    const replay = new AbortController();
    // The replay is aborted the moment its batch is handed to a worker: it is certainly running then.
    const w = track(
      watchedPool(2, {
        onPost: (p) => {
          if (p.record) replay.abort();
        },
      }),
    );
    const evolution = w.pool.evaluate(task, gs);
    const replayed = recordOne(w.pool, task, gs[3], { signal: replay.signal });
    await expect(replayed).rejects.toMatchObject({ name: 'AbortError' });
    expect(await evolution).toEqual(local);

    const replayPost = w.posted.filter((p) => p.record);
    expect(replayPost).toHaveLength(1);
    // Exactly the worker running the replay was stopped ...
    expect(w.terminated).toEqual([replayPost[0].worker]);
    // ... and every evolution batch was sent once: none was stopped and sent again.
    const evo = w.posted.filter((p) => !p.record);
    expect(evo.reduce((n, p) => n + p.count, 0)).toBe(gs.length);
    // The replay went ahead of the evolution's queued batches (high priority): at most the 2 that were running came before it.
    expect(w.posted.indexOf(replayPost[0])).toBeLessThanOrEqual(2);
  });

  it('aborting an evolution leaves a replay running to its bit-identical recording', async () => {
    const evolution = new AbortController();
    const w = track(watchedPool(2));
    const replayed = recordOne(w.pool, task, gs[5]);
    let stoppedByThen: number[] = [];
    void replayed.then(() => {
      stoppedByThen = [...w.terminated];
    });
    const evolved = w.pool.evaluate(task, gs, { signal: evolution.signal, onResult: () => evolution.abort() });
    await expect(evolved).rejects.toMatchObject({ name: 'AbortError' });
    const rec = await replayed;
    const want = evaluate(gs[5], task, engine, { record: true });
    expect({ ...rec, poses: null }).toEqual({ ...want, poses: null });
    expect(
      Buffer.from(rec.poses.buffer, rec.poses.byteOffset, rec.poses.byteLength).equals(
        Buffer.from(want.poses.buffer, want.poses.byteOffset, want.poses.byteLength),
      ),
    ).toBe(true);
    // The replay's worker was not stopped while it ran the replay (afterwards it may take an evolution batch and be).
    expect(stoppedByThen).not.toContain(w.posted.find((p) => p.record)!.worker);
    // The aborted call's queued batches were dropped: fewer than all of them were ever sent.
    expect(w.posted.filter((p) => !p.record).length).toBeLessThan(gs.length);
    // The pool goes on with the next call.
    expect(await w.pool.evaluate(task, gs)).toEqual(local);
  });

  it('an already aborted signal rejects at once and sends nothing', async () => {
    const w = track(watchedPool(1));
    const ctl = new AbortController();
    ctl.abort();
    await expect(w.pool.evaluate(task, gs, { signal: ctl.signal })).rejects.toMatchObject({ name: 'AbortError' });
    expect(w.spawned()).toBe(0);
  });

  it('high priority goes ahead of queued work, first come first served among equals', async () => {
    const w = track(watchedPool(1));
    const a = w.pool.evaluate(task, gs.slice(0, 4));
    const b = recordOne(w.pool, task, gs[4]);
    const c = recordOne(w.pool, task, gs[5]);
    await Promise.all([a, b, c]);
    // a's first batch was already running; then b, then c, then the rest of a.
    expect(w.posted.map((p) => p.record)).toEqual([false, true, true, false, false, false]);
    expect((await b).fitness).toBe(local[4].fitness);
    expect((await c).fitness).toBe(local[5].fitness);
  });

  it('resize: more workers start on demand, surplus idle ones stop', async () => {
    const w = track(watchedPool(1));
    expect(await w.pool.evaluate(task, gs)).toEqual(local);
    expect(w.spawned()).toBe(1);
    w.pool.resize(2);
    expect(await w.pool.evaluate(task, gs)).toEqual(local);
    expect(w.spawned()).toBe(2);
    expect(new Set(w.posted.slice(gs.length).map((p) => p.worker))).toEqual(new Set([0, 1]));
    w.pool.resize(1);
    // Stopped at once if idle, or as soon as its last batch is done.
    await w.untilTerminated(1);
    expect(w.terminated).toEqual([1]);
    expect(await w.pool.evaluate(task, gs)).toEqual(local);
    expect(w.spawned()).toBe(2);
  });

  it('idle workers shut down, and start again when work comes', async () => {
    const w = track(watchedPool(2, { idleMs: 20 }));
    expect(await w.pool.warmUp()).toHaveLength(2);
    // Nothing else stops a worker here: the idle timers must.
    await w.untilTerminated(2);
    expect([...w.terminated].sort()).toEqual([0, 1]);
    expect(await w.pool.evaluate(task, gs)).toEqual(local);
    expect(w.spawned()).toBe(4);
  });
});
