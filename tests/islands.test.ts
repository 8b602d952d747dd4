/**
 * The island model without physics (fitness from tests/fixtures/ga-fake.ts): migration by the
 * recorded generation, identical runs whatever the order and timing of results, resume and
 * rebuild from the run file, and the config and run-file rules that come with it.
 */
import { describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { runEvolution, type EvaluateFn } from '../src/core/search/driver.ts';
import { hashFloats } from '../src/core/util/hash.ts';
import { IslandStrategy, islandSeed, migratesAfter } from '../src/core/search/ga/islands.ts';
import { createStrategy } from '../src/core/search/strategies.ts';
import { Strategy } from '../src/core/search/ga/strategy.ts';
import { newRunFile, parseRunFile, rebuildGeneration, serializeRunFile } from '../src/core/runfile/runfile.ts';
import { decodeGenome } from '../src/core/runfile/codec.ts';
import { ConfigError } from '../src/core/task.ts';
import { fakeEvaluator, fakeResult } from './fixtures/ga-fake.ts';

const meta = { engine: 'test-engine', createdAt: '2024-01-01T00:00:00.000Z' };
const K = 3,
  P = 6;
const config = (islands: object = {}, ga: object = {}) =>
  resolveRunConfig({
    task: { episodeSeconds: 1 },
    ga: {
      population: K * P,
      generations: 7,
      elitism: 1,
      islands: { count: K, migrateEvery: 2, migrants: 2, ...islands },
      ...ga,
    },
  });

/** Results delivered in a scrambled order after scrambled delays: a farm's worst case. */
function jitteryEvaluator(seed: number): EvaluateFn {
  let n = seed;
  const next = () => (n = (Math.imul(n, 1103515245) + 12345) >>> 0);
  return async (_task, genomes, onResult) => {
    const out = genomes.map(fakeResult);
    await Promise.all(
      out.map(
        (r, i) =>
          new Promise<void>((done) =>
            setTimeout(() => {
              onResult?.(i, r);
              done();
            }, next() % 5),
          ),
      ),
    );
    return out;
  };
}

const log = (gens: { fitness: number[]; genomeHash: string; stateHash: string[]; elite: boolean[] }[]) =>
  gens.map((g) => ({ f: g.fitness, h: g.genomeHash, s: g.stateHash, e: g.elite }));

describe('island model', () => {
  it('one island is exactly the plain GA', () => {
    const plain = resolveRunConfig({ task: { episodeSeconds: 1 }, ga: { population: 8 } });
    expect(createStrategy(plain, 4)).toBeInstanceOf(Strategy);
    expect(createStrategy(config(), 4)).toBeInstanceOf(IslandStrategy);
  });

  it('each island starts from its own seed stream', () => {
    // Random genomes (the torque encoding: the default preset's seed genome is a balance one).
    const { init: _, ...ga } = config().ga;
    const random = resolveRunConfig({ task: { episodeSeconds: 1, encoding: { name: 'torque', cycleGenes: 1 } }, ga });
    expect(random.ga.init).toBeUndefined();
    const first = new IslandStrategy(random, 21).ask().map((c) => hashFloats(c.genome));
    expect(new Set(first).size).toBe(K * P);
    // Around the preset's seed genome: every island's candidate 0 is that genome, and each island
    // draws its own noise around it (no other two candidates alike).
    const seeded = config();
    const init = seeded.ga.init!;
    expect(init).toBeDefined();
    const around = new IslandStrategy(seeded, 21).ask().map((c) => hashFloats(c.genome));
    for (let k = 0; k < K; k++) expect(around[k * P]).toBe(hashFloats(decodeGenome(init.genome)));
    expect(new Set(around).size).toBe(K * P - (K - 1));
    expect(islandSeed(21, 0)).toBe(21);
    expect(new Set([0, 1, 2].map((k) => islandSeed(21, k))).size).toBe(3);
  });

  it('at a migration the best of island k-1 replace the worst of island k before breeding', () => {
    const cfg = config({ migrateEvery: 1, migrants: 1 }, { elitism: 1 });
    const s = new IslandStrategy(cfg, 3);
    const gen0 = s.ask().map((c) => c.genome);
    const results = gen0.map(fakeResult);
    s.tell(results);
    expect(migratesAfter(cfg, 0)).toBe(true);
    const next = s.ask();
    for (let k = 0; k < K; k++) {
      const from = (k + K - 1) % K;
      const best = (isl: number) => {
        let b = isl * P;
        for (let i = isl * P; i < isl * P + P; i++) if (results[i].fitness > results[b].fitness) b = i;
        return b;
      };
      // The island's elite is the best of its own candidates and the migrant it received.
      const own = best(k),
        migrant = best(from);
      const expected = results[migrant].fitness > results[own].fitness ? migrant : own;
      expect(next[k * P].elite).toBe(true);
      expect(hashFloats(next[k * P].genome)).toBe(hashFloats(gen0[expected]));
      expect(next[k * P].known).toEqual(results[expected]);
    }
  });

  it("without a migration no island sees another island's genomes", () => {
    const cfg = config({ migrateEvery: 100 });
    const s = new IslandStrategy(cfg, 3);
    const gen0 = s.ask().map((c) => c.genome);
    s.tell(gen0.map(fakeResult));
    const next = s.ask();
    for (let k = 0; k < K; k++) {
      const own = new Set(gen0.slice(k * P, k * P + P).map(hashFloats));
      expect(own.has(hashFloats(next[k * P].genome))).toBe(true);
    }
  });

  it('the same run whatever order and timing the results arrive in', async () => {
    const a = await runEvolution({ run: newRunFile(config(), 8, meta), evaluate: fakeEvaluator() });
    const b = await runEvolution({ run: newRunFile(config(), 8, meta), evaluate: jitteryEvaluator(1) });
    const c = await runEvolution({ run: newRunFile(config(), 8, meta), evaluate: jitteryEvaluator(99) });
    expect(log(b.generations)).toEqual(log(a.generations));
    expect(log(c.generations)).toEqual(log(a.generations));
    // Elites of every island are reused, never re-simulated.
    expect(a.generations.slice(1).every((g) => g.reused === K)).toBe(true);
  });

  it('a run stopped and resumed from its file is the uninterrupted run; every generation rebuilds from the file', async () => {
    const whole = await runEvolution({ run: newRunFile(config(), 8, meta), evaluate: fakeEvaluator() });
    const short = config();
    short.ga.generations = 3;
    const part = await runEvolution({ run: newRunFile(short, 8, meta), evaluate: fakeEvaluator() });
    const reread = parseRunFile(serializeRunFile(part), 'part.json');
    reread.config.ga.generations = 7;
    const resumed = await runEvolution({ run: reread, evaluate: jitteryEvaluator(5) });
    expect(log(resumed.generations)).toEqual(log(whole.generations));
    const file = parseRunFile(serializeRunFile(whole), 'whole.json');
    for (let g = 0; g < file.generations.length; g++) {
      const genomes = rebuildGeneration(file, g).map((c) => c.genome);
      genomes.forEach((x, i) => expect(fakeResult(x).fitness).toBe(file.generations[g].fitness[i]));
    }
    expect(file.config.ga.islands).toEqual({ count: K, migrateEvery: 2, migrants: 2 });
  });

  it('config rules name the field: population shared evenly, elitism, tournament and migrants per island', () => {
    const msg = (ga: object) => {
      try {
        resolveRunConfig({ ga });
        return '';
      } catch (e) {
        expect(e).toBeInstanceOf(ConfigError);
        return (e as Error).message;
      }
    };
    expect(msg({ population: 10, islands: { count: 3 } })).toMatch(
      /^ga\.islands\.count: 3 islands cannot share a population of 10/,
    );
    expect(msg({ population: 8, elitism: 4, islands: { count: 2 } })).toMatch(
      /^ga\.elitism: must be less than the population of one island \(4 = population \/ islands\.count\)/,
    );
    expect(
      msg({ population: 8, elitism: 1, selection: { kind: 'tournament', tournamentSize: 5 }, islands: { count: 2 } }),
    ).toMatch(/^ga\.selection\.tournamentSize: must be at most the population of one island/);
    expect(msg({ population: 8, elitism: 1, islands: { count: 2, migrants: 4 } })).toMatch(
      /^ga\.islands\.migrants: must be less than the population of one island/,
    );
    expect(msg({ population: 8, islands: { count: 2, migrateEvery: 0 } })).toMatch(/^ga\.islands\.migrateEvery/);
    expect(msg({ population: 8, strategy: 'cma-es', islands: { count: 2 } })).toMatch(
      /^ga\.islands\.count: the island model runs the GA; cma-es keeps one population/,
    );
  });

  it('a run file whose elite flags do not follow the islands is refused, naming the slot', async () => {
    const run = await runEvolution({
      run: newRunFile(config({}, { generations: 2 }), 8, meta),
      evaluate: fakeEvaluator(),
    });
    const bad = JSON.parse(serializeRunFile(run));
    bad.generations[1].elite[P] = false;
    expect(() => parseRunFile(JSON.stringify(bad), 'x.json')).toThrow(
      `x.json: generations[1].elite[${P}]: expected true; the first 1 candidates of each island (config.ga.elitism) are the elites`,
    );
  });
});
