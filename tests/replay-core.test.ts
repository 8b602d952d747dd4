// Replay logic against a real run: rebuild a generation's genomes from the log, simulate one
// candidate, and compare exactly with what the run recorded.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { FRAME_FLOATS } from '../src/core/body/pose.ts';
import {
  candidateCount,
  candidateGenome,
  compareResult,
  formatExact,
  GenomeCache,
  recordedCandidate,
  replayCandidate,
  ReplayError,
} from '../src/core/runfile/replay.ts';
import { episodeSeries } from '../src/app/model/series.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import { poolSimulator } from '../src/app/model/simulators.ts';
import type { SimPool } from '../src/workers/pool.ts';
import type { RunFile } from '../src/core/runfile/index.ts';
import { inProcess, smallRun } from './replay-small-run.ts';

let run: RunFile;
let pool: SimPool;
beforeAll(async () => {
  // A seed whose best improves after generation 0 (the fallback test needs such a candidate).
  run = await smallRun({ seed: 16 });
  pool = createNodePool(1);
});
afterAll(async () => {
  await pool.close();
});

const clone = (r: RunFile): RunFile => JSON.parse(JSON.stringify(r));

describe('replay core (shared by the page and --replay)', () => {
  it('reproduces a middle-generation candidate bit for bit, in a worker', async () => {
    const c = 1;
    const o = await replayCandidate(run, 1, c, poolSimulator(pool));
    expect(o.recorded.fitness).toBe(run.generations[1].fitness[c]);
    expect(o.result.fitness === run.generations[1].fitness[c]).toBe(true);
    expect(o.result.stateHash).toBe(run.generations[1].stateHash[c]);
    expect(o.verdict).toEqual({
      reproduced: true,
      fitnessEqual: true,
      hashEqual: true,
      differences: [],
      label: 'reproduced bit-for-bit',
    });
    expect(o.genomeSource).toBe('rebuilt');
    expect(o.result.poses.length).toBe((o.result.steps + 1) * FRAME_FLOATS);
  });

  it('gives the same result on the page (in-process) as in the worker, for every candidate of the last generation', async () => {
    const g = run.generations.length - 1;
    for (let c = 0; c < candidateCount(run, g); c++) {
      const o = await replayCandidate(run, g, c, inProcess);
      expect(o.verdict.reproduced, `candidate ${c}`).toBe(true);
    }
  });

  it('reproduces an elite whose recorded result was reused, not re-simulated', async () => {
    const g = 2;
    const c = run.generations[g].elite.indexOf(true);
    expect(c).toBeGreaterThanOrEqual(0);
    const o = await replayCandidate(run, g, c, inProcess);
    expect(o.recorded.elite).toBe(true);
    expect(o.verdict.reproduced).toBe(true);
  });

  it('says "diverged" when the recorded fitness or hash differs in the last bit', async () => {
    const g = 1,
      c = 2;
    const bad = clone(run);
    const f = bad.generations[g].fitness[c];
    // The next float64 up: same to 16 digits, not the same number.
    const next = new Float64Array([f]);
    new BigInt64Array(next.buffer)[0] += 1n;
    bad.generations[g].fitness[c] = next[0];
    const o = await replayCandidate(bad, g, c, inProcess);
    expect(o.verdict.reproduced).toBe(false);
    expect(o.verdict.fitnessEqual).toBe(false);
    expect(o.verdict.label).toBe('diverged (fitness differs)');
    expect(o.verdict.differences).toEqual(['fitness differs']);
    expect(formatExact(next[0])).not.toBe(formatExact(f));
    expect(compareResult({ fitness: f, stateHash: 'ffffffffffffffff' }, o.result)).toMatchObject({
      reproduced: false,
      fitnessEqual: true,
      hashEqual: false,
      differences: ['trajectory hash differs'],
    });
    // A recorded 0 matches a re-simulated -0 (JSON cannot keep the sign), as in the CLI.
    expect(compareResult({ fitness: 0, stateHash: 'a' }, { fitness: -0, stateHash: 'a' }).reproduced).toBe(true);
  });

  it('checks the rebuilt genome against the verbatim best genome', () => {
    const b = run.best[0];
    const r = candidateGenome(run, b.generation, b.candidate);
    expect(r.genomeSource).toBe('rebuilt');
    expect(r.verbatimMatch).toBe(true);
  });

  it('falls back to the verbatim genome when the log cannot be rebuilt, and refuses other candidates clearly', async () => {
    const bad = clone(run);
    // A different recorded fitness in generation 0 changes selection: later genomes no longer match their hashes.
    bad.generations[0].fitness = bad.generations[0].fitness.map((x) => 1 - x);
    const b = bad.best.find((x) => x.generation > 0);
    expect(b).toBeDefined();
    const kept = candidateGenome(bad, b!.generation, b!.candidate);
    expect(kept.genomeSource).toBe('verbatim');
    const other = Array.from({ length: bad.config.ga.population }, (_, i) => i).find(
      (i) => !bad.best.some((x) => x.generation === b!.generation && x.candidate === i),
    )!;
    expect(() => candidateGenome(bad, b!.generation, other)).toThrow(ReplayError);
    expect(() => candidateGenome(bad, b!.generation, other)).toThrow(/could not be rebuilt.*genomeHash/s);
  });

  it('rebuilds a generation once while stepping through its candidates', () => {
    const cache = new GenomeCache();
    const a = cache.generation(run, 'r', 2);
    expect(cache.generation(run, 'r', 2)).toBe(a);
    expect(cache.generation(run, 'r', 1)).not.toBe(a);
    expect(candidateGenome(run, 2, 3, { key: 'r', cache }).genome).toBe(a[3]);
  });

  it('names the valid range for a generation or candidate that does not exist', () => {
    expect(() => recordedCandidate(run, 3, 0)).toThrow(/generation 3 does not exist: this run has generations 0 to 2/);
    expect(() => recordedCandidate(run, 0, 4)).toThrow(
      /candidate 4 does not exist: generation 0 has candidates 0 to 3/,
    );
    expect(() => recordedCandidate(run, 0.5, 0)).toThrow(ReplayError);
  });

  it('derives curves over time from the recording', async () => {
    const o = await replayCandidate(run, 0, 0, inProcess);
    const s = episodeSeries(o.result.poses, run.config.task);
    expect(s.time[0]).toBe(0);
    expect(s.frame[s.frame.length - 1]).toBe(o.result.steps);
    expect(s.time[s.time.length - 1]).toBeCloseTo(o.result.steps / run.config.task.stepHz, 12);
    const reach = s.curves.find((c) => c.key === 'reach')!;
    expect(reach.values.length).toBe(s.time.length);
    // At the final frame "reach so far" is the reach term itself, up to float32 rounding of the poses.
    expect(reach.values[reach.values.length - 1]).toBeCloseTo(o.result.terms.reach!, 5);
    expect(s.curves.map((c) => c.key)).toEqual(['reach', 'head', 'distance']);
  });
});
