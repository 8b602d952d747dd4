/**
 * Where a replay is simulated: in a worker of a pool, never on the page itself. A Rapier panic
 * can leave its WASM instance unusable, and the page cannot re-create one (the engine module
 * instantiates its WASM once per realm); the pool replaces a worker whose call failed, so the
 * next replay runs on a fresh engine instance.
 */
import type { EvalRecording } from '../../sim/evaluate.ts';
import { recordOne, type Evaluator } from '../../workers/evaluator.ts';
import type { ReplaySimulator } from '../../core/runfile/replay.ts';

/** A replay on the page's evaluator, ahead of the evolution's queued work (recordOne: high priority). */
export function poolSimulator(pool: Evaluator): ReplaySimulator<EvalRecording> & { where: string } {
  return {
    where: 'in a worker',
    evaluateRecorded: (task, genome, engine) => recordOne(pool, task, genome, { engine }),
  };
}
