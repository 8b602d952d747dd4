import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { Worker } from 'node:worker_threads';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate, type EvalResult } from '../src/sim/evaluate.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { spawnTsWorker } from './fixtures/ts-worker.ts';

let engine: Engine;

const tasks: Record<string, TaskConfig> = {
  torque: resolveTask({ preset: 'walk-thesis', episodeSeconds: 3 }),
  'force-torque': resolveTask({ preset: 'reach', episodeSeconds: 3, encoding: { name: 'force-torque' } }),
};

function genomes(task: TaskConfig, n: number, seed: number): Float32Array[] {
  const rng = Rng.from(seed, 'test');
  return Array.from({ length: n }, () => randomGenome(task, rng));
}

function inWorker(w: Worker, task: TaskConfig, gs: Float32Array[]): Promise<EvalResult[]> {
  return new Promise((resolve, reject) => {
    w.once('message', resolve);
    w.once('error', reject);
    w.postMessage({ task, genomes: gs });
  });
}

describe('evaluate is deterministic', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });

  for (const [name, task] of Object.entries(tasks)) {
    it(`${name}: same genome, interleaved with others, gives the same fitness and stateHash`, () => {
      const [a, b, c] = genomes(task, 3, 42);
      const first = evaluate(a, task, engine);
      evaluate(b, task, engine);
      const again = evaluate(a, task, engine);
      evaluate(c, task, engine);
      evaluate(b, task, engine);
      const third = evaluate(a, task, engine);
      expect(again).toEqual(first);
      expect(third).toEqual(first);
      // Different genomes really do give different trajectories (the hash is not constant).
      expect(evaluate(b, task, engine).stateHash).not.toBe(first.stateHash);
    });
  }

  describe('across worker threads', () => {
    let w1: Worker, w2: Worker;
    beforeAll(() => {
      const entry = new URL('./fixtures/eval-worker.ts', import.meta.url);
      w1 = spawnTsWorker(entry);
      w2 = spawnTsWorker(entry);
    });
    afterAll(async () => {
      await Promise.all([w1?.terminate(), w2?.terminate()]);
    });

    it('two threads, in opposite orders, agree bit for bit with the main thread', async () => {
      const task = tasks.torque;
      const gs = genomes(task, 4, 7);
      const local = gs.map((g) => evaluate(g, task, engine));
      const [r1, r2] = await Promise.all([inWorker(w1, task, gs), inWorker(w2, task, [...gs].reverse())]);
      expect(r1).toEqual(local);
      expect([...r2].reverse()).toEqual(local);
    });
  });
});
