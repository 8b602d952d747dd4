/**
 * A scenario task on the local pool, over 2 real worker threads: its candidates go out as
 * (candidate, scenario) units (every first scenario, then the later ones of the candidates that
 * pass the gate), and the combined results are bit for bit the whole-candidate evaluate()'s. The
 * pool's messages to its workers are watched at the endpoint, so the test sees which episodes
 * were sent where, not how long they took. A recording stays one whole-candidate call;
 * cancelling a call stops its units only.
 */
import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import type { Endpoint } from 'comlink';
import { scenarioTasks } from '../src/core/scenario/scenarios.ts';
import type { TaskConfig } from '../src/core/task.ts';
import { hashString } from '../src/core/util/hash.ts';
import { canonicalJson } from '../src/farm/protocol.ts';
import type { EvalResult } from '../src/sim/evaluate.ts';
import { initPhysics } from '../src/sim/rapier.ts';
import { recordOne } from '../src/workers/evaluator.ts';
import { spawnNodeWorker } from '../src/workers/node-pool.ts';
import { SimPool } from '../src/workers/pool.ts';
import { unitFixture, type UnitFixture } from './scenario-units-fixture.ts';

/** One batch message: which worker, which episode (scenario index; 'whole' for the scenario task itself), how many genomes. */
interface Posted { worker: number; scenario: number | 'whole'; count: number; record: boolean }

let fx: UnitFixture;
let open: SimPool[] = [];

/** Which scenario's task `t` is (by its canonical JSON), or 'whole' for the task with scenarios. */
function scenarioOf(task: TaskConfig, t: TaskConfig): number | 'whole' {
  if (t.scenarios) return 'whole';
  const i = scenarioTasks(task).findIndex((s) => canonicalJson(s) === canonicalJson(t));
  if (i < 0) throw new Error('a batch of a task that is neither the scenario task nor one of its scenarios');
  return i;
}

/** A pool of 2 real workers whose batch messages and terminations are logged. */
function watchedPool(opts: { onPost?: (p: Posted) => void } = {}) {
  const posted: Posted[] = [];
  const terminated: number[] = [];
  let spawned = 0;
  const pool = new SimPool({
    size: 2,
    spawn: () => {
      const worker = spawned++;
      const h = spawnNodeWorker();
      const ep = h.endpoint;
      const endpoint: Endpoint = {
        postMessage(msg: { type?: string; path?: string[]; argumentList?: Array<{ value: unknown }> }, transfer?: Transferable[]) {
          ep.postMessage(msg, transfer);
          if (msg?.type === 'APPLY' && msg.path?.[0] === 'evaluateBatch') {
            const [t, , count, o] = msg.argumentList!.map((a) => a.value);
            const p = { worker, scenario: scenarioOf(fx.task, t as TaskConfig), count: count as number, record: (o as { record?: boolean } | undefined)?.record === true };
            posted.push(p);
            opts.onPost?.(p);
          }
        },
        addEventListener: ep.addEventListener.bind(ep),
        removeEventListener: ep.removeEventListener.bind(ep),
        start: ep.start?.bind(ep),
      };
      return { endpoint, onCrash: h.onCrash, terminate: () => { terminated.push(worker); return h.terminate(); } };
    },
  });
  open.push(pool);
  return { pool, posted, terminated };
}

/** The fields a candidate's result is judged by, hashed as canonical JSON (-0 and key order included). */
function resultsHash(rs: readonly EvalResult[]): string {
  return hashString(canonicalJson(rs.map((r) => ({ fitness: Object.is(r.fitness, -0) ? '-0' : r.fitness, terms: r.terms, stateHash: r.stateHash, steps: r.steps, flags: r.flags, scenarios: r.scenarios }))));
}

describe('SimPool: a scenario task as (candidate, scenario) units', () => {
  beforeAll(async () => {
    await initPhysics();
    fx = unitFixture();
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

    const sent = (s: number | 'whole') => w.posted.filter((p) => p.scenario === s).reduce((n, p) => n + p.count, 0);
    expect([sent('whole'), sent(0), sent(1), sent(2)]).toEqual([0, fx.genomes.length, fx.passing.length, fx.passing.length]);
    // Every first scenario went out before any later one (they were queued first).
    const lastFirst = w.posted.map((p) => p.scenario).lastIndexOf(0);
    expect(w.posted.slice(0, lastFirst + 1).every((p) => p.scenario === 0)).toBe(true);
    // Both workers simulated later-scenario units: one candidate's scenarios are not tied to one worker.
    expect(new Set(w.posted.filter((p) => p.scenario !== 0).map((p) => p.worker)).size).toBe(2);
    // onResult: once per candidate, with its combined result.
    expect(seen.map(([i]) => i).sort()).toEqual(fx.genomes.map((_, i) => i));
    for (const [i, r] of seen) expect(r).toEqual(fx.whole[i]);
  });

  it('a recording stays one whole-candidate call with the same result fields, and its poses', async () => {
    const w = watchedPool();
    const pick = fx.passing[0];
    const rec = await recordOne(w.pool, fx.task, fx.genomes[pick]);
    expect(w.posted).toEqual([expect.objectContaining({ scenario: 'whole', count: 1, record: true })]);
    expect(rec.poses.length).toBeGreaterThan(0);
    const { fitness, terms, stateHash, steps, flags, scenarios } = fx.whole[pick];
    expect({ fitness: rec.fitness, terms: rec.terms, stateHash: rec.stateHash, steps: rec.steps, flags: rec.flags, scenarios: rec.scenarios }).toEqual({ fitness, terms, stateHash, steps, flags, scenarios });
  });

  it('aborting a call stops its units (the worker running one is terminated); the pool then gives the same results again', async () => {
    const stop = new AbortController();
    // Aborted the moment a later-scenario unit is handed to a worker: the call is certainly in its units then.
    const w = watchedPool({ onPost: (p) => { if (p.scenario !== 0) stop.abort(); } });
    let reported = 0;
    const call = w.pool.evaluate(fx.task, fx.genomes, { signal: stop.signal, onResult: () => { reported++; } });
    await expect(call).rejects.toMatchObject({ name: 'AbortError' });
    const atAbort = w.posted.length;
    expect(w.terminated.length).toBeGreaterThanOrEqual(1);
    const unit = w.posted.find((p) => p.scenario !== 0)!;
    expect(w.terminated).toContain(unit.worker);
    expect(reported).toBeLessThan(fx.genomes.length);

    expect(await w.pool.evaluate(fx.task, fx.genomes)).toEqual(fx.whole);
    // The aborted call sent nothing more after it was aborted: the second call's batches are its own.
    const again = w.posted.slice(atAbort);
    expect(again.filter((p) => p.scenario === 0).reduce((n, p) => n + p.count, 0)).toBe(fx.genomes.length);
    expect(again.filter((p) => p.scenario === 1).reduce((n, p) => n + p.count, 0)).toBe(fx.passing.length);
  });
});
