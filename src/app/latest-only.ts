/**
 * One piece of a view's work at a time: each new selection (a candidate in the replay, a
 * scenario in its panel) takes a fresh signal and aborts the one before, so the episode of an
 * older selection is cancelled in the pool (its queued batch dropped, its running worker
 * stopped: workers/pool.ts) instead of running on to an answer nobody shows.
 */
import { AbortError } from '../workers/evaluator.ts';

export class LatestOnly {
  private current: AbortController | null = null;

  /** A signal for new work; the work before it is aborted. */
  next(): AbortSignal {
    this.cancel();
    this.current = new AbortController();
    return this.current.signal;
  }

  /** Aborts the work under way (if any): the view was closed or cleared. */
  cancel(): void {
    this.current?.abort(new AbortError('superseded by a newer selection'));
    this.current = null;
  }
}
