import { beforeAll, describe, expect, it } from 'vitest';
import { defaultCmaEsConfig, resolveRunConfig } from '../src/core/search/config.ts';
import { runEvolution } from '../src/core/search/driver.ts';
import {
  newRunFile,
  parseRunFile,
  rebuildGeneration,
  rebuildGenome,
  RunFileError,
  serializeRunFile,
  validateRunFile,
  RUN_FORMAT,
  RUN_VERSION,
  type RunFile,
} from '../src/core/runfile/runfile.ts';
import { APP_NAME, APP_VERSION } from '../src/core/version.ts';
import { fakeEvaluator } from './fixtures/ga-fake.ts';

let run: RunFile;
let text: string;

beforeAll(async () => {
  const config = resolveRunConfig({
    task: { episodeSeconds: 1, encoding: { name: 'torque' } },
    ga: { population: 8, generations: 5, elitism: 2 },
  });
  run = await runEvolution({
    run: newRunFile(config, 42, { engine: 'engine@1', createdAt: '2024-05-01T12:00:00.000Z' }),
    evaluate: fakeEvaluator(),
  });
  text = serializeRunFile(run);
});

/** A fresh parsed copy to break. */
const copy = (): any => JSON.parse(text);
const messageOf = (f: () => unknown): string => {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(RunFileError);
    return (e as Error).message;
  }
  throw new Error('expected a RunFileError');
};
const parseBroken = (x: unknown, source?: string) => messageOf(() => parseRunFile(JSON.stringify(x), source));

describe('run file v1: writing', () => {
  it('has the top-level fields of the format', () => {
    expect(run.format).toBe(RUN_FORMAT);
    expect(run.version).toBe(RUN_VERSION);
    expect(run.app).toEqual({ name: APP_NAME, version: APP_VERSION });
    expect(run.engine).toBe('engine@1');
    expect(run.seed).toBe(42);
    expect(run.generations.map((g) => g.index)).toEqual([0, 1, 2, 3, 4]);
    expect(run.generations[2].fitness.length).toBe(8);
    const keys = Object.keys(copy());
    expect(keys).toEqual([
      'format',
      'version',
      'app',
      'engine',
      'createdAt',
      'config',
      'seed',
      'status',
      'stopReason',
      'generations',
      'best',
    ]);
  });

  it('is compact: one line for the header, one per generation and per best genome', () => {
    const lines = text.trimEnd().split('\n');
    expect(lines.length).toBe(1 + 1 + run.generations.length + 1 + run.best.length + 1);
    expect(text).not.toContain('  ');
  });

  it('round-trips exactly, float64 values included', () => {
    const back = parseRunFile(text);
    expect(back).toEqual(run);
    expect(serializeRunFile(back)).toBe(text);
    const mean = run.generations[3].stats.mean;
    expect(back.generations[3].stats.mean).toBe(mean);
  });

  it('refuses to write values JSON cannot hold', () => {
    const bad = structuredClone(run);
    bad.generations[1].stats.std = NaN;
    expect(() => serializeRunFile(bad)).toThrow(/generations\[1\].*NaN cannot be stored/);
  });

  it('newRunFile validates config and seed', () => {
    expect(() =>
      newRunFile({ ...run.config, ga: { ...run.config.ga, population: 0 } }, 1, { engine: 'e', createdAt: 'now' }),
    ).toThrow('config.ga.population');
    expect(() => newRunFile(run.config, -1, { engine: 'e', createdAt: 'now' })).toThrow(
      'seed: expected an integer >= 0',
    );
  });
});

describe('run file v1: reading bad files', () => {
  it('invalid JSON: says so, with line and column', () => {
    const m = messageOf(() => parseRunFile('{"format": "ragdoll-ga-run",\n "version": 1,, }', 'a.json'));
    expect(m).toMatch(/^a\.json: not valid JSON at line 2 column 15 \(/);
  });

  it('a truncated file is called truncated', () => {
    for (const cut of [text.length - 10, Math.floor(text.length / 2), 30]) {
      expect(messageOf(() => parseRunFile(text.slice(0, cut), 'run.json'))).toMatch(
        /^run\.json: not valid JSON: .*the file looks truncated/,
      );
    }
    expect(messageOf(() => parseRunFile('   ', 'run.json'))).toBe('run.json: the file is empty');
  });

  it('a JSON value that is not a run file', () => {
    expect(parseBroken([1, 2], 'x.json')).toBe(
      'x.json: expected a JSON object at the top level, got an array; this is not a ragdoll-ga run file',
    );
    expect(parseBroken({ hello: 1 })).toBe('format: missing; this is not a ragdoll-ga run file');
    expect(parseBroken({ ...copy(), format: 'other-app' })).toBe(
      'format: expected "ragdoll-ga-run", got "other-app"; this is not a ragdoll-ga run file',
    );
  });

  it('a newer version is refused clearly', () => {
    const next = RUN_VERSION + 1;
    expect(parseBroken({ ...copy(), version: next }, 'new.json')).toBe(
      `new.json: run file version ${next} is newer than this app supports (${RUN_VERSION}); update ragdoll-ga`,
    );
    expect(parseBroken({ ...copy(), version: '1' })).toBe(
      `version: expected a whole number from 1 to ${RUN_VERSION}, got "1"`,
    );
    expect(parseBroken({ ...copy(), version: 0 })).toBe(
      `version: expected a whole number from 1 to ${RUN_VERSION}, got 0`,
    );
  });

  it('a version 1 file (from before ga.strategy) reads as a GA run, upgraded, and rebuilds', () => {
    const old = copy();
    old.version = 1;
    delete old.config.ga.strategy;
    delete old.config.ga.cmaes;
    const r = parseRunFile(JSON.stringify(old), 'v1.json');
    expect(r.version).toBe(RUN_VERSION);
    expect(r.config.ga.strategy).toBe('ga');
    expect(r.config.ga.cmaes).toEqual(defaultCmaEsConfig());
    expect(r.config).toEqual(run.config);
    for (const g of [0, 4]) expect(rebuildGeneration(r, g)).toEqual(rebuildGeneration(run, g));
  });

  it('a version 2 file (before gait reports) reads without them; a v3 best gait report round-trips and is checked', () => {
    const old = copy();
    old.version = 2;
    for (const g of old.generations) delete g.bestGait;
    const r = parseRunFile(JSON.stringify(old), 'v2.json');
    expect(r.version).toBe(RUN_VERSION);
    expect(r.generations.every((g) => g.bestGait === undefined)).toBe(true);
    for (const g of [0, 4]) expect(rebuildGeneration(r, g)).toEqual(rebuildGeneration(run, g));
    const withGait = copy();
    withGait.generations[1].bestGait = {
      distance: 5.25,
      upright: true,
      fallSeconds: null,
      steps: 12,
      flight: 0.01,
      seconds: 11,
    };
    expect(parseRunFile(serializeRunFile(validateRunFile(withGait))).generations[1].bestGait).toEqual(
      withGait.generations[1].bestGait,
    );
    withGait.generations[1].bestGait.steps = -1;
    expect(parseBroken(withGait)).toContain('generations[1].bestGait.steps');
  });

  it('missing and ill-typed fields name their path', () => {
    const a = copy();
    a.generations[3].fitness[7] = 'high';
    expect(parseBroken(a, 'r.json')).toBe(
      'r.json: generations[3].fitness[7]: Invalid input: expected number, received string',
    );
    const b = copy();
    delete b.seed;
    expect(parseBroken(b)).toBe('seed: Invalid input: expected number, received undefined');
    const c = copy();
    c.config.ga.population = -3;
    expect(parseBroken(c)).toContain('config.ga.population: Too small: expected number to be >=2');
    const d = copy();
    d.generations[0].stats.best = null; // what JSON makes of NaN
    expect(parseBroken(d)).toBe('generations[0].stats.best: Invalid input: expected number, received null');
    const e = copy();
    e.generations[1].extra = 1;
    expect(parseBroken(e)).toBe('generations[1]: Unrecognized key: "extra"');
    const f = copy();
    f.generations[2].fitness[0] = 1e999; // JSON reads this as Infinity
    expect(messageOf(() => parseRunFile(JSON.stringify(f).replace(/"fitness":\[null/, '"fitness":[1e999')))).toContain(
      'generations[2].fitness[0]',
    );
    const g = copy();
    g.status = 'paused';
    expect(parseBroken(g)).toContain('status: Invalid option');
  });

  it('NaN in a parsed value (e.g. from storage) is refused', () => {
    const a = copy();
    a.generations[1].fitness[2] = NaN;
    expect(messageOf(() => validateRunFile(a, 'db'))).toContain(
      'db: generations[1].fitness[2]: Invalid input: expected number, received NaN',
    );
  });

  it('generations out of order', () => {
    const a = copy();
    [a.generations[1], a.generations[2]] = [a.generations[2], a.generations[1]];
    const m = parseBroken(a);
    expect(m).toContain('generations[1].index: expected 1 (generations are numbered 0, 1, 2, ... in order), got 2');
    expect(m).toContain('generations[2].index: expected 2');
  });

  it('array lengths that do not match the population', () => {
    const a = copy();
    a.generations[2].fitness.pop();
    a.generations[4].stateHash.push('x');
    a.generations[1].terms.reach.pop();
    const m = parseBroken(a);
    expect(m).toContain('generations[2].fitness: has 7 entries, expected 8 (config.ga.population)');
    expect(m).toContain('generations[4].stateHash: has 9 entries, expected 8');
    expect(m).toContain('generations[1].terms.reach: has 7 entries, expected 8');
  });

  it('elite flags, terms and counts that cannot come from this config', () => {
    const a = copy();
    a.generations[0].elite[0] = true;
    a.generations[2].elite[1] = false;
    let m = parseBroken(a);
    expect(m).toContain('generations[0].elite[0]: expected false; generation 0 has no elites');
    expect(m).toContain(
      'generations[2].elite[1]: expected true; the first 2 candidates (config.ga.elitism) are the elites',
    );
    const b = copy();
    b.generations[1].terms.headHeight = b.generations[1].terms.reach;
    delete b.generations[1].terms.reach;
    b.generations[3].reused = 5;
    m = parseBroken(b);
    expect(m).toContain('generations[1].terms.reach: missing');
    expect(m).toContain('generations[1].terms.headHeight: not a term of this task');
    expect(m).toContain('generations[3]: evaluated (6) + reused (5) must equal the population (8)');
  });

  it('more generations than the config allows', () => {
    const a = copy();
    a.config.ga.generations = 3;
    expect(parseBroken(a)).toContain('generations: 5 generations recorded, but config.ga.generations is 3');
  });

  it('best genomes that do not decode or do not match the log', () => {
    const a = copy();
    a.best[0].genome = a.best[0].genome.slice(0, -16);
    expect(parseBroken(a)).toBe('best[0].genome: 3057 floats, the task needs 3060');
    a.best[0].genome = a.best[0].genome.slice(0, -4);
    expect(parseBroken(a)).toBe('best[0].genome: 12225 bytes is not a whole number of float32 values');
    const b = copy();
    b.best[1].genome = '#' + b.best[1].genome.slice(1);
    expect(parseBroken(b)).toContain('best[1].genome: invalid base64 character "#" at offset 0');
    const c = copy();
    c.best[0].fitness = 0.123;
    expect(parseBroken(c)).toMatch(/best\[0\]\.fitness: 0\.123 differs from generations\[\d+\]\.fitness\[\d+\]/);
    const d = copy();
    d.best[0].generation = 9;
    expect(parseBroken(d)).toContain('best[0].generation: 9 is not a recorded generation (0..4)');
  });

  it('lists at most 20 problems', () => {
    const a = copy();
    a.generations[0].fitness = a.generations[0].fitness.map(() => 'x');
    a.generations[1].fitness = a.generations[1].fitness.map(() => 'x');
    a.generations[2].fitness = a.generations[2].fitness.map(() => 'x');
    const lines = parseBroken(a).split('\n');
    expect(lines.length).toBe(21);
    expect(lines[20]).toBe('... and 4 more problems');
  });

  it('reading does not modify the input', () => {
    const a = copy();
    const before = JSON.stringify(a);
    validateRunFile(a);
    a.generations[0].fitness[0] = 'bad';
    const snapshot = JSON.stringify(a);
    expect(() => validateRunFile(a)).toThrow(RunFileError);
    expect(JSON.stringify(a)).toBe(snapshot);
    expect(before).not.toBe(snapshot);
  });
});

describe('rebuildGeneration', () => {
  it('rebuilds every generation without physics, hash-checked', () => {
    const back = parseRunFile(text);
    for (let g = 0; g < back.generations.length; g++) {
      const cands = rebuildGeneration(back, g);
      expect(cands.length).toBe(8);
      expect(cands.map((c) => c.elite)).toEqual(back.generations[g].elite);
    }
    const elite = rebuildGeneration(back, 3)[0];
    expect(elite.known?.fitness).toBe(back.generations[3].fitness[0]);
    expect(rebuildGenome(back, 3, 0)).toEqual(elite.genome);
  });

  it('a tampered log fails at the generation that no longer matches', () => {
    const a = parseRunFile(text);
    a.generations[1].fitness[5] = 0.999;
    expect(() => rebuildGeneration(a, 1)).not.toThrow();
    expect(() => rebuildGeneration(a, 4)).toThrow(
      /^generations\[2\]\.genomeHash: generation 2: rebuilt genomes hash to [0-9a-f]{16} but the run recorded/,
    );
    const b = parseRunFile(text);
    b.generations[3].genomeHash = '0000000000000000';
    expect(() => rebuildGeneration(b, 3)).toThrow('generations[3].genomeHash');
    const c = parseRunFile(text);
    c.seed = 43;
    expect(() => rebuildGeneration(c, 0)).toThrow('generations[0].genomeHash');
  });

  it('refuses generations and candidates that are not in the run', () => {
    expect(() => rebuildGeneration(run, 5)).toThrow('generation 5 is not in this run (it has 5 generations: 0..4)');
    expect(() => rebuildGeneration(run, -1)).toThrow(RunFileError);
    expect(() => rebuildGenome(run, 1, 8)).toThrow('candidate 8 is not in generation 1 (population 8: 0..7)');
  });
});
