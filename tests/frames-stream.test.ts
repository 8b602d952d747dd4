/**
 * A recorded episode's frames handed out while it runs (sim/evaluate.ts onFrames, through the
 * pool as BatchOptions.frames): together they are the recording a replay plays, float for float,
 * each frame once and in order, and the result is the same with them or without. Real Rapier,
 * real worker_threads.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { FRAME_FLOATS } from '../src/core/body/pose.ts';
import { decodeGenome } from '../src/core/runfile/index.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { genomeLength } from '../src/core/control/encodings.ts';
import { playedPoses, samePoses } from '../src/app/model/replay-poses.ts';
import { evaluate, type EvalRecording } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import type { SimPool } from '../src/workers/pool.ts';
import { recordOne } from '../src/workers/evaluator.ts';
import { readExample } from './fixtures/examples.ts';

let engine: Engine;
let pool: SimPool;
beforeAll(async () => {
  engine = await loadEngine();
  pool = createNodePool(1);
});
afterAll(async () => {
  await pool?.close();
});

function walker(): { genome: Float32Array; task: TaskConfig } {
  const ex = readExample('walker.json');
  if (ex.kind !== 'run') throw new Error('walker.json is not a run file');
  return { genome: decodeGenome(ex.run.best[0].genome), task: ex.run.config.task };
}

/** Joins chunks, checking each starts where the one before ended. */
function joiner(): { add(from: number, frames: Float32Array): void; joined(): Float32Array; calls: number } {
  const parts: Float32Array[] = [];
  let next = 0;
  const j = {
    calls: 0,
    add(from: number, frames: Float32Array) {
      expect(from).toBe(next);
      expect(frames.length % FRAME_FLOATS).toBe(0);
      expect(frames.length).toBeGreaterThan(0);
      next += frames.length / FRAME_FLOATS;
      parts.push(frames.slice());
      j.calls++;
    },
    joined() {
      const out = new Float32Array(next * FRAME_FLOATS);
      let at = 0;
      for (const p of parts) {
        out.set(p, at);
        at += p.length;
      }
      return out;
    },
  };
  return j;
}

function same(a: EvalRecording, b: EvalRecording): void {
  expect(a.fitness).toBe(b.fitness);
  expect(a.stateHash).toBe(b.stateHash);
  expect(a.steps).toBe(b.steps);
  expect(samePoses(a.poses, b.poses)).toBe(true);
  expect(samePoses(a.extraPoses, b.extraPoses)).toBe(true);
}

describe('frames while a recorded episode runs', () => {
  it("the shipped walker's whole episode and judging second: the played recording, in chunks", () => {
    const { genome, task } = walker();
    const j = joiner();
    const streamed = evaluate(genome, task, engine, { record: true, onFrames: j.add });
    const plain = evaluate(genome, task, engine, { record: true });
    same(streamed, plain);
    const played = playedPoses(plain);
    expect(played.judged).toBeGreaterThan(0);
    expect(samePoses(j.joined(), played.poses)).toBe(true);
    // Many chunks, not one at the end.
    expect(j.calls).toBeGreaterThan(50);
  });

  it('an episode that ends at a fall: the frames up to it and no more', () => {
    const task = resolveTask({ preset: 'walk', episodeSeconds: 3 });
    const genome = new Float32Array(genomeLength(task)).fill(0.9);
    const j = joiner();
    const streamed = evaluate(genome, task, engine, { record: true, onFrames: j.add });
    same(streamed, evaluate(genome, task, engine, { record: true }));
    const played = playedPoses(streamed);
    expect(streamed.steps).toBeLessThan(180);
    expect(j.joined().length).toBeLessThanOrEqual(played.poses.length);
    expect(samePoses(j.joined(), played.poses.subarray(0, j.joined().length))).toBe(true);
  });

  it('through a worker of the pool: the same frames, and the same result as without', async () => {
    const { genome, task } = walker();
    const j = joiner();
    const r = await recordOne(pool, task, genome, { onFrames: j.add });
    const plain = await recordOne(pool, task, genome);
    same(r, plain);
    expect(samePoses(j.joined(), playedPoses(plain).poses)).toBe(true);
  });

  it('a call of more than one genome streams nothing', async () => {
    const task = resolveTask({ preset: 'walk', episodeSeconds: 1 });
    const g = new Float32Array(genomeLength(task));
    let calls = 0;
    const out = await pool.evaluate(task, [g, g], { record: true, onFrames: () => calls++ });
    expect(out).toHaveLength(2);
    expect(calls).toBe(0);
  });
});
