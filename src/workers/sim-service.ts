/**
 * The implementation behind SimWorkerApi, shared by the browser and the Node worker entries so
 * both run exactly the same simulation code. Runs inside a worker: each call names its engine
 * build, loaded on the first call that needs it (once per worker) and passed to evaluate().
 */
import { transfer } from 'comlink';
import { genomeLength } from '../core/control/encodings.ts';
import type { TaskConfig } from '../core/task.ts';
import { evaluate } from '../sim/evaluate.ts';
import { loadEngine, type Engine } from '../sim/engines.ts';
import type { BatchOptions, BatchResult, SimWorkerApi } from './sim-api.ts';

/** Evaluates every genome of a packed batch in order (no transfer marking: callable in-process). */
export function evaluatePacked(
  engine: Engine,
  task: TaskConfig,
  packed: Float32Array,
  count: number,
  opts: BatchOptions = {},
): BatchResult[] {
  const len = genomeLength(task);
  if (!Number.isInteger(count) || count < 0 || packed.length !== len * count) {
    throw new RangeError(
      `packed batch has ${packed.length} floats; ${count} genomes of ${len} floats each need ${len * count}`,
    );
  }
  const out: BatchResult[] = [];
  for (let i = 0; i < count; i++) {
    const genome = packed.subarray(i * len, (i + 1) * len);
    const port = count === 1 ? opts.frames : undefined;
    const onFrames = port
      ? (from: number, frames: Float32Array) => port.postMessage({ from, frames }, [frames.buffer as ArrayBuffer])
      : undefined;
    out.push(opts.record ? evaluate(genome, task, engine, { record: true, onFrames }) : evaluate(genome, task, engine));
  }
  return out;
}

export function createSimService(): SimWorkerApi {
  return {
    async init(engine) {
      return { engine: (await loadEngine(engine)).id };
    },
    async evaluateBatch(task, packed, count, opts = {}) {
      const out = evaluatePacked(await loadEngine(opts.engine), task, packed, count, opts);
      const buffers: ArrayBuffer[] = [];
      for (const r of out) if (r.poses) buffers.push(r.poses.buffer as ArrayBuffer);
      return transfer(out, buffers);
    },
  };
}
