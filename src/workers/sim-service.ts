/**
 * The implementation behind SimWorkerApi, shared by the browser and the Node worker entries so
 * both run exactly the same simulation code. Runs inside a worker: Rapier is initialised lazily,
 * once per worker, on the first call that needs it.
 */
import { transfer } from 'comlink';
import { genomeLength } from '../core/control/encodings.ts';
import type { TaskConfig } from '../core/task.ts';
import { evaluate } from '../sim/evaluate.ts';
import { engineId, initPhysics } from '../sim/engines.ts';
import type { BatchOptions, BatchResult, SimWorkerApi } from './sim-api.ts';

/** Evaluates every genome of a packed batch in order (no transfer marking: callable in-process). */
export function evaluatePacked(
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
    out.push(opts.record ? evaluate(genome, task, { record: true }) : evaluate(genome, task));
  }
  return out;
}

export function createSimService(): SimWorkerApi {
  return {
    async init(engine) {
      await initPhysics(engine);
      return { engine: engineId() };
    },
    async evaluateBatch(task, packed, count, opts = {}) {
      await initPhysics(opts.engine);
      const out = evaluatePacked(task, packed, count, opts);
      const buffers: ArrayBuffer[] = [];
      for (const r of out) if (r.poses) buffers.push(r.poses.buffer as ArrayBuffer);
      return transfer(out, buffers);
    },
  };
}
