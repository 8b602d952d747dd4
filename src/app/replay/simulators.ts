/**
 * Where a replay is simulated: in a worker of the page's pool (the main thread stays smooth), or,
 * where the page has no pool, on the main thread. The in-page evaluator is loaded on first use
 * only (a separate chunk), so the physics WASM is not in the page bundle otherwise.
 */
import type { SimPool } from '../../workers/pool.ts';
import type { ReplaySimulator } from './replay-core.ts';

export function poolSimulator(pool: Pick<SimPool, 'evaluateRecorded'>): ReplaySimulator & { where: string } {
  return { where: 'in a worker', evaluateRecorded: (task, genome) => pool.evaluateRecorded(task, genome) };
}

export function inPageSimulator(): ReplaySimulator & { where: string } {
  let ready: Promise<typeof import('../../sim/evaluate.ts')> | null = null;
  return {
    where: 'on the page (no worker pool)',
    async evaluateRecorded(task, genome) {
      ready ??= Promise.all([import('../../sim/rapier.ts'), import('../../sim/evaluate.ts')]).then(async ([r, e]) => { await r.initPhysics(); return e; });
      const { evaluate } = await ready;
      return evaluate(genome, task, { record: true });
    },
  };
}

export function chooseSimulator(pool: Pick<SimPool, 'evaluateRecorded'> | null | undefined): ReplaySimulator & { where: string } {
  return pool ? poolSimulator(pool) : inPageSimulator();
}
