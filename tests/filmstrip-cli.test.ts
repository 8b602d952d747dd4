/**
 * `npm run filmstrip` as a user runs it (a child process, real files, real Rapier): --help prints
 * the usage and exits 0; an unknown flag, a missing value, a bad number, a missing file or an
 * unwritable picture exit 2 with one line naming it and draw nothing; a tiny walk run's best is
 * drawn as its own episode and as the judge's pushed episode of a push seed, whose outcome is the
 * one `npm run judge -- --push-seeds` reports for it, and the caption printed is the PNG's title;
 * a pushed stand of a candidate that never stands is refused as the judge would push nothing.
 */
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { inflateSync } from 'node:zlib';
import { beforeAll, describe, expect, it } from 'vitest';
import { cli, runEntry, tempDir, TINY } from './cli-helper.ts';
import { formatGaitReport } from '../src/core/fitness/gait-report.ts';
import { JudgeReportSchema } from '../src/core/judge/report.ts';
import { judgePushes } from '../src/core/scenario/judging.ts';
import { resolvePushes } from '../src/core/scenario/pushes.ts';

const filmstrip = (...args: string[]) => runEntry('scripts/filmstrip.ts', ...args);

/** A PNG's size and its tEXt chunks; its pixels inflate to the size's rows. */
function readPng(file: string): { width: number; height: number; texts: Record<string, string> } {
  const b = readFileSync(file);
  expect([...b.subarray(0, 8)]).toEqual([137, 80, 78, 71, 13, 10, 26, 10]);
  let o = 8,
    width = 0,
    height = 0;
  const texts: Record<string, string> = {};
  const idat: Buffer[] = [];
  while (o < b.length) {
    const len = b.readUInt32BE(o),
      type = b.toString('ascii', o + 4, o + 8),
      body = b.subarray(o + 8, o + 8 + len);
    if (type === 'IHDR') [width, height] = [body.readUInt32BE(0), body.readUInt32BE(4)];
    if (type === 'tEXt') {
      const z = body.indexOf(0);
      texts[body.toString('latin1', 0, z)] = body.toString('latin1', z + 1);
    }
    if (type === 'IDAT') idat.push(body);
    o += 12 + len;
  }
  expect(inflateSync(Buffer.concat(idat)).length).toBe((width * 3 + 1) * height);
  return { width, height, texts };
}

let dir = '';
let tiny = '';

beforeAll(async () => {
  dir = tempDir();
  tiny = join(dir, 'tiny.json');
  const r = await cli('--task', 'walk', ...TINY, '--generations', '1', '--workers', '1', '--quiet', '--out', tiny);
  expect(r.code, r.stderr).toBe(0);
}, 600_000);

describe('npm run filmstrip: usage', () => {
  it('--help prints the usage on stdout and exits 0', async () => {
    const r = await filmstrip('--help');
    expect(r.code, r.stderr).toBe(0);
    expect(r.stdout).toMatch(/^usage: npm run filmstrip -- <run file> <out.png> \[flags\]\n/);
    for (const flag of ['--push-seed', '--stand-push', '--seconds', '--scenario', '--every', '--spread'])
      expect(r.stdout).toContain(flag);
    expect(r.stderr).toBe('');
  }, 600_000);

  it('an unknown flag, a missing value, a bad number, a missing file, a folder as the picture: exit 2, one line, nothing drawn', async () => {
    const out = join(dir, 'never.png');
    const folder = join(dir, 'folder.png');
    mkdirSync(folder);
    const cases: [string[], string][] = [
      [[tiny, out, '--bogus'], 'error: unknown flag "--bogus" (see --help)'],
      [[tiny, out, '--push-seed'], 'error: --push-seed needs a value'],
      [[tiny, out, '--every', 'often'], 'error: --every "often": a number from 0.05 to 10'],
      [[join(dir, 'none.json'), out], `error: ${join(dir, 'none.json')}: no such file`],
      [[tiny, folder], `error: ${folder}: cannot write the picture (EISDIR)`],
    ];
    for (const [argv, line] of cases) {
      const r = await filmstrip(...argv);
      expect(r.code, argv.join(' ')).toBe(2);
      expect(r.stderr, argv.join(' ')).toBe(`${line}\n`);
      expect(r.stdout).toBe('');
    }
    expect(existsSync(out)).toBe(false);
  }, 600_000);
});

describe('npm run filmstrip: what it draws', () => {
  it("the run's own episode: a PNG whose title is the caption printed, the candidate replayed bit for bit", async () => {
    const out = join(dir, 'own.png');
    const r = await filmstrip(tiny, out);
    expect(r.code, r.stderr).toBe(0);
    const caption = r.stdout.trim().slice(`${out}: `.length);
    expect(r.stdout).toBe(`${out}: ${caption}\n`);
    expect(caption).toMatch(/^tiny\.json, generation \d+, candidate \d+, fitness [0-9.e-]+ \(replays bit for bit\); /);
    expect(caption).toContain("the run's own episode (the task), 1 s; no pushes; ");
    const png = readPng(out);
    expect(png.texts.Title).toBe(caption);
    expect(png.width).toBeGreaterThan(300);
  }, 600_000);

  it("--push-seed: the judge's pushed episode of that seed, its pushes named, its outcome the judge's", async () => {
    const seed = 5;
    const out = join(dir, 'pushed.png');
    const [r, j] = await Promise.all([
      filmstrip(tiny, out, '--push-seed', String(seed), '--every', '1'),
      runEntry('scripts/judge.ts', tiny, '--push-seeds', String(seed), '--workers', '1', '--json'),
    ]);
    expect(r.code, r.stderr).toBe(0);
    const caption = r.stdout.trim().slice(`${out}: `.length);
    expect(caption).toContain(
      `the judge's pushed episode of push seed ${seed}: 4 pushes of 250 N x 0.2 s to the pelvis in 3-27 s, flat, 30 s; `,
    );
    const times = resolvePushes(judgePushes(seed)).map((p) => `${p.at.toFixed(1)} s`);
    expect(caption).toMatch(new RegExp(`4 pushes \\(red\\) at ${times.map((t) => `${t} [a-z-]+`).join(', ')}; `));
    const doc = JudgeReportSchema.parse(JSON.parse(j.stdout));
    const pushed = doc.episodes.find((e) => e.kind === 'pushed')!;
    expect(pushed.pushSeed).toBe(seed);
    expect(caption).toContain(`; ${formatGaitReport(pushed.gait)}; a pose every 1 s`);
    expect(readPng(out).texts.Title).toBe(caption);
  }, 600_000);

  it('--stand-push on a candidate that never stands (the tiny walker falls): exit 2, named, nothing drawn', async () => {
    const out = join(dir, 'stand.png');
    const r = await filmstrip(tiny, out, '--stand-push', 'left');
    expect(r.code, r.stderr).toBe(2);
    expect(r.stderr).toBe(
      'error: --stand-push left: the unpushed episode never stands (both feet down for 1 s near its anchor), so the judge pushes nothing\n',
    );
    expect(existsSync(out)).toBe(false);
  }, 600_000);
});
