/**
 * The replay API's own signal (core/runfile/replay.ts `replayCandidate(..., { signal })`, passed
 * to the simulator's evaluateRecorded): a new selection that aborts the one before cancels that
 * episode in the pool. Ten quick selections through the API run at most two episodes, the one
 * already running and the last; without the signal all ten run. Real worker threads; the pool's
 * messages are watched at the endpoint (tests/watched-pool.ts).
 */
import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import { replayCandidate } from '../src/core/runfile/replay.ts';
import type { RunFile } from '../src/core/runfile/index.ts';
import { poolSimulator } from '../src/app/model/simulators.ts';
import type { SimPool } from '../src/workers/pool.ts';
import { smallRun } from './replay-small-run.ts';
import { watchedPool } from './watched-pool.ts';

let run: RunFile;
beforeAll(async () => {
  run = await smallRun({ seed: 16 });
});
let open: SimPool[] = [];
afterEach(async () => {
  await Promise.all(open.map((p) => p.close()));
  open = [];
});

/** Ten selections, each a moment after the one before, the first already simulating when the others come. */
async function tenSelections(withSignal: boolean) {
  let first!: () => void;
  const started = new Promise<void>((r) => (first = r));
  const w = watchedPool(1, { onPost: () => first() });
  open.push(w.pool);
  const sim = poolSimulator(w.pool);
  const outcomes: Promise<unknown>[] = [];
  let current: AbortController | null = null;
  for (let k = 0; k < 10; k++) {
    current?.abort();
    current = new AbortController();
    const g = k % run.generations.length,
      c = k % run.generations[g].fitness.length;
    const outcome = replayCandidate(run, g, c, sim, withSignal ? { signal: current.signal } : {});
    // Settled below, all at once: until then a superseded one's rejection is expected, not unhandled.
    outcome.catch(() => undefined);
    outcomes.push(outcome);
    if (k === 0) await started;
    else await new Promise((r) => setTimeout(r, 0));
  }
  const settled = await Promise.allSettled(outcomes);
  return { settled, episodes: w.posted.filter((p) => p.record).length, terminated: w.terminated };
}

describe("replayCandidate's signal", () => {
  it('ten quick selections run at most two episodes; the superseded ones reject with an AbortError', async () => {
    const { settled, episodes, terminated } = await tenSelections(true);
    expect(episodes).toBeGreaterThanOrEqual(1);
    expect(episodes).toBeLessThanOrEqual(2);
    // The first was running when the second came: its worker was stopped, not left to finish.
    expect(terminated).toContain(0);
    for (const s of settled.slice(0, 9)) {
      expect(s.status).toBe('rejected');
      expect((s as PromiseRejectedResult).reason).toMatchObject({ name: 'AbortError' });
    }
    const last = settled[9];
    expect(last.status).toBe('fulfilled');
    expect((last as PromiseFulfilledResult<{ verdict: { reproduced: boolean } }>).value.verdict.reproduced).toBe(true);
  });

  it('without the signal the same ten selections run all ten episodes (what the signal saves)', async () => {
    const { settled, episodes } = await tenSelections(false);
    expect(episodes).toBe(10);
    expect(settled.every((s) => s.status === 'fulfilled')).toBe(true);
  });

  it('an already aborted signal simulates nothing', async () => {
    const w = watchedPool(1);
    open.push(w.pool);
    const c = new AbortController();
    c.abort();
    await expect(replayCandidate(run, 0, 0, poolSimulator(w.pool), { signal: c.signal })).rejects.toMatchObject({
      name: 'AbortError',
    });
    expect(w.posted).toHaveLength(0);
  });
});
