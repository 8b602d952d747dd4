/**
 * Where a replay is simulated: in a worker of a pool, never on the page itself. A Rapier panic
 * can leave its WASM instance unusable, and the page cannot re-create one (the engine module
 * instantiates its WASM once per realm); the pool replaces a worker whose call failed, so the
 * next replay runs on a fresh engine instance.
 */
import type { AbortSignalLike } from '../../core/search/driver.ts';
import type { EvalRecording } from '../../sim/evaluate.ts';
import { recordOne, type Evaluator } from '../../workers/evaluator.ts';
import type { ReplaySimulator } from '../../core/runfile/replay.ts';

/**
 * A replay on the page's evaluator, ahead of the evolution's queued work (recordOne: high
 * priority); `signal` (a selection's, LatestOnly) cancels its episode when it fires, as does
 * the signal of the call itself (replayCandidate's `signal`).
 */
export function poolSimulator(
  pool: Evaluator,
  signal?: AbortSignalLike,
): ReplaySimulator<EvalRecording> & { where: string } {
  return {
    where: 'in a worker',
    evaluateRecorded: (task, genome, engine, opts) =>
      recordOne(pool, task, genome, { engine, signal: opts?.signal ?? signal }),
  };
}
