/**
 * Which results the coordinator re-simulates before a generation is returned (checks.ts), on a
 * generation laid out as the farm lays it out and results simulated by a real pool: every kept
 * result, and while the run is young one result of each worker that has none checked. A worker
 * whose results are checked anyway (one of them is kept) costs nothing more; a worker that
 * understates every result (so none of them is kept) is still caught in its first generation;
 * after a worker's first three generations only the kept results are simulated again, and a worker
 * that joins later has its first generations checked too. No Redis: the
 * coordinator's part (re-queueing a refused worker's jobs) is played by the test.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { genomeLength } from '../src/core/control/encodings.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { checkKept, sampleChunk, type CheckContext } from '../src/farm/checks.ts';
import { FarmGeneration } from '../src/farm/farm-generation.ts';
import { Trust } from '../src/farm/trust.ts';
import type { Refusal } from '../src/farm/verify.ts';
import type { EvalResult } from '../src/sim/evaluate.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import type { SimPool } from '../src/workers/pool.ts';

let pool: SimPool;
const task: TaskConfig = resolveTask({ episodeSeconds: 1 });
let genomes: Float32Array[];
let honest: EvalResult[];

beforeAll(async () => {
  pool = createNodePool(1);
  const n = genomeLength(task);
  // Small fixed genomes near the controller's nominal values (0), a different one per candidate.
  genomes = Array.from({ length: 8 }, (_, g) =>
    Float32Array.from({ length: n }, (_, k) => (((g * 7 + k * 3) % 13) / 13 - 0.5) * 0.3),
  );
  honest = (await pool.evaluate(task, genomes)) as EvalResult[];
}, 120_000);

afterAll(async () => {
  await pool?.close();
});

interface Setup {
  generation: number;
  /** Workers that served three generations of this session already (past the young-run rule). */
  seasoned?: string[];
  /** Positions the kept rule names (as keptResults would). */
  kept: number[];
  /** Each chunk's worker, in order. */
  workers: string[];
  /** A worker's results as it sends them (default: honest). */
  answer?: (worker: string, r: EvalResult) => EvalResult;
}

/** One generation: chunks taken from the named workers, then the check; returns what was checked and refused. */
async function run(s: Setup): Promise<{ checks: number; refused: Refusal[]; gen: FarmGeneration }> {
  const trust = new Trust();
  for (let k = 0; k < 3 && s.seasoned; k++)
    trust.returned(
      k,
      new Map([
        [
          `earlier-${k}`,
          {
            result: honest[0],
            units: s.seasoned.map((worker) => ({ slot: 0, worker, result: honest[0], checked: true })),
          },
        ],
      ]),
    );
  const refused: Refusal[] = [];
  const gen = FarmGeneration.of(
    task,
    genomes,
    { run: 'r', island: 0, generation: s.generation, app: 'a', engine: 'e' },
    {},
    true,
  );
  gen.layOut(() => false, 1, 2);
  expect(gen.chunks.length).toBe(s.workers.length);
  const c: CheckContext = {
    run: 'r',
    // A share so small that the random sample picks nothing: what is checked is the kept rule's and the young rule's.
    verify: { share: 1e-12, salt: 'salt', simulate: (t, g) => pool.evaluate(t, g) },
    kept: () => s.kept,
    trust,
    refuse: (r) => {
      if (!trust.refuse(r)) return;
      refused.push(r);
      // What the coordinator does: the worker's chunks go back to the queue; an honest worker answers them.
      for (const chunk of gen.chunks)
        if (chunk.state.kind === 'done' && chunk.state.worker === r.worker) {
          gen.reopen(chunk);
          chunk.state = { kind: 'queued' };
          setTimeout(() => deliver(chunk, 'honest-host:1'), 0);
        }
    },
    failed: (_, m) => {
      throw new Error(m);
    },
  };
  const deliver = (chunk: (typeof gen.chunks)[number], worker: string) => {
    const start = chunk.data.start;
    const results = honest
      .slice(start, start + chunk.data.count)
      .map((r) => (s.answer && worker !== 'honest-host:1' ? s.answer(worker, r) : r));
    const { units } = gen.take(chunk, worker, results);
    sampleChunk(c, gen, chunk, units);
    gen.completeChunk(chunk);
    checkKept(c, gen);
  };
  gen.chunks.forEach((chunk, k) => deliver(chunk, s.workers[k]));
  const results = await gen.collector.promise;
  expect(results.map((r) => r.fitness)).toEqual(honest.map((r) => r.fitness));
  return { checks: trust.checks, refused, gen };
}

describe('the coordinator re-simulates what it keeps, and while the run is young one result of every worker', () => {
  it('no kept result: one result of each worker is checked in a young generation', async () => {
    const r = await run({ generation: 0, kept: [], workers: ['a:1', 'b:2', 'a:1', 'b:2'] });
    expect(r.checks).toBe(2);
    expect(r.refused).toEqual([]);
  });

  it('a worker with a kept result has no other result checked: the kept checks cover the young rule', async () => {
    // Chunks of two: positions 0-1 from a:1, 2-3 from b:2, 4-5 from a:1, 6-7 from b:2.
    const both = await run({ generation: 1, kept: [1, 6], workers: ['a:1', 'b:2', 'a:1', 'b:2'] });
    expect(both.checks).toBe(2);
    const one = await run({ generation: 1, kept: [1, 4], workers: ['a:1', 'b:2', 'a:1', 'b:2'] });
    expect(one.checks).toBe(3);
  });

  it("after a worker's first three generations only the kept results are re-simulated; a worker joining later is checked in its first", async () => {
    const workers = ['a:1', 'b:2', 'a:1', 'b:2'];
    expect((await run({ generation: 3, kept: [], workers, seasoned: ['a:1', 'b:2'] })).checks).toBe(0);
    expect((await run({ generation: 3, kept: [2, 5], workers, seasoned: ['a:1', 'b:2'] })).checks).toBe(2);
    // Generation 7 of the run, b:2's first: one of its results is checked, none of a:1's.
    const late = await run({ generation: 7, kept: [], workers, seasoned: ['a:1'] });
    expect(late.checks).toBe(1);
  });

  it('a worker understating every result (none kept) is caught in its first generation; its results are given again', async () => {
    const r = await run({
      generation: 0,
      kept: [0],
      workers: ['a:1', 'low:9', 'a:1', 'low:9'],
      answer: (w, x) => (w === 'low:9' ? { ...x, fitness: x.fitness / 2 } : x),
    });
    expect(r.refused).toEqual([expect.objectContaining({ worker: 'low:9', kind: 'differs', generation: 0 })]);
    expect(r.refused[0].reason).toMatch(/^its result differs from the re-simulation here \(fitness /);
  });
});
