import { describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { runEvolution, type EvaluateFn, type Progress } from '../src/core/search/driver.ts';
import type { CandidateResult, GenerationRecord } from '../src/core/search/types.ts';
import { hashGenomes } from '../src/core/search/ga/breed.ts';
import {
  newRunFile,
  parseRunFile,
  rebuildGeneration,
  serializeRunFile,
  decodeGenome,
} from '../src/core/runfile/runfile.ts';
import { hashFloats } from '../src/core/util/hash.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { fakeEvaluator, fakeResult } from './fixtures/ga-fake.ts';

let engine: Engine;

const meta = { engine: 'test-engine', createdAt: '2024-01-01T00:00:00.000Z' };
const config = (ga: object = {}) =>
  resolveRunConfig({ task: { episodeSeconds: 1 }, ga: { population: 8, generations: 6, elitism: 2, ...ga } });

describe('runEvolution', () => {
  it('evaluates only non-elites, records every generation and completes', async () => {
    const log: Float32Array[][] = [];
    const seen: Array<{ rec: GenerationRecord; gens: number; status: string }> = [];
    const progress: Progress[] = [];
    const run = newRunFile(config(), 5, meta);
    const out = await runEvolution({
      run,
      evaluate: fakeEvaluator(log),
      onGeneration: async (rec, r, cands) => {
        await new Promise((res) => setTimeout(res, 1));
        seen.push({ rec, gens: r.generations.length, status: r.status });
        expect(hashGenomes(cands.map((c) => c.genome))).toBe(rec.genomeHash);
      },
      onProgress: (p) => progress.push(p),
    });
    expect(out).toBe(run);
    expect(run.generations.length).toBe(6);
    expect(log.map((b) => b.length)).toEqual([8, 6, 6, 6, 6, 6]);
    expect(run.generations.map((g) => g.reused)).toEqual([0, 2, 2, 2, 2, 2]);
    expect(seen.map((s) => s.gens)).toEqual([1, 2, 3, 4, 5, 6]);
    expect(seen.map((s) => s.status)).toEqual(['running', 'running', 'running', 'running', 'running', 'complete']);
    expect(run.status).toBe('complete');
    expect(run.stopReason).toBe('generations');
    // One progress call at the start of each generation and one per result.
    expect(progress.filter((p) => p.generation === 1).map((p) => p.done)).toEqual([0, 1, 2, 3, 4, 5, 6]);
    expect(progress.find((p) => p.generation === 1 && p.done === 1)?.candidate).toBe(2);
    // Best genomes: distinct, best first, verbatim, matching the log.
    expect(run.best.length).toBe(3);
    const allBest = Math.max(...run.generations.map((g) => g.stats.best));
    expect(run.best[0].fitness).toBe(allBest);
    const hashes = new Set(run.best.map((b) => hashFloats(decodeGenome(b.genome))));
    expect(hashes.size).toBe(3);
    for (const b of run.best) {
      const rebuilt = rebuildGeneration(run, b.generation)[b.candidate].genome;
      expect(hashFloats(rebuilt)).toBe(hashFloats(decodeGenome(b.genome)));
      expect(fakeResult(rebuilt).fitness).toBe(b.fitness);
    }
  });

  it('the genomes the evaluator saw are exactly the genomes rebuilt from the run file', async () => {
    const log: Float32Array[][] = [];
    const run = await runEvolution({
      run: newRunFile(
        config({
          crossover: { kind: 'two-point', rate: 0.7 },
          mutation: { kind: 'gaussian', rate: 0.1, sigma: 0.3 },
          selection: { kind: 'roulette', tournamentSize: 1 },
        }),
        9,
        meta,
      ),
      evaluate: fakeEvaluator(log),
    });
    const reread = parseRunFile(serializeRunFile(run), 'run.json');
    for (let g = 0; g < reread.generations.length; g++) {
      const rebuilt = rebuildGeneration(reread, g);
      const nonElite = rebuilt.filter((c) => !c.elite).map((c) => hashFloats(c.genome));
      expect(nonElite).toEqual(log[g].map(hashFloats));
      expect(rebuilt.filter((c) => c.elite).length).toBe(g === 0 ? 0 : 2);
    }
  });

  it('a run stopped half-way and resumed equals an uninterrupted run', async () => {
    const c = config({ generations: 8 });
    const full = await runEvolution({ run: newRunFile(c, 33, meta), evaluate: fakeEvaluator() });

    const ctl = new AbortController();
    const part = newRunFile(c, 33, meta);
    await expect(
      runEvolution({
        run: part,
        evaluate: fakeEvaluator(),
        onGeneration: (rec) => {
          if (rec.index === 3) ctl.abort();
        },
        signal: ctl.signal,
      }),
    ).rejects.toMatchObject({ name: 'AbortError' });
    expect(part.generations.length).toBe(4);
    expect(part.status).toBe('stopped');
    expect(part.stopReason).toBe('aborted');

    // Through the file format, as the CLI would.
    const reloaded = parseRunFile(serializeRunFile(part));
    const log: Float32Array[][] = [];
    const resumed = await runEvolution({ run: reloaded, evaluate: fakeEvaluator(log) });
    expect(log.length).toBe(4);
    expect(resumed.generations.map((g) => g.fitness)).toEqual(full.generations.map((g) => g.fitness));
    expect(resumed.generations.map((g) => g.genomeHash)).toEqual(full.generations.map((g) => g.genomeHash));
    expect(resumed.generations).toEqual(full.generations);
    expect(resumed.best).toEqual(full.best);
    expect(resumed.status).toBe('complete');
  });

  it('aborting during an evaluation rejects with an AbortError and keeps only completed generations', async () => {
    const ctl = new AbortController();
    let calls = 0;
    const slow: EvaluateFn = (_t, genomes) => {
      calls++;
      if (calls === 3) {
        setTimeout(() => ctl.abort(), 5);
        return new Promise<CandidateResult[]>(() => {});
      }
      return Promise.resolve(genomes.map(fakeResult));
    };
    const run = newRunFile(config(), 1, meta);
    const err = await runEvolution({ run, evaluate: slow, signal: ctl.signal }).catch((e) => e);
    expect(err).toBeInstanceOf(Error);
    expect(err.name).toBe('AbortError');
    expect(run.generations.length).toBe(2);
    expect(run.status).toBe('stopped');
  });

  it('an already aborted signal rejects before any evaluation', async () => {
    const ctl = new AbortController();
    ctl.abort();
    const log: Float32Array[][] = [];
    await expect(
      runEvolution({ run: newRunFile(config(), 1, meta), evaluate: fakeEvaluator(log), signal: ctl.signal }),
    ).rejects.toMatchObject({ name: 'AbortError' });
    expect(log.length).toBe(0);
  });

  it('a wrong number of results from the evaluator is an error naming the generation; nothing is recorded', async () => {
    const run = newRunFile(config(), 1, meta);
    const short: EvaluateFn = async (_t, gs) => gs.slice(1).map(fakeResult);
    await expect(runEvolution({ run, evaluate: short })).rejects.toThrow(
      'generation 0: the evaluator returned 7 results for 8 genomes',
    );
    expect(run.generations.length).toBe(0);
    expect(run.status).toBe('stopped');
  });

  it('NaN fitness from an evaluator is stored as 0 with a flag, and the file stays readable', async () => {
    const nan: EvaluateFn = async (_t, gs) =>
      gs.map((g, i) => (i === 0 ? { ...fakeResult(g), fitness: NaN, terms: { reach: NaN } } : fakeResult(g)));
    const run = await runEvolution({ run: newRunFile(config({ generations: 2 }), 1, meta), evaluate: nan });
    expect(run.generations[0].fitness[0]).toBe(0);
    expect(run.generations[0].flags?.[0]).toBe(1);
    expect(parseRunFile(serializeRunFile(run)).generations).toEqual(run.generations);
  });

  it('continuing a complete run returns it unchanged without evaluating', async () => {
    const run = await runEvolution({ run: newRunFile(config({ generations: 2 }), 1, meta), evaluate: fakeEvaluator() });
    const before = serializeRunFile(run);
    const log: Float32Array[][] = [];
    await runEvolution({ run, evaluate: fakeEvaluator(log) });
    expect(log.length).toBe(0);
    expect(serializeRunFile(run)).toBe(before);
  });

  it('works end to end with the real physics (tiny population, 1 s episodes)', async () => {
    engine = await loadEngine();
    const real: EvaluateFn = async (task, genomes, onResult) =>
      genomes.map((g, i) => {
        const r = evaluate(g, task, engine);
        onResult?.(i, r);
        return r;
      });
    const c = resolveRunConfig({ task: { episodeSeconds: 1 }, ga: { population: 4, generations: 2, elitism: 1 } });
    const run = await runEvolution({
      run: newRunFile(c, 3, { engine: engine.id, createdAt: meta.createdAt }),
      evaluate: real,
    });
    expect(run.generations.length).toBe(2);
    expect(run.generations[1].reused).toBe(1);
    expect(run.status).toBe('complete');
    // Rebuild generation 1 from the file and re-simulate it: the same fitness and trajectories, bit for bit.
    const reread = parseRunFile(serializeRunFile(run));
    const cands = rebuildGeneration(reread, 1);
    const again = cands.map((c) => evaluate(c.genome, reread.config.task, engine));
    expect(again.map((r) => r.fitness)).toEqual(run.generations[1].fitness);
    expect(again.map((r) => r.stateHash)).toEqual(run.generations[1].stateHash);
  });
});
