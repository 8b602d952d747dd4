/**
 * The pool must not change a single bit: the same genomes give the same fitness, terms and
 * stateHash with 1 worker, with 2, in any batch order, and in-process. Real Rapier, real
 * worker_threads.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { evaluate, type EvalResult } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import type { SimPool } from '../src/workers/pool.ts';
import { recordOne } from '../src/workers/evaluator.ts';

let engine: Engine;

const tasks: Record<string, TaskConfig> = {
  torque: resolveTask({ preset: 'reach', episodeSeconds: 1 }),
  'force-torque': resolveTask({ preset: 'walk-thesis', episodeSeconds: 1, encoding: { name: 'force-torque' } }),
};

function genomes(task: TaskConfig, n: number, seed: number): Float32Array[] {
  const rng = Rng.from(seed, 'pool-test');
  return Array.from({ length: n }, () => randomGenome(task, rng));
}

describe('SimPool determinism', () => {
  let one: SimPool, two: SimPool;
  beforeAll(async () => {
    engine = await loadEngine();
    one = createNodePool(1);
    two = createNodePool(2, { batchSize: 3 });
  });
  afterAll(async () => {
    await one?.close();
    await two?.close();
  });

  for (const [name, task] of Object.entries(tasks)) {
    it(`${name}: 1 worker, 2 workers, reversed order and in-process agree bit for bit`, async () => {
      const gs = genomes(task, 7, 11);
      const copies = gs.map((g) => g.slice());
      const local = gs.map((g) => evaluate(g, task, engine));

      const seen = new Map<number, EvalResult>();
      const r1 = await one.evaluate(task, gs);
      const r2 = await two.evaluate(task, gs, {
        onResult: (i, r) => {
          expect(seen.has(i)).toBe(false);
          seen.set(i, r);
        },
      });
      const reversed = await two.evaluate(task, [...gs].reverse());

      expect(r1).toEqual(local);
      expect(r2).toEqual(local);
      expect([...reversed].reverse()).toEqual(local);
      // onResult saw every candidate once, with the same result the array holds.
      expect([...seen.keys()].sort((a, b) => a - b)).toEqual(gs.map((_, i) => i));
      for (const [i, r] of seen) expect(r).toBe(r2[i]);
      // The caller's genomes are copied into the transferred buffer, never detached or changed.
      gs.forEach((g, i) => expect(g).toEqual(copies[i]));
      // Distinct genomes: the comparison above is not trivially true.
      expect(new Set(local.map((r) => r.stateHash)).size).toBe(gs.length);
    });
  }

  it('two jobs in flight at once each get their own results', async () => {
    const task = tasks.torque;
    const a = genomes(task, 4, 1),
      b = genomes(task, 3, 2);
    const [ra, rb] = await Promise.all([two.evaluate(task, a), two.evaluate(task, b)]);
    expect(ra).toEqual(a.map((g) => evaluate(g, task, engine)));
    expect(rb).toEqual(b.map((g) => evaluate(g, task, engine)));
  });

  it('a recording (recordOne) returns the same poses and hash as an in-process recording', async () => {
    const task = tasks.torque;
    const [g] = genomes(task, 1, 5);
    const local = evaluate(g, task, engine, { record: true });
    const remote = await recordOne(two, task, g);
    expect(remote.poses).toBeInstanceOf(Float32Array);
    expect(remote.poses.length).toBe(local.poses.length);
    expect(
      Buffer.from(remote.poses.buffer, remote.poses.byteOffset, remote.poses.byteLength).equals(
        Buffer.from(local.poses.buffer, local.poses.byteOffset, local.poses.byteLength),
      ),
    ).toBe(true);
    expect({ ...remote, poses: null }).toEqual({ ...local, poses: null });
  });

  it('rejects a genome of the wrong length naming its index, without touching the workers', async () => {
    const task = tasks.torque;
    const gs = genomes(task, 2, 3);
    await expect(two.evaluate(task, [gs[0], gs[1].subarray(1)])).rejects.toThrow(/genome 1 has \d+ floats/);
    expect(await two.evaluate(task, gs)).toEqual(gs.map((g) => evaluate(g, task, engine)));
  });
});
