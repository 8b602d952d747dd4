/**
 * `npm run judge` as a user runs it (a child process, real files in a temp folder, real worker
 * threads and Rapier): the JSON document of a small real push sweep and stand, the checks of
 * `--replay` before anything is judged (a pasted genome, a forged but consistent fitness, an
 * edited one: refused, named, exit 2) and the command line's edge cases (a 0-generation file, a
 * missing file, a folder, half a candidate, out-of-range numbers, unknown flags; every flag's
 * cases without a process in tests/judge-args.test.ts). Episodes are kept short: 1-2 s windows,
 * two directions, a coarse bracket.
 */
import { spawn } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { cli, ROOT, tempDir, TINY } from './cli-helper.ts';
import { JudgeReportSchema } from '../src/core/judge/report.ts';
import { bisectionEpisodes } from '../src/core/judge/push-sweep.ts';
import { decodeGenome, parseRunFile, rebuildGeneration, serializeRunFile } from '../src/core/runfile/index.ts';
import { mergeBest } from '../src/core/runfile/best.ts';
import { generationStats } from '../src/core/search/stats.ts';
import { hashFloats } from '../src/core/util/hash.ts';

interface Judged {
  code: number | null;
  stdout: string;
  stderr: string;
}

function judge(...args: string[]): Promise<Judged> {
  const child = spawn(process.execPath, ['--import', 'tsx', join(ROOT, 'scripts/judge.ts'), ...args], {
    cwd: ROOT,
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let stdout = '',
    stderr = '';
  child.stdout.setEncoding('utf8').on('data', (s: string) => (stdout += s));
  child.stderr.setEncoding('utf8').on('data', (s: string) => (stderr += s));
  return new Promise((resolve, reject) => {
    child.on('error', reject);
    child.on('close', (code) => resolve({ code, stdout, stderr }));
  });
}

const ROBUST = join(ROOT, 'examples/robust-walker.json');

let dir = '';
/** A one-generation walk run of 1 s episodes, made by the CLI. */
let tiny = '';

beforeAll(async () => {
  dir = tempDir();
  tiny = join(dir, 'tiny.json');
  const r = await cli('--task', 'walk', ...TINY, '--generations', '1', '--workers', '1', '--quiet', '--out', tiny);
  expect(r.code, r.stderr).toBe(0);
}, 120_000);

/** Writes `run` (edited) as a file of its own and returns its path. */
function write(name: string, text: string): string {
  const p = join(dir, name);
  writeFileSync(p, text);
  return p;
}

describe('npm run judge: a real small run', () => {
  it('--push-sweep with two directions, two phases and a coarse bracket: one JSON document, phases from its own steps', async () => {
    const r = await judge(
      ROBUST,
      '--no-episodes',
      '--push-sweep',
      '--directions',
      '2',
      '--phases',
      '2',
      '--sweep-max',
      '200',
      '--sweep-tolerance',
      '100',
      '--survive-seconds',
      '1',
      '--settle-seconds',
      '2',
      '--workers',
      '2',
      '--json',
    );
    expect([0, 1], r.stderr).toContain(r.code);
    const doc = JudgeReportSchema.parse(JSON.parse(r.stdout));
    const run = parseRunFile(readFileSync(ROBUST, 'utf8'));
    expect(doc.run).toMatchObject({
      generation: run.best[0].generation,
      candidate: run.best[0].candidate,
      fitness: run.best[0].fitness,
      genomeHash: hashFloats(decodeGenome(run.best[0].genome)),
      engine: run.engine,
    });
    expect(doc.consistency.reproduced).toBe(true);
    expect(doc.consistency.recomputed.fitness).toBe(run.best[0].fitness);
    expect(doc.episodes).toEqual([]);
    const s = doc.pushSweep!;
    // A walker: the phases are a step cycle's start and middle, after the settling time.
    expect(s.cycleSeconds).toBeGreaterThan(0.4);
    expect(s.phases.map((p) => p.fraction)).toEqual([0, 0.5]);
    expect(s.phases[0].at).toBeGreaterThanOrEqual(2);
    expect(s.phases[1].at - s.phases[0].at).toBeCloseTo(s.cycleSeconds! / 2, 1);
    expect(s.directions.map((d) => d.degrees)).toEqual([0, 180]);
    expect(s.cells).toHaveLength(4);
    for (const c of s.cells) {
      expect([0, 100, 200]).toContain(c.newtons);
      expect(c.episodes).toBeLessThanOrEqual(bisectionEpisodes(0, 200, 100));
      expect(c.fellAt === null ? c.newtons === 200 : c.fellAt - c.newtons === 100).toBe(true);
    }
    expect(doc.verdict.pass).toBe(r.code === 0);
    expect(r.stderr).toContain('push-sweep cells 4/4');
  }, 300_000);

  it('--stand and --stand-pushes on the tiny run: the sections, a line each in the table', async () => {
    const r = await judge(
      tiny,
      '--no-episodes',
      '--stand',
      '1',
      '--stand-pushes',
      '--directions',
      '1',
      '--workers',
      '1',
    );
    expect([0, 1], r.stderr).toContain(r.code);
    expect(r.stdout).toContain('consistent: the log checks out and the candidate replays bit for bit');
    expect(r.stdout).toMatch(/(pass|FAIL) {2}stand 1 s: /);
    expect(r.stdout).toMatch(/pushed stands/);
    expect(r.stdout).toMatch(/^verdict: /m);
    const j = await judge(tiny, '--no-episodes', '--stand', '1', '--stand-pushes', '--directions', '1', '--json');
    const doc = JudgeReportSchema.parse(JSON.parse(j.stdout));
    expect(doc.stands!.held!.seconds).toBe(1);
    expect(doc.stands!.pushed!.of).toBe(1);
  }, 300_000);
});

describe('npm run judge refuses what --replay refuses (exit 2, named)', () => {
  it('a genome pasted into the best list', async () => {
    const run = JSON.parse(readFileSync(tiny, 'utf8'));
    run.best[0].genome = parseRunFile(readFileSync(ROBUST, 'utf8')).best[0].genome;
    const r = await judge(write('pasted.json', JSON.stringify(run)));
    expect(r.code).toBe(2);
    expect(r.stderr).toContain('best[0].genome');
    expect(r.stdout).toBe('');
  }, 60_000);

  it("a generation's best with its recorded gait report edited", async () => {
    const run = JSON.parse(readFileSync(tiny, 'utf8'));
    const rec = run.generations[0];
    rec.bestGait.steps += 1;
    const r = await judge(write('gait.json', JSON.stringify(run)), '--no-episodes');
    expect(r.code).toBe(2);
    expect(r.stderr).toContain(`candidate ${rec.stats.bestIndex}: refused: generations[0].bestGait differs`);
  }, 60_000);

  it('a fitness edited alone (the best list, the stats no longer agree)', async () => {
    const run = JSON.parse(readFileSync(tiny, 'utf8'));
    run.generations[0].fitness[1] = 0.97;
    const r = await judge(write('edited.json', JSON.stringify(run)));
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/fitness\[1\]/);
  }, 60_000);

  it("a consistent forgery: a fitness raised with its terms, stats and best list recomputed; the candidate's replay differs", async () => {
    const run = parseRunFile(readFileSync(tiny, 'utf8'));
    const rec = run.generations[0];
    const i = 2;
    rec.fitness[i] = 0.5;
    for (const t of Object.keys(rec.terms)) rec.terms[t][i] = 0.5;
    rec.stats = generationStats(rec.fitness, (k) =>
      Object.fromEntries(Object.entries(rec.terms).map(([t, v]) => [t, v[k]])),
    );
    run.best = mergeBest(
      [],
      rec,
      rebuildGeneration(run, 0).map((c) => c.genome),
    );
    const file = write('forged.json', serializeRunFile(run));
    const r = await judge(file, '--no-episodes');
    expect(r.code).toBe(2);
    expect(r.stderr).toContain(
      `generation 0, candidate ${i}: refused: the recorded result is not what its genome makes`,
    );
    expect(r.stdout).toBe('');
  }, 60_000);
});

describe('npm run judge: edge cases', () => {
  it('a 0-generation file, a missing file, a folder', async () => {
    const run = JSON.parse(readFileSync(tiny, 'utf8'));
    Object.assign(run, { generations: [], best: [], status: 'running', stopReason: null });
    const empty = await judge(write('empty.json', JSON.stringify(run)));
    expect(empty.code).toBe(2);
    expect(empty.stderr).toContain('no completed generation to judge');
    const missing = await judge(join(dir, 'nope.json'));
    expect(missing.code).toBe(2);
    expect(missing.stderr).toContain('nope.json: no such file');
    mkdirSync(join(dir, 'folder.json'));
    const folder = await judge(join(dir, 'folder.json'));
    expect(folder.code).toBe(2);
    expect(folder.stderr).toContain('folder.json: is a folder, not a run file');
  }, 60_000);

  it('half a candidate; a candidate or generation the file does not have', async () => {
    const cases: [string[], string][] = [
      [['--candidate', '0'], '--candidate needs --generation'],
      [['--generation', '3', '--candidate', '0'], 'generation 3 does not exist: this run has generations 0 to 0'],
      [['--generation', '0', '--candidate', '9'], 'candidate 9 does not exist: generation 0 has candidates 0 to 3'],
    ];
    for (const [flags, message] of cases) {
      const r = await judge(tiny, ...flags, '--no-episodes');
      expect(r.code, flags.join(' ')).toBe(2);
      expect(r.stderr, flags.join(' ')).toContain(message);
    }
  }, 120_000);

  it('an unknown flag and an out-of-range number: exit 2 before anything runs (each case: tests/judge-args.test.ts)', async () => {
    const unknown = await judge(tiny, '--bogus');
    expect(unknown.code).toBe(2);
    expect(unknown.stderr).toContain('unknown flag "--bogus"');
    expect(unknown.stderr).toContain('usage: npm run judge');
    const range = await judge(tiny, '--push-sweep', '--directions', '3');
    expect(range.code).toBe(2);
    expect(range.stderr).toContain('--directions 3: one of 1, 2, 4, 8');
    expect(range.stdout).toBe('');
  }, 60_000);
});
