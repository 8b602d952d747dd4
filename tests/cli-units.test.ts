/** The CLI's pure parts: argument parsing, the progress display, the atomic file store. */
import { existsSync, mkdirSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { flagOverrides, parseCommand, parseFlags, UsageError } from '../src/cli/args.ts';
import { ProgressDisplay } from '../src/cli/progress.ts';
import { createFileExclusive, defaultRunPath, writeFileAtomic } from '../src/cli/store.ts';
import type { GenerationRecord } from '../src/core/search/types.ts';
import { tempDir } from './cli-helper.ts';

describe('argument parsing', () => {
  it('turns flags into run-config overrides, later repeats winning', () => {
    const flags = parseFlags([
      '--population',
      '8',
      '--task=stand',
      '--sigma',
      '0.1',
      '--stagnation',
      'none',
      '--population',
      '6',
      '--quiet',
    ]);
    expect(flagOverrides(flags)).toEqual({
      ga: { population: 6, mutation: { sigma: 0.1 }, stop: { stagnation: null } },
      task: { preset: 'stand' },
    });
    expect(flags.get('quiet')).toBe(true);
  });

  it('accepts a negative number as a value (validation refuses it later, naming the field)', () => {
    expect(flagOverrides(parseFlags(['--population', '-3']))).toEqual({ ga: { population: -3 } });
  });

  it('names the flag in every usage error', () => {
    const msg = (argv: string[]) => {
      try {
        parseCommand(argv);
        return null;
      } catch (e) {
        expect(e).toBeInstanceOf(UsageError);
        return (e as Error).message;
      }
    };
    expect(msg(['--popsize', '3'])).toBe('unknown flag --popsize (see --help)');
    expect(msg(['--quiet=yes'])).toBe('--quiet takes no value');
    expect(msg(['--seed', '--quiet'])).toBe('--seed needs a value (n)');
    expect(msg(['--seed', '1.5'])).toBe('--seed: must be a whole number from 0 to 4294967295, got 1.5');
    expect(msg(['--workers', '0'])).toBe('--workers: expected a whole number >= 1, got 0');
    expect(msg(['--replay', 'f.json', '--generation', '0'])).toBe('--replay needs --candidate');
    expect(msg(['--replay', 'f.json', '--resume', 'f.json'])).toBe('--resume and --replay cannot be combined');
    expect(msg(['--candidate', '1'])).toBe('--candidate is only used with --replay');
    expect(msg(['--engine', 'bullet'])).toBe(
      '--engine: unknown engine "bullet" (known: @dimforge/rapier3d-simd-compat, @dimforge/rapier3d-deterministic-compat; or a family: rapier)',
    );
    expect(msg(['--resume', 'a.json', '--engine', 'rapier'])).toMatch(
      /^--engine cannot be used with --resume .*it keeps its engine build too\)$/,
    );
  });

  it('recognises the three commands', () => {
    expect(parseCommand([])).toMatchObject({
      kind: 'run',
      seed: null,
      workers: null,
      out: null,
      quiet: false,
      engine: null,
    });
    // A build by package or by family (the family's first build).
    expect(parseCommand(['--engine', 'rapier'])).toMatchObject({
      kind: 'run',
      engine: '@dimforge/rapier3d-simd-compat',
    });
    expect(parseCommand(['--engine', '@dimforge/rapier3d-deterministic-compat'])).toMatchObject({
      kind: 'run',
      engine: '@dimforge/rapier3d-deterministic-compat',
    });
    expect(parseCommand(['--resume', 'a.json', '--generations', '5', '--workers', '1'])).toEqual({
      kind: 'resume',
      file: 'a.json',
      generations: 5,
      workers: 1,
      quiet: false,
      farm: null,
      farmChunk: null,
      verifyShare: null,
      farmStall: null,
    });
    expect(parseCommand(['--resume', 'a.json', '--farm', 'redis://h:6379', '--farm-stall', '5'])).toMatchObject({
      farmStall: 5,
    });
    expect(() => parseCommand(['--farm-stall', '5'])).toThrow('--farm-stall is only used with --farm');
    expect(parseCommand(['--resume', 'a.json', '--farm', 'redis://h:6379'])).toMatchObject({
      kind: 'resume',
      workers: null,
      farm: 'redis://h:6379',
    });
    expect(parseCommand(['--farm', 'rediss://h:6380'])).toMatchObject({ kind: 'run', farm: 'rediss://h:6380' });
    expect(parseCommand(['--farm', 'redis://h', '--farm-chunk', '20'])).toMatchObject({ kind: 'run', farmChunk: 20 });
    expect(() => parseCommand(['--farm-chunk', '20'])).toThrow('--farm-chunk is only used with --farm');
    expect(parseCommand(['--farm', 'redis://h', '--verify-share', '0.1'])).toMatchObject({
      kind: 'run',
      verifyShare: 0.1,
    });
    expect(() => parseCommand(['--verify-share', '0.1'])).toThrow('--verify-share is only used with --farm');
    expect(() => parseCommand(['--farm', 'redis://h', '--verify-share', '1.5'])).toThrow(
      '--verify-share: expected a share from 0 to 1 (e.g. 0.03), got 1.5',
    );
    expect(parseCommand(['--replay', 'a.json', '--generation', '2', '--candidate', '0'])).toEqual({
      kind: 'replay',
      file: 'a.json',
      generation: 2,
      candidate: 0,
    });
    expect(parseCommand(['-h'])).toEqual({ kind: 'help' });
  });
});

function record(index: number, best: number, mean: number): GenerationRecord {
  return {
    index,
    fitness: [best, mean],
    terms: {},
    stateHash: ['0', '0'],
    elite: [false, false],
    genomeHash: '0',
    evaluated: 2,
    reused: 0,
    stats: { best, mean, median: mean, min: 0, std: 0, bestIndex: 0, bestTerms: {} },
  };
}

describe('progress display', () => {
  it('on a terminal redraws one line with generation, candidates, best/mean, rate and ETA', () => {
    let out = '';
    let t = 0;
    const p = new ProgressDisplay(
      {
        write: (s) => {
          out += s;
        },
      },
      { live: true, generations: 3, perGeneration: 4, firstGeneration: 0, population: 4, now: () => t },
    );
    p.update({ generation: 0, done: 0, total: 4 });
    t = 1000;
    p.update({ generation: 0, done: 2, total: 4, candidate: 1 });
    expect(out.split('\r\x1b[2K').pop()).toBe('gen 1/3 2/4 | 1.0 eval/s | ETA 0:10');
    p.generation(record(0, 0.5, 0.25));
    expect(out.split('\r\x1b[2K').pop()).toBe('gen 1/3 done | best 0.5000 mean 0.2500 | 1.0 eval/s | ETA 0:08');
    expect(out).not.toContain('\n');
    p.end();
    expect(out.endsWith('\n')).toBe(true);
  });

  it('otherwise writes one plain line per generation and nothing per episode', () => {
    let out = '';
    let t = 0;
    const p = new ProgressDisplay(
      {
        write: (s) => {
          out += s;
        },
      },
      { live: false, generations: 2, perGeneration: 2, firstGeneration: 0, population: 2, now: () => t },
    );
    p.update({ generation: 0, done: 1, total: 2, candidate: 0 });
    expect(out).toBe('');
    t = 2000;
    p.update({ generation: 0, done: 2, total: 2, candidate: 1 });
    p.generation(record(0, 0.75, 0.5));
    expect(out).toBe(
      'generation 1/2: best 0.7500 mean 0.5000 run best 0.7500 | 2 simulated, 0 reused | 1.0 eval/s | elapsed 0:02 | ETA 0:02\n',
    );
  });

  it('a resumed run keeps the best of the generations already in the file', () => {
    let out = '';
    const p = new ProgressDisplay(
      {
        write: (s) => {
          out += s;
        },
      },
      { live: false, generations: 4, perGeneration: 2, firstGeneration: 2, population: 2, runBest: 0.9, now: () => 0 },
    );
    p.generation(record(2, 0.5, 0.25));
    expect(out).toMatch(/^generation 3\/4: best 0\.5000 mean 0\.2500 run best 0\.9000 /);
  });
});

describe('file store', () => {
  it('writes atomically: the target holds the new text and no temp file remains', () => {
    const dir = tempDir();
    const file = join(dir, 'sub', 'run.json');
    writeFileAtomic(file, 'one');
    writeFileAtomic(file, 'two');
    expect(readFileSync(file, 'utf8')).toBe('two');
    expect(readdirSync(join(dir, 'sub'))).toEqual(['run.json']);
  });

  it('refuses to create over an existing file, and removes its temp file when a write fails', () => {
    const dir = tempDir();
    const file = join(dir, 'run.json');
    createFileExclusive(file, 'first');
    expect(() => createFileExclusive(file, 'second')).toThrow(/EEXIST/);
    expect(readFileSync(file, 'utf8')).toBe('first');
    // A directory in the target's place makes the rename fail after the temp file was written.
    const blocked = join(dir, 'blocked');
    mkdirSync(join(blocked, 'inside'), { recursive: true });
    expect(() => writeFileAtomic(blocked, 'x')).toThrow();
    expect(readdirSync(dir).filter((f) => f.endsWith('.tmp'))).toEqual([]);
  });

  it('names default run files runs/<UTC timestamp>-<id>.json', () => {
    expect(defaultRunPath(new Date(Date.UTC(2025, 0, 2, 3, 4, 5)))).toMatch(
      /^runs\/20250102-030405-[0-9a-f]{6}\.json$/,
    );
  });
});

describe('progress display width', () => {
  const run = (columns: number) => {
    let out = '';
    const sink = {
      columns,
      write: (s: string) => {
        out += s;
      },
    };
    const p = new ProgressDisplay(sink, {
      live: true,
      generations: 3,
      perGeneration: 4,
      firstGeneration: 0,
      population: 4,
      now: () => 0,
    });
    p.update({ generation: 0, done: 0, total: 4 });
    return out.split('\r\x1b[2K').pop();
  };

  it('cuts the live line to the terminal width, and not at all when the width is unknown (0)', () => {
    expect(run(0)).toBe('gen 1/3 0/4 | 0.0 eval/s | ETA --');
    expect(run(12)).toBe('gen 1/3 0/4');
  });
});
