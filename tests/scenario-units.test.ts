/**
 * A scenario task on the local pool, over 2 real worker threads: its candidates go out as
 * (candidate, scenario) units (every first scenario, then the later ones of the candidates that
 * pass the gate), and the combined results are bit for bit the whole-candidate evaluate()'s. The
 * pool's messages to its workers are watched at the endpoint, so the test sees which episodes
 * were sent where, not how long they took. A recording stays one whole-candidate call;
 * cancelling a call stops its units only.
 */
import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import { scenarioTasks } from '../src/core/scenario/scenarios.ts';
import type { TaskConfig } from '../src/core/task.ts';
import { hashString } from '../src/core/util/hash.ts';
import { canonicalJson } from '../src/farm/protocol.ts';
import type { EvalResult } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { recordOne } from '../src/workers/evaluator.ts';
import { SimPool } from '../src/workers/pool.ts';
import { unitFixture, type UnitFixture } from './scenario-units-fixture.ts';
import { watchedPool as watched, type Posted } from './watched-pool.ts';

let engine: Engine;

let fx: UnitFixture;
let open: SimPool[] = [];

/** Which scenario's task `t` is (by its canonical JSON), or 'whole' for the task with scenarios. */
function scenarioOf(task: TaskConfig, t: TaskConfig): number | 'whole' {
  if (t.scenarios) return 'whole';
  const i = scenarioTasks(task).findIndex((s) => canonicalJson(s) === canonicalJson(t));
  if (i < 0) throw new Error('a batch of a task that is neither the scenario task nor one of its scenarios');
  return i;
}

/** The shared watched pool (tests/watched-pool.ts) of 2 workers, closed after each test. */
function watchedPool(opts: { onPost?: (p: Posted) => void } = {}) {
  const w = watched(2, opts);
  open.push(w.pool);
  return w;
}

/** Which episode a batch is: its scenario's index, or 'whole' for the scenario task itself. */
const scenario = (p: Posted) => scenarioOf(fx.task, p.task);

/** The fields a candidate's result is judged by, hashed as canonical JSON (-0 and key order included). */
function resultsHash(rs: readonly EvalResult[]): string {
  return hashString(
    canonicalJson(
      rs.map((r) => ({
        fitness: Object.is(r.fitness, -0) ? '-0' : r.fitness,
        terms: r.terms,
        stateHash: r.stateHash,
        steps: r.steps,
        flags: r.flags,
        scenarios: r.scenarios,
      })),
    ),
  );
}

describe('SimPool: a scenario task as (candidate, scenario) units', () => {
  beforeAll(async () => {
    engine = await loadEngine();
    fx = unitFixture(engine);
  });
  afterEach(async () => {
    await Promise.all(open.map((p) => p.close()));
    open = [];
  });

  it('first every scenario 0, then the later scenarios of the candidates past the gate only, spread over both workers; results bit for bit the whole-candidate ones', async () => {
    const w = watchedPool();
    const seen: [number, EvalResult][] = [];
    const got = await w.pool.evaluate(fx.task, fx.genomes, { onResult: (i, r) => seen.push([i, r]) });
    expect(resultsHash(got)).toBe(resultsHash(fx.whole));
    expect(got).toEqual(fx.whole);
    // A gated candidate and a simulated one are both among them.
    expect(fx.whole.some((r) => r.scenarios!.slice(1).every((s) => s.skipped))).toBe(true);
    expect(fx.whole.some((r) => r.scenarios!.every((s) => !s.skipped))).toBe(true);

    const sent = (s: number | 'whole') => w.posted.filter((p) => scenario(p) === s).reduce((n, p) => n + p.count, 0);
    expect([sent('whole'), sent(0), sent(1), sent(2)]).toEqual([
      0,
      fx.genomes.length,
      fx.passing.length,
      fx.passing.length,
    ]);
    // Every first scenario went out before any later one (they were queued first).
    const lastFirst = w.posted.map(scenario).lastIndexOf(0);
    expect(w.posted.slice(0, lastFirst + 1).every((p) => scenario(p) === 0)).toBe(true);
    // Both workers simulated later-scenario units: one candidate's scenarios are not tied to one worker.
    expect(new Set(w.posted.filter((p) => scenario(p) !== 0).map((p) => p.worker)).size).toBe(2);
    // onResult: once per candidate, with its combined result.
    expect(seen.map(([i]) => i).sort()).toEqual(fx.genomes.map((_, i) => i));
    for (const [i, r] of seen) expect(r).toEqual(fx.whole[i]);
  });

  it('a recording stays one whole-candidate call with the same result fields, and its poses', async () => {
    const w = watchedPool();
    const pick = fx.passing[0];
    const rec = await recordOne(w.pool, fx.task, fx.genomes[pick]);
    expect(w.posted.map((p) => ({ scenario: scenario(p), count: p.count, record: p.record }))).toEqual([
      { scenario: 'whole', count: 1, record: true },
    ]);
    expect(rec.poses.length).toBeGreaterThan(0);
    const { fitness, terms, stateHash, steps, flags, scenarios } = fx.whole[pick];
    expect({
      fitness: rec.fitness,
      terms: rec.terms,
      stateHash: rec.stateHash,
      steps: rec.steps,
      flags: rec.flags,
      scenarios: rec.scenarios,
    }).toEqual({ fitness, terms, stateHash, steps, flags, scenarios });
  });

  it('aborting a call stops its units (the worker running one is terminated); the pool then gives the same results again', async () => {
    const stop = new AbortController();
    // Aborted the moment a later-scenario unit is handed to a worker: the call is certainly in its units then.
    const w = watchedPool({
      onPost: (p) => {
        if (scenario(p) !== 0) stop.abort();
      },
    });
    let reported = 0;
    const call = w.pool.evaluate(fx.task, fx.genomes, {
      signal: stop.signal,
      onResult: () => {
        reported++;
      },
    });
    await expect(call).rejects.toMatchObject({ name: 'AbortError' });
    const atAbort = w.posted.length;
    expect(w.terminated.length).toBeGreaterThanOrEqual(1);
    const unit = w.posted.find((p) => scenario(p) !== 0)!;
    expect(w.terminated).toContain(unit.worker);
    expect(reported).toBeLessThan(fx.genomes.length);

    expect(await w.pool.evaluate(fx.task, fx.genomes)).toEqual(fx.whole);
    // The aborted call sent nothing more after it was aborted: the second call's batches are its own.
    const again = w.posted.slice(atAbort);
    expect(again.filter((p) => scenario(p) === 0).reduce((n, p) => n + p.count, 0)).toBe(fx.genomes.length);
    expect(again.filter((p) => scenario(p) === 1).reduce((n, p) => n + p.count, 0)).toBe(fx.passing.length);
  });
});
