/**
 * Test-only simulation worker: the real service, except that when a batch contains the genome
 * named in workerData it first simulates the genomes before it (so the crash is mid-batch), then
 * fails in a real way:
 * - 'exit':  process.exit(7) inside the worker thread;
 * - 'panic': a genuine Rapier panic (a trimesh with out-of-range indices -> RuntimeError: unreachable);
 * - 'throw': a plain exception from evaluateBatch.
 * With `once` (a SharedArrayBuffer shared by every worker of the pool) only the first attempt
 * fails, so the retried batch must succeed. Lives in tests/: the production entries have no hook.
 */
import { parentPort, workerData } from 'node:worker_threads';
import { expose } from 'comlink';
import nodeEndpoint from 'comlink/dist/esm/node-adapter.mjs';
import { createSimService } from '../src/workers/sim-service.ts';
import type { SimWorkerApi } from '../src/workers/sim-api.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine, rapierModule } from '../src/sim/engines.ts';

let engine: Engine;

export interface CrashWorkerData {
  /** First two floats of the genome that triggers the failure. */
  trigger: [number, number];
  mode: 'exit' | 'panic' | 'throw';
  /** Int32Array(2) over it: [0] = 1 once the failure happened, [1] = times the trigger was seen. Null: fail every time. */
  once: SharedArrayBuffer | null;
}

const data = workerData as CrashWorkerData;
const service = createSimService();

const api: SimWorkerApi = {
  init: service.init,
  async evaluateBatch(task, packed, count, opts) {
    engine = await loadEngine();
    const len = packed.length / count;
    for (let i = 0; i < count; i++) {
      if (packed[i * len] !== data.trigger[0] || packed[i * len + 1] !== data.trigger[1]) continue;
      const failures = data.once ? new Int32Array(data.once) : null;
      if (failures) {
        Atomics.add(failures, 1, 1);
        if (Atomics.compareExchange(failures, 0, 0, 1) !== 0) break;
      }
      for (let k = 0; k < i; k++) evaluate(packed.subarray(k * len, (k + 1) * len), task, engine);
      if (data.mode === 'exit') process.exit(7);
      if (data.mode === 'panic') {
        const world = new (rapierModule(engine).World)({ x: 0, y: -9.81, z: 0 });
        world.createCollider(
          rapierModule(engine).ColliderDesc.trimesh(new Float32Array([0, 0, 0]), new Uint32Array([0, 5, 9])),
        );
      }
      throw new Error('injected failure');
    }
    return service.evaluateBatch(task, packed, count, opts);
  },
};

expose(api, nodeEndpoint(parentPort!));
