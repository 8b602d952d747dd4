// A view's selections cancel the episodes of the ones before (src/app/latest-only.ts): the
// replay and its scenario panel take a fresh signal per selection and simulate through
// poolSimulator with it, so ten quick selections (each its own task, as clicks are) leave at most
// two episodes to run to their end on a real two-worker pool, and the last one is the recorded
// candidate bit for bit. The pool's messages are watched (tests/watched-pool.ts).
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { replayCandidate } from '../src/core/runfile/replay.ts';
import type { RunFile } from '../src/core/runfile/index.ts';
import { LatestOnly } from '../src/app/latest-only.ts';
import { poolSimulator } from '../src/app/model/simulators.ts';
import { smallRun } from './replay-small-run.ts';
import { watchedPool } from './watched-pool.ts';

let run: RunFile;
const w = watchedPool(2);
beforeAll(async () => {
  run = await smallRun({ seed: 16, population: 5, generations: 2 });
});
afterAll(async () => {
  await w.pool.close();
});

describe('selections cancel the episodes before them', () => {
  it('ten quick selections run at most two episodes to their end; the last is reproduced', async () => {
    const latest = new LatestOnly();
    const finished: number[] = [];
    const cancelled: number[] = [];
    const select = async (k: number) => {
      const signal = latest.next();
      const c = k % run.generations[1].fitness.length;
      try {
        const o = await replayCandidate(run, 1, c, poolSimulator(w.pool, signal));
        finished.push(k);
        return o;
      } catch (e) {
        if (!signal.aborted) throw e;
        cancelled.push(k);
        return null;
      }
    };
    const calls: Promise<unknown>[] = [];
    for (let k = 0; k < 10; k++) {
      calls.push(select(k));
      // The next click comes in a task of its own.
      await new Promise((r) => setTimeout(r, 0));
    }
    const outcomes = await Promise.all(calls);
    expect(finished.length).toBeLessThanOrEqual(2);
    expect(finished).toContain(9);
    expect(cancelled.length).toBe(10 - finished.length);
    const last = outcomes[9] as Awaited<ReturnType<typeof replayCandidate>>;
    expect(last.verdict.reproduced).toBe(true);
    // Every recording sent to a worker but not finished was stopped there: no episode ran on unseen.
    const sent = w.posted.filter((p) => p.record).length;
    expect(sent - finished.length).toBeLessThanOrEqual(w.terminated.length);
  });
});
