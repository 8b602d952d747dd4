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
import { runEvolution } from '../src/core/search/driver.ts';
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
    // Computed at 87fedab (no parents kept) with the same configs, seeds 5 + k and the fake evaluator.
    const before: Record<number, string[]> = {
      0: ['87a50e6c4134de0b', '032a050cdff4fe27', '11bd79471d9ed427', 'cff171abce2de888', '29ec65bff2a84cba', 'f148cb8c0d71dbca', '16fc5fb78245f67d', '228f2a24466ed65c'], // prettier-ignore
      1: ['27d74565baabeb58', 'd6e56f19aa4ffa99', 'c83f2b0c790e16b7', 'ba8baf098d487ebb', 'a44838ba732c7b73', '9975a3ad2679efef', 'd9c936ddf8c58d0f', '901b3a2e78e3f4fa'], // prettier-ignore
      2: ['7395dd0470867fca', '913da0e86a0da977', '3ad840ebe44e93a0', '50e031a3f66ab10c', 'c9deb97a5019d7d7', '07e2636895f90afc', '7f7b11ae4d9eca2f', '3a964b093ce44e77'], // prettier-ignore
      3: ['a1f9d6931840975a', '01413c9551d1a49b', '2565b07d4b1393ba', '39a5f184a99600e6', '734e29fcba26323b', '4747fc9b4aa591aa', '7162716d882b2f27', '2e28b32fd8b0803f'], // prettier-ignore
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
      // The default task (its seeded initial population), as the hashes were computed.
      const c = resolveRunConfig({ task: { episodeSeconds: 1 }, ga: { generations: 8, ...ga } });
      expect(run(createStrategy(c, 5 + k), 8).records.map((r) => r.genomeHash)).toEqual(before[k]);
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
});
