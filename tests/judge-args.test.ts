/**
 * `npm run judge`'s command line (src/core/judge/args.ts), without a process: defaults, every
 * flag read, and each problem refused with the flag and value named (the judge exits 2 with it;
 * tests/judge-cli.test.ts checks the exit code through a real process).
 */
import { describe, expect, it } from 'vitest';
import { JudgeUsageError, parseJudgeArgs } from '../src/core/judge/args.ts';

const parse = (...argv: string[]) => parseJudgeArgs(argv, 2);

describe('parseJudgeArgs', () => {
  it("defaults: the run's best, the episodes, no sections, a worker per core", () => {
    expect(parse('run.json')).toMatchObject({
      file: 'run.json',
      generation: null,
      candidate: null,
      json: false,
      episodes: true,
      pushSeeds: [101, 102, 103],
      bumpSeed: 7,
      pushSweep: false,
      directions: 8,
      phases: 4,
      sweepMax: 600,
      sweepTolerance: 10,
      surviveSeconds: 5,
      settleSeconds: 4,
      stand: null,
      standPushes: false,
      workers: 2,
      notes: [],
    });
  });

  it('reads every flag, with a space or an equals sign', () => {
    const a = parse(
      'r.json',
      '--generation=3',
      '--candidate',
      '5',
      '--json',
      '--push-seeds',
      '201,202',
      '--bump-seed',
      '9',
      '--push-sweep',
      '--directions',
      '4',
      '--phases',
      '2',
      '--sweep-max',
      '400',
      '--sweep-tolerance',
      '20',
      '--survive-seconds',
      '3',
      '--settle-seconds',
      '2.5',
      '--stand',
      '60',
      '--stand-pushes',
      '--workers',
      '1',
    );
    expect(a).toMatchObject({
      generation: 3,
      candidate: 5,
      json: true,
      pushSeeds: [201, 202],
      bumpSeed: 9,
      pushSweep: true,
      directions: 4,
      phases: 2,
      sweepMax: 400,
      sweepTolerance: 20,
      surviveSeconds: 3,
      settleSeconds: 2.5,
      stand: 60,
      standPushes: true,
      workers: 1,
    });
    expect(parse('r.json', '--no-episodes').episodes).toBe(false);
  });

  it('caps --workers at two per core, with a note', () => {
    const a = parse('r.json', '--workers', '300');
    expect(a.workers).toBe(4);
    expect(a.notes).toEqual(['--workers 300: capped at 4 (2 per core on 2 cores)']);
  });

  const refused: [string[], string][] = [
    [[], 'no run file given'],
    [['r.json', '--bogus'], 'unknown flag "--bogus"'],
    [['r.json', 'other.json'], 'unexpected argument "other.json" (one run file only)'],
    [['r.json', '--generation', '0'], '--generation needs --candidate'],
    [['r.json', '--candidate', '0'], '--candidate needs --generation'],
    [['r.json', '--generation', '-1', '--candidate', '0'], '--generation "-1": a whole number from 0'],
    [['r.json', '--generation', '1.5', '--candidate', '0'], '--generation "1.5": a whole number'],
    [['r.json', '--candidate', 'x', '--generation', '0'], '--candidate "x": a whole number'],
    [['r.json', '--generation', '0', '--generation', '1', '--candidate', '0'], '--generation given twice'],
    [['r.json', '--push-sweep', '--directions', '3'], '--directions 3: one of 1, 2, 4, 8'],
    [['r.json', '--push-sweep', '--phases', '9'], '--phases "9": a whole number from 1 to 8'],
    [['r.json', '--push-sweep', '--sweep-max', '0'], '--sweep-max "0": a number from 1 to 5000'],
    [['r.json', '--push-sweep', '--sweep-tolerance', '700'], '--sweep-tolerance 700 N: smaller than the bracket'],
    [['r.json', '--push-sweep', '--survive-seconds', 'inf'], '--survive-seconds "inf": a number'],
    [['r.json', '--stand', '0'], '--stand "0": a number from 0.25 to 120'],
    [['r.json', '--stand', ''], '--stand "": a number'],
    [['r.json', '--stand'], '--stand needs a value'],
    [['r.json', '--workers', '0'], '--workers "0": a whole number from 1 to 1024'],
    [['r.json', '--push-seeds', '1,x'], '--push-seeds (one of "1,x") "x": a whole number'],
    [['r.json', '--json=1'], '--json takes no value'],
    [['r.json', '--sweep-max', '300'], '--sweep-max: only with --push-sweep'],
    [['r.json', '--directions', '2'], '--directions: only with --push-sweep or --stand-pushes'],
    [['r.json', '--no-episodes', '--push-seeds', '1'], '--push-seeds and --bump-seed judge the episodes'],
  ];
  it.each(refused)('refuses %j: %s', (argv, message) => {
    expect(() => parseJudgeArgs(argv, 2)).toThrow(JudgeUsageError);
    expect(() => parseJudgeArgs(argv, 2)).toThrow(message);
  });
});
