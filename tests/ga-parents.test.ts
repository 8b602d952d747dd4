/**
 * The GA records where each candidate came from (GenerationRecord.parents, run file v6): an
 * elite its source, a child its two parents (the one it starts as first), as indices of the
 * previous generation (the whole generation's, across islands and migrants). Keeping that
 * bookkeeping must not change a single draw: the genome hashes below were computed before
 * parents were recorded.
 */
import { describe, expect, it } from 'vitest';
import { resolveRunConfig, type RunConfig } from '../src/core/search/config.ts';
import { createStrategy } from '../src/core/search/strategies.ts';
import { eliteIndices } from '../src/core/search/ga/elitism.ts';
import { runEvolution, type EvaluateFn } from '../src/core/search/driver.ts';
import { newRunFile, parseRunFile, serializeRunFile } from '../src/core/runfile/runfile.ts';
import { consistencyProblems } from '../src/core/runfile/consistency.ts';
import type { SearchStrategy } from '../src/core/search/search.ts';
import type { GenerationRecord } from '../src/core/search/types.ts';
import { fakeEvaluator, fakeResult } from './fixtures/ga-fake.ts';

const meta = { engine: 'test-engine', createdAt: '2024-01-01T00:00:00.000Z' };

/** Random genomes (the torque encoding): the default preset starts every candidate near one genome. */
const config = (ga: object, generations = 8): RunConfig =>
  resolveRunConfig({
    task: { episodeSeconds: 1, encoding: { name: 'torque', cycleGenes: 1 } },
    ga: { generations, ...ga },
  });

/** Every generation's genomes (copies) and record, with the fake evaluator. */
function run(s: SearchStrategy, generations: number): { genomes: Float32Array[][]; records: GenerationRecord[] } {
  const genomes: Float32Array[][] = [],
    records: GenerationRecord[] = [];
  for (let g = 0; g < generations && !s.stopReason(); g++) {
    const cands = s.ask();
    genomes.push(cands.map((c) => c.genome.slice()));
    records.push(s.tell(cands.map((c) => c.known ?? fakeResult(c.genome))));
  }
  return { genomes, records };
}

const bits = (g: Float32Array) => Array.from(new Uint32Array(g.buffer, g.byteOffset, g.length));

describe('parents in the GA records', () => {
  it('the genomes are bit for bit those of the GA before parents were recorded', () => {
    // Computed at 87fedab (no parents kept) with the same configs and task, seeds 5 + k and the fake evaluator.
    const before: Record<number, string[]> = {
      0: ['24b34b9798a0aa04', '18b988ae58babbac', '8a4ea47ff1807f58', '076087a322203b4e', '076087a322203b4e', '308892e21c254053', '076087a322203b4e', '076087a322203b4e'], // prettier-ignore
      1: ['4f59c12124be4698', 'dac5625cf6a07dcc', 'f2f9f3f09a232979', 'ef6239eb7a6573aa', '26a51105b079d5eb', 'dfce5d97490fc3c5', 'd616ec332379393e', 'e77e661109780de0'], // prettier-ignore
      2: ['9b6e72ddfdc74ffd', '90132d0d6feee897', '71ec85c30a1c5851', '6a34720d313d0723', '1e94203f86468bff', 'e619917e74a85384', '0e3b832760e33381', 'b3fcec7afa664807'], // prettier-ignore
      3: ['8f508a3e78cebd64', '70503f789d9ba29d', 'ef6f823c7003d5d4', '362a6f7ba7956a73', 'ad9754afcbce1f4b', '02f92e234bcf2b1b', 'f1055d3d3431bff0', '8302c2a98e90b07e'], // prettier-ignore
    };
    const gas = [
      { population: 10, elitism: 2 },
      {
        population: 9,
        elitism: 1,
        selection: { kind: 'tournament', tournamentSize: 3 },
        crossover: { kind: 'uniform', rate: 0.7 },
        mutation: { kind: 'gaussian', rate: 0.2, sigma: 0.3 },
      },
      { population: 8, elitism: 0, selection: { kind: 'rank' }, crossover: { kind: 'two-point', rate: 1 } },
      { population: 12, elitism: 2, islands: { count: 3, migrateEvery: 2, migrants: 1 } },
    ];
    gas.forEach((ga, k) => {
      expect(run(createStrategy(config(ga), 5 + k), 8).records.map((r) => r.genomeHash)).toEqual(before[k]);
    });
  });

  it('generation 0 has none; an elite names its source, and is its genome', () => {
    const { genomes, records } = run(createStrategy(config({ population: 10, elitism: 3 }), 11), 6);
    expect(records[0].parents).toBeUndefined();
    for (let g = 1; g < records.length; g++) {
      const parents = records[g].parents!;
      expect(parents).toHaveLength(10);
      const sources = eliteIndices(records[g - 1].fitness, 3);
      for (let i = 0; i < 3; i++) {
        expect(records[g].elite[i]).toBe(true);
        expect(parents[i]).toEqual([sources[i]]);
        expect(bits(genomes[g][i])).toEqual(bits(genomes[g - 1][sources[i]]));
      }
      for (let i = 3; i < 10; i++) expect(parents[i]).toHaveLength(2);
    }
  });

  it('without crossover or mutation a child is its first parent; crossed, each gene is one of its parents', () => {
    const copies = run(
      createStrategy(config({ population: 9, elitism: 1, crossover: { rate: 0 }, mutation: { rate: 0 } }), 3),
      5,
    );
    for (let g = 1; g < 5; g++)
      copies.records[g].parents!.forEach((ps, i) =>
        expect(bits(copies.genomes[g][i])).toEqual(bits(copies.genomes[g - 1][ps[0]])),
      );

    const crossed = run(
      createStrategy(
        config({ population: 8, elitism: 0, crossover: { kind: 'uniform', rate: 1 }, mutation: { rate: 0 } }),
        4,
      ),
      5,
    );
    let fromSecond = 0;
    for (let g = 1; g < 5; g++) {
      const prev = crossed.genomes[g - 1];
      crossed.records[g].parents!.forEach(([a, b], i) => {
        const child = crossed.genomes[g][i];
        for (let k = 0; k < child.length; k++) {
          const fromA = Object.is(child[k], prev[a][k]);
          expect(fromA || Object.is(child[k], prev[b][k])).toBe(true);
          if (!fromA) fromSecond++;
        }
      });
      // Pairs: the second child is bred from the same two, starting as the other one.
      const ps = crossed.records[g].parents!;
      for (let i = 0; i + 1 < ps.length; i += 2) expect(ps[i + 1]).toEqual([ps[i][1], ps[i][0]]);
    }
    expect(fromSecond).toBeGreaterThan(0);
  });

  it('islands: parents are candidates of the whole previous generation, migrants named by their sender', () => {
    const K = 3,
      P = 5;
    const c = config(
      {
        population: K * P,
        elitism: 1,
        islands: { count: K, migrateEvery: 1, migrants: 2 },
        crossover: { rate: 0 },
        mutation: { rate: 0 },
      },
      6,
    );
    const { genomes, records } = run(createStrategy(c, 9), 6);
    let fromAnother = 0;
    for (let g = 1; g < records.length; g++) {
      records[g].parents!.forEach((ps, i) => {
        const island = Math.floor(i / P);
        for (const p of ps) expect(p).toBeLessThan(K * P);
        // No crossover, no mutation: every candidate is a copy of its first parent, wherever that was.
        expect(bits(genomes[g][i])).toEqual(bits(genomes[g - 1][ps[0]]));
        if (ps.some((p) => Math.floor(p / P) === (island + K - 1) % K)) fromAnother++;
        // Parents come from the island itself or the one that sends to it.
        for (const p of ps) expect([island, (island + K - 1) % K]).toContain(Math.floor(p / P));
      });
    }
    expect(fromAnother).toBeGreaterThan(0);
  });

  it('a run file keeps them, reads back, and a resumed run records the same; CMA-ES records none', async () => {
    const c = config({ population: 7, elitism: 2 }, 5);
    const whole = await runEvolution({ run: newRunFile(c, 2, meta), evaluate: fakeEvaluator() });
    const file = parseRunFile(serializeRunFile(whole), 'whole.json');
    expect(file.generations.slice(1).every((g) => g.parents?.length === 7)).toBe(true);
    expect(file.generations).toEqual(whole.generations);

    const part = await runEvolution({
      run: newRunFile({ ...c, ga: { ...c.ga, generations: 2 } }, 2, meta),
      evaluate: fakeEvaluator(),
    });
    const reread = parseRunFile(serializeRunFile(part), 'part.json');
    reread.config = c;
    const resumed = await runEvolution({ run: reread, evaluate: fakeEvaluator() });
    expect(resumed.generations.map((g) => g.parents)).toEqual(whole.generations.map((g) => g.parents));

    const cma = resolveRunConfig({
      task: { episodeSeconds: 1, encoding: { name: 'torque', cycleGenes: 1 } },
      ga: { strategy: 'cma-es', population: 6, generations: 3, elitism: 0 },
    });
    expect(run(createStrategy(cma, 1), 3).records.every((r) => r.parents === undefined)).toBe(true);
  });

  it('a file whose parents the log does not breed is refused by name; one without parents (older) passes', async () => {
    const c = config({ population: 6, elitism: 1 }, 4);
    const text = serializeRunFile(await runEvolution({ run: newRunFile(c, 3, meta), evaluate: fakeEvaluator() }));
    expect(consistencyProblems(parseRunFile(text, 'ok.json'))).toEqual([]);
    const older = parseRunFile(text, 'older.json');
    for (const g of older.generations) delete g.parents;
    expect(consistencyProblems(parseRunFile(serializeRunFile(older), 'older.json'))).toEqual([]);
    const forged = parseRunFile(text, 'forged.json');
    const p = forged.generations[2].parents!;
    p[4] = [p[4][0] === 0 ? 1 : 0, p[4][1]];
    expect(consistencyProblems(parseRunFile(serializeRunFile(forged), 'forged.json'))).toEqual([
      expect.stringMatching(/^generations\[2\]\.parents\[4\]: /),
    ]);
  });

  it('the evaluator is told every candidate parents before the results (what the page selection follows meanwhile)', async () => {
    const seen: (number[][] | undefined)[] = [];
    const evaluate: EvaluateFn = async (_task, genomes, _onResult, ctx) => {
      seen[ctx!.generation] = ctx!.parents;
      return genomes.map(fakeResult);
    };
    const whole = await runEvolution({ run: newRunFile(config({ population: 6, elitism: 2 }, 4), 5, meta), evaluate });
    expect(seen[0]).toBeUndefined();
    expect(seen.slice(1)).toEqual(whole.generations.slice(1).map((g) => g.parents));
  });
});
