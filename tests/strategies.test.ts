// The contract every search strategy in STRATEGIES keeps, run over each entry; then what is
// particular to CMA-ES as a strategy (clamping, no elites, run files, replay with real physics).
import { describe, expect, it } from 'vitest';
import { covarianceKind, FULL_COVARIANCE_MAX_DIM } from '../src/core/search/cma-es/strategy.ts';
import { genomeLength } from '../src/core/control/encodings.ts';
import { hashGenomes } from '../src/core/search/ga/breed.ts';
import { resolveRunConfig, STRATEGY_NAMES, type RunConfig, type StrategyName } from '../src/core/search/config.ts';
import { runEvolution } from '../src/core/search/driver.ts';
import type { CandidateResult, GenerationRecord } from '../src/core/search/types.ts';
import { hashFloats } from '../src/core/util/hash.ts';
import { newRunFile, parseRunFile, rebuildGeneration, serializeRunFile } from '../src/core/runfile/index.ts';
import { GenerationMismatchError, type SearchStrategy } from '../src/core/search/search.ts';
import { createStrategy, eliteCount, resumeStrategy, STRATEGIES } from '../src/core/search/strategies.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { fakeEvaluator, fakeResult } from './fixtures/ga-fake.ts';

let engine: Engine;

/** Torque encoding, 1 s: 60 genes × 51 = 3060 floats (CMA-ES: diagonal covariance). */
const large = (strategy: StrategyName, ga: object = {}): RunConfig =>
  resolveRunConfig({
    task: { episodeSeconds: 1, encoding: { name: 'torque' } },
    ga: { strategy, population: 10, generations: 8, elitism: 2, ...ga },
  });
/** One repeated gene: 51 floats (CMA-ES: full covariance). */
const small = (strategy: StrategyName, ga: object = {}): RunConfig =>
  resolveRunConfig({
    task: { episodeSeconds: 1, encoding: { name: 'torque', cycleGenes: 1 } },
    ga: { strategy, population: 12, generations: 8, elitism: 2, ...ga },
  });

const result = (fitness: number, hash = 'h'): CandidateResult => ({
  fitness,
  terms: { reach: fitness },
  stateHash: hash,
  steps: 60,
  flags: { nonFinite: false, outOfArena: false },
});

/** Runs a strategy with `fitness` (elites get their known result, as the driver does); every generation's genomes are kept. */
function drive(s: SearchStrategy, generations: number, fitness: (g: Float32Array) => CandidateResult = fakeResult) {
  const records: GenerationRecord[] = [];
  const genomes: Float32Array[][] = [];
  for (let i = 0; i < generations && !s.stopReason(); i++) {
    const cands = s.ask();
    genomes.push(cands.map((c) => c.genome.slice()));
    records.push(s.tell(cands.map((c) => c.known ?? fitness(c.genome))));
  }
  return { records, genomes };
}

function expectInBox(genomes: readonly Float32Array[]): void {
  for (const g of genomes) {
    for (let i = 0; i < g.length; i++) {
      if (!(g[i] >= -1 && g[i] <= 1)) throw new Error(`gene ${i} is ${g[i]}, outside [-1, 1]`);
    }
  }
}

describe.each(STRATEGY_NAMES.map((name) => [name]))('strategy contract: %s', (name) => {
  it('is registered under its name, and the name picks its own search', () => {
    expect(STRATEGIES[name].name).toBe(name);
    const s = createStrategy(large(name), 1);
    expect([s.config.ga.strategy, s.seed, s.generation]).toEqual([name, 1, 0]);
    // Same config and seed under every other name: another first generation (not an alias).
    for (const other of STRATEGY_NAMES.filter((n) => n !== name))
      expect(createStrategy(large(other), 1).genomeHash()).not.toBe(s.genomeHash());
  });

  for (const [label, make] of [
    ['3060 genes', large],
    ['51 genes', small],
  ] as const) {
    it(`${label}: ask() returns the population, genomes of the task's length, in [-1, 1], every generation`, () => {
      const c = make(name);
      const s = createStrategy(c, 3);
      expect(s.generation).toBe(0);
      expect(s.ask()).toBe(s.ask());
      const { genomes } = drive(s, 8);
      expect(genomes.length).toBe(8);
      for (const gen of genomes) {
        expect(gen.length).toBe(c.ga.population);
        for (const g of gen) expect(g.length).toBe(genomeLength(c.task));
        expectInBox(gen);
      }
      expect(s.generation).toBe(8);
    });

    it(`${label}: deterministic from the seed; another seed gives another run`, () => {
      const c = make(name);
      const a = drive(createStrategy(c, 11), 6),
        b = drive(createStrategy(c, 11), 6),
        other = drive(createStrategy(c, 12), 6);
      expect(a.records).toEqual(b.records);
      expect(a.genomes.map(hashGenomes)).toEqual(b.genomes.map(hashGenomes));
      expect(a.records.map((r) => r.genomeHash)).not.toEqual(other.records.map((r) => r.genomeHash));
    });

    it(`${label}: resumed from the log at any generation, it rebuilds the genomes bit for bit and continues identically`, () => {
      const c = make(name);
      const full = drive(createStrategy(c, 21), 8);
      for (const k of [0, 1, 4, 7]) {
        const resumed = resumeStrategy(c, 21, full.records.slice(0, k));
        expect(resumed.generation).toBe(k);
        const rebuilt = resumed.ask().map((x) => x.genome);
        expect(rebuilt.map(hashFloats)).toEqual(full.genomes[k].map(hashFloats));
        expect(rebuilt).toEqual(full.genomes[k]);
        const rest = drive(resumed, 8 - k);
        expect(rest.records).toEqual(full.records.slice(k));
      }
    });
  }

  it('never emits NaN or a gene outside [-1, 1], whatever the fitness says', () => {
    // Fitness that drives every gene to the +1 bound, all-equal fitness, and wildly spread fitness.
    const toCorner = (g: Float32Array) => {
      let s = 0;
      for (const x of g) s += x;
      return result(1e6 + s);
    };
    const flat = () => result(0);
    const wild = (g: Float32Array) => result(g[0] > 0 ? 1e300 : 1e-300);
    for (const f of [toCorner, flat, wild]) {
      for (const make of [small, large]) {
        const s = createStrategy(make(name, { generations: 40 }), 5);
        const { genomes } = drive(s, 40, f);
        for (const gen of genomes) expectInBox(gen);
      }
    }
  });

  it('tell() refuses a wrong count or a negative fitness and changes nothing', () => {
    const s = createStrategy(small(name), 2);
    const before = s.genomeHash();
    const n = s.ask().length;
    expect(() => s.tell([])).toThrow(`generation 0: expected ${n} results (one per candidate), got 0`);
    expect(() => s.tell(s.ask().map((_, i) => result(i === 3 ? -1 : 0.5)))).toThrow(
      'generation 0, candidate 3: fitness -1 is negative',
    );
    expect(s.generation).toBe(0);
    expect(s.genomeHash()).toBe(before);
  });

  it('stops at the generation count, the target fitness and on stagnation', () => {
    expect(drive(createStrategy(small(name, { generations: 3 }), 1), 10).records.length).toBe(3);
    const target = createStrategy(small(name, { stop: { targetFitness: 0.5 } }), 1);
    drive(target, 10, () => result(0.7));
    expect(target.generation).toBe(1);
    expect(target.stopReason()).toBe('target');
    const stale = createStrategy(small(name, { generations: 50, stop: { stagnation: 3 } }), 1);
    drive(stale, 50, () => result(0.2));
    expect(stale.generation).toBe(4);
    expect(stale.stopReason()).toBe('stagnation');
  });

  it('a log from another seed is refused at its first generation', () => {
    const c = small(name);
    const { records } = drive(createStrategy(c, 21), 3);
    let err: unknown;
    try {
      resumeStrategy(c, 22, records);
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(GenerationMismatchError);
    expect((err as Error).message).toMatch(/^generation 0: rebuilt genomes hash to [0-9a-f]{16} but the run recorded/);
  });

  it('a run file written by the driver reads back and rebuilds every generation the evaluator saw', async () => {
    const log: Float32Array[][] = [];
    const run = await runEvolution({
      run: newRunFile(large(name, { generations: 5 }), 9, { engine: 'e', createdAt: '2024-01-01T00:00:00.000Z' }),
      evaluate: fakeEvaluator(log),
    });
    const reread = parseRunFile(serializeRunFile(run), 'run.json');
    expect(reread.config.ga.strategy).toBe(name);
    const elites = eliteCount(reread.config);
    for (let g = 0; g < 5; g++) {
      const rebuilt = rebuildGeneration(reread, g);
      const simulated = rebuilt.filter((x) => x.known === null).map((x) => x.genome);
      expect(simulated).toEqual(log[g]);
      expect(reread.generations[g].reused).toBe(g === 0 ? 0 : elites);
    }
  });
});

describe('CMA-ES as a strategy', () => {
  it('has no elites; its settings and the GA-only ones are independent', () => {
    expect(eliteCount(large('cma-es'))).toBe(0);
    expect(eliteCount(large('ga'))).toBe(2);
    const s = createStrategy(large('cma-es'), 1);
    const { records } = drive(s, 3);
    expect(records.map((r) => r.reused)).toEqual([0, 0, 0]);
    expect(records.every((r) => r.elite.every((e) => !e))).toBe(true);
  });

  it('uses a full covariance up to FULL_COVARIANCE_MAX_DIM genes, diagonal above, unless told', () => {
    expect(genomeLength(small('cma-es').task)).toBeLessThanOrEqual(FULL_COVARIANCE_MAX_DIM);
    expect(covarianceKind(small('cma-es'))).toBe('full');
    expect(covarianceKind(large('cma-es'))).toBe('diagonal');
    expect(covarianceKind(large('cma-es', { cmaes: { covariance: 'full' } }))).toBe('full');
    expect(covarianceKind(small('cma-es', { cmaes: { covariance: 'diagonal' } }))).toBe('diagonal');
  });

  it('generation 0 is spread around genome 0 with the configured sigma', () => {
    for (const sigma of [0.1, 0.3]) {
      const genes = createStrategy(large('cma-es', { cmaes: { sigma } }), 4)
        .ask()
        .flatMap((c) => [...c.genome]);
      const mean = genes.reduce((a, b) => a + b, 0) / genes.length;
      const std = Math.sqrt(genes.reduce((a, b) => a + (b - mean) * (b - mean), 0) / genes.length);
      expect(Math.abs(mean)).toBeLessThan(0.01);
      expect(Math.abs(std / sigma - 1)).toBeLessThan(0.02);
    }
  });

  it('climbs: on the fake objective (optimum: every gene at the +1 bound) the clamped samples converge to the corner', () => {
    const { records, genomes } = drive(createStrategy(small('cma-es', { generations: 120 }), 5), 120);
    expect(records[59].stats.mean).toBeGreaterThan(records[0].stats.mean + 0.3);
    const last = genomes[119].flatMap((g) => [...g]);
    expect(last.reduce((a, b) => a + b, 0) / last.length).toBeGreaterThan(0.9);
  });

  it('its config is validated with the field named', () => {
    expect(() => resolveRunConfig({ ga: { strategy: 'pso' } })).toThrow(
      /ga\.strategy: Invalid option: expected one of "ga"\|"cma-es"/,
    );
    expect(() => resolveRunConfig({ ga: { cmaes: { sigma: 0 } } })).toThrow(/ga\.cmaes\.sigma: Too small/);
    expect(() => resolveRunConfig({ ga: { cmaes: { covariance: 'dense' } } })).toThrow(/ga\.cmaes\.covariance/);
  });

  it('with real physics: a run file of a CMA-ES run replays every candidate bit for bit', async () => {
    engine = await loadEngine();
    const config = resolveRunConfig({
      task: { preset: 'reach', episodeSeconds: 1 },
      ga: { strategy: 'cma-es', population: 4, generations: 2 },
    });
    const run = await runEvolution({
      run: newRunFile(config, 3, { engine: engine.id, createdAt: '2025-06-01T12:00:00.000Z' }),
      evaluate: async (task, genomes) => genomes.map((g) => evaluate(g, task, engine)),
    });
    const reread = parseRunFile(serializeRunFile(run));
    for (let g = 0; g < 2; g++) {
      const rebuilt = rebuildGeneration(reread, g);
      rebuilt.forEach((c, i) => {
        const r = evaluate(c.genome, reread.config.task, engine);
        expect(r.fitness).toBe(reread.generations[g].fitness[i]);
        expect(r.stateHash).toBe(reread.generations[g].stateHash[i]);
      });
    }
  });
});
