import { describe, expect, it } from 'vitest';
import { resolveRunConfig, type RunConfig } from '../src/core/search/config.ts';
import { hashGenomes } from '../src/core/search/ga/breed.ts';
import { Strategy } from '../src/core/search/ga/strategy.ts';
import { GenerationMismatchError } from '../src/core/search/search.ts';
import type { CandidateResult, GenerationRecord } from '../src/core/search/types.ts';
import { genomeLength } from '../src/core/control/encodings.ts';
import { fakeResult } from './fixtures/ga-fake.ts';

const config = (ga: object = {}): RunConfig =>
  resolveRunConfig({ task: { episodeSeconds: 1 }, ga: { population: 10, generations: 6, elitism: 2, ...ga } });

/** Runs a strategy with the fake evaluator (elites get their known result, as the driver does). */
function run(s: Strategy, generations: number): GenerationRecord[] {
  const out: GenerationRecord[] = [];
  for (let i = 0; i < generations && !s.stopReason(); i++) {
    const cands = s.ask();
    out.push(s.tell(cands.map((c) => c.known ?? fakeResult(c.genome))));
  }
  return out;
}

describe('Strategy', () => {
  it('generation 0 is random, of the right size, and reproducible from the seed', () => {
    const c = config();
    const a = new Strategy(c, 7),
      b = new Strategy(c, 7),
      other = new Strategy(c, 8);
    expect(a.generation).toBe(0);
    expect(a.ask().length).toBe(10);
    expect(a.ask()[0].genome.length).toBe(genomeLength(c.task));
    expect(a.ask()).toBe(a.ask());
    expect(a.genomeHash()).toBe(b.genomeHash());
    expect(a.genomeHash()).not.toBe(other.genomeHash());
    expect(a.ask().every((x) => !x.elite && x.known === null)).toBe(true);
  });

  it('the same config and seed give the same run; another seed another run', () => {
    const c = config();
    const r1 = run(new Strategy(c, 11), 6),
      r2 = run(new Strategy(c, 11), 6),
      r3 = run(new Strategy(c, 12), 6);
    expect(r1).toEqual(r2);
    expect(r1.map((r) => r.genomeHash)).not.toEqual(r3.map((r) => r.genomeHash));
  });

  it('elites survive unchanged in the first slots with their known result, and are counted as reused', () => {
    const s = new Strategy(config(), 3);
    const prev = s.ask().map((c) => c.genome.slice());
    const results = s.ask().map((c) => fakeResult(c.genome));
    const rec0 = s.tell(results);
    expect(rec0.reused).toBe(0);
    expect(rec0.evaluated).toBe(10);
    const order = rec0.fitness
      .map((f, i) => [f, i])
      .sort((x, y) => y[0] - x[0] || x[1] - y[1])
      .map((x) => x[1]);
    const next = s.ask();
    expect(s.generation).toBe(1);
    expect(next.map((c) => c.elite)).toEqual([true, true, false, false, false, false, false, false, false, false]);
    for (let e = 0; e < 2; e++) {
      expect(next[e].genome).toEqual(prev[order[e]]);
      expect(next[e].known?.fitness).toBe(rec0.fitness[order[e]]);
      expect(next[e].known?.stateHash).toBe(results[order[e]].stateHash);
    }
    expect(next.slice(2).every((c) => c.known === null)).toBe(true);
    const rec1 = s.tell(next.map((c) => c.known ?? fakeResult(c.genome)));
    expect(rec1.reused).toBe(2);
    expect(rec1.evaluated).toBe(8);
    expect(rec1.elite.slice(0, 2)).toEqual([true, true]);
    expect(rec1.stats.best).toBeGreaterThanOrEqual(rec0.stats.best);
  });

  it('selection improves the fake fitness over generations', () => {
    const recs = run(new Strategy(config({ generations: 15, population: 20 }), 5), 15);
    expect(recs.length).toBe(15);
    expect(recs[14].stats.mean).toBeGreaterThan(recs[0].stats.mean);
    for (let i = 1; i < recs.length; i++) expect(recs[i].stats.best).toBeGreaterThanOrEqual(recs[i - 1].stats.best);
  });

  it('records terms, state hashes, steps, flags, stats and the genome hash per generation', () => {
    const s = new Strategy(config(), 1);
    const hash = hashGenomes(s.ask().map((c) => c.genome));
    const results = s.ask().map((c) => fakeResult(c.genome));
    const rec = s.tell(results);
    expect(rec.index).toBe(0);
    expect(rec.genomeHash).toBe(hash);
    expect(rec.terms.reach).toEqual(results.map((r) => r.fitness));
    expect(rec.stateHash).toEqual(results.map((r) => r.stateHash));
    expect(rec.steps).toEqual(results.map(() => 60));
    expect(rec.flags).toEqual(results.map(() => 0));
    expect(rec.stats.best).toBe(Math.max(...rec.fitness));
    expect(rec.stats.bestTerms).toEqual({ reach: rec.stats.best });
  });

  it('a non-finite fitness is recorded as 0 with the nonFinite flag and never reaches selection', () => {
    const s = new Strategy(config(), 2);
    const results: CandidateResult[] = s.ask().map((c) => fakeResult(c.genome));
    results[3] = { ...results[3], fitness: NaN, terms: { reach: NaN } };
    results[4] = { ...results[4], fitness: Infinity, flags: { nonFinite: false, outOfArena: true } };
    const rec = s.tell(results);
    expect(rec.fitness[3]).toBe(0);
    expect(rec.terms.reach[3]).toBe(0);
    expect(rec.fitness[4]).toBe(0);
    expect(rec.flags?.[3]).toBe(1);
    expect(rec.flags?.[4]).toBe(3);
    expect(Number.isFinite(rec.stats.mean)).toBe(true);
  });

  it('refuses a negative fitness or a wrong number of results, and stays usable', () => {
    const s = new Strategy(config(), 2);
    const results = s.ask().map((c) => fakeResult(c.genome));
    expect(() => s.tell(results.slice(1))).toThrow('generation 0: expected 10 results');
    const bad = results.slice();
    bad[5] = { ...bad[5], fitness: -0.1 };
    expect(() => s.tell(bad)).toThrow('generation 0, candidate 5: fitness -0.1 is negative');
    expect(s.generation).toBe(0);
    expect(s.tell(results).index).toBe(0);
  });

  it('stops after max generations', () => {
    const s = new Strategy(config({ generations: 3 }), 1);
    expect(s.stopReason()).toBeNull();
    expect(run(s, 10).length).toBe(3);
    expect(s.stopReason()).toBe('generations');
  });

  it('stops when the best reaches the target', () => {
    const s = new Strategy(config({ stop: { targetFitness: 0.5 } }), 1);
    const recs = run(s, 10);
    expect(recs.length).toBe(1); // the fake fitness of random genomes is about 0.5 already
    expect(recs[0].stats.best).toBeGreaterThanOrEqual(0.5);
    expect(s.stopReason()).toBe('target');
  });

  it('stops after N generations without improvement of the best', () => {
    const s = new Strategy(config({ generations: 50, stop: { stagnation: 3 } }), 1);
    const flat = (): CandidateResult => ({
      fitness: 0.5,
      terms: { reach: 0.5 },
      stateHash: 'x',
      steps: 60,
      flags: { nonFinite: false, outOfArena: false },
    });
    let n = 0;
    while (!s.stopReason()) {
      s.tell(s.ask().map(flat));
      n++;
    }
    expect(n).toBe(4); // generation 0 sets the best; 1, 2, 3 do not improve it
    expect(s.stopReason()).toBe('stagnation');
  });

  it('resume rebuilds the population from the records: the continuation is identical', () => {
    const c = config({ generations: 8 });
    const full = run(new Strategy(c, 21), 8);
    const first = run(new Strategy(c, 21), 4);
    const resumed = Strategy.resume(c, 21, first);
    expect(resumed.generation).toBe(4);
    const rest = run(resumed, 4);
    expect([...first, ...rest]).toEqual(full);
    expect(resumed.stopReason()).toBe('generations');
  });

  it('resume with a wrong seed or a tampered record throws, naming the generation', () => {
    const c = config();
    const recs = run(new Strategy(c, 21), 4);
    expect(() => Strategy.resume(c, 22, recs)).toThrow(/^generation 0: rebuilt genomes hash to/);
    const tampered = structuredClone(recs);
    tampered[1].fitness[6] = 0.99;
    let err: unknown;
    try {
      Strategy.resume(c, 21, tampered);
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(GenerationMismatchError);
    expect((err as GenerationMismatchError).generation).toBe(2);
    expect((err as Error).message).toContain('generation 2:');
    const misordered = [recs[0], recs[2]];
    expect(() => Strategy.resume(c, 21, misordered)).toThrow('generation 1: record has index 2');
  });
});
