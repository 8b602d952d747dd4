/**
 * One writer per run file, limits, signals and messages of the headless CLI, each as a user
 * meets it (the CLI as a child process): two resumes of one file (the second is refused while
 * the first holds the lock; a stale lock is taken over), a resume through a symlink (the target
 * is written, the link stays), /dev/zero and folders as input, --workers capped, SIGTERM and
 * SIGHUP stopping like Ctrl-C, a closed stdout/stderr never stopping a run, a forged but
 * consistent file refused by --resume, BOM'd and UTF-16 files read, file names quoted in the
 * summary, a bad --farm leaving no file, --out on a folder or a device named as such.
 */
import { existsSync, lstatSync, mkdirSync, readFileSync, readlinkSync, symlinkSync, writeFileSync } from 'node:fs';
import { hostname } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { mergeBest } from '../src/core/runfile/best.ts';
import { parseRunFile, rebuildGeneration, serializeRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { generationStats } from '../src/core/search/stats.ts';
import { cli, startCli, tempDir, TINY } from './cli-helper.ts';

const dir = tempDir();
const good = join(dir, 'good.json');
let goodText: string;

function load(file: string): RunFile {
  return parseRunFile(readFileSync(file, 'utf8'), file);
}

function copy(name: string): string {
  const f = join(dir, name);
  writeFileSync(f, goodText);
  return f;
}

/**
 * Resolves once the child's stderr matches; rejects when the child ends first (`done`) or after
 * `ms`, a bound far beyond what the tiny runs need on a slow machine.
 */
function waitFor(text: () => string, re: RegExp, done?: Promise<unknown>, ms = 300_000): Promise<void> {
  return new Promise((resolve, reject) => {
    const t0 = Date.now();
    let ended = false;
    void done?.then(() => (ended = true));
    const timer = setInterval(() => {
      if (re.test(text())) {
        clearInterval(timer);
        resolve();
      } else if (ended || Date.now() - t0 > ms) {
        clearInterval(timer);
        reject(new Error(`no ${re}${ended ? ' before the CLI ended' : ''} in: ${text()}`));
      }
    }, 50);
  });
}

describe('headless CLI: one writer, limits, signals, messages', () => {
  beforeAll(async () => {
    const r = await cli(...TINY, '--generations', '1', '--workers', '1', '--out', good, '--quiet');
    expect(r.code, r.stderr).toBe(0);
    goodText = readFileSync(good, 'utf8');
  });

  it('a second writer of a run file is refused by the holder; the holder, stopped after it, keeps every generation it finished', async () => {
    const f = copy('two-writers.json');
    // Writer A has far more generations than can finish, so it holds the lock until the test
    // stops it (SIGINT, after writer B is refused), however fast or slow the machine.
    const a = startCli(['--resume', f, '--generations', '100000', '--workers', '1', '--quiet']);
    await waitFor(a.stderrText, /^generation 2\//m, a.done);
    const b = await cli('--resume', f, '--generations', '60', '--workers', '1', '--quiet');
    expect(b.code).toBe(2);
    expect(b.stderr).toMatch(
      new RegExp(
        `^error: --resume ${f.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}: the run file is being written by process ${a.child.pid} on ${hostname()} \\(since [^)]+\\); wait for it to finish or stop it \\(Ctrl-C\\), then try again$`,
        'm',
      ),
    );
    expect(a.child.exitCode, 'writer A still running when B was refused').toBe(null);
    a.child.kill('SIGINT');
    const ra = await a.done;
    expect(ra.code, ra.stderr).toBe(130);
    const run = load(f);
    expect(run.status).toBe('stopped');
    expect(run.stopReason).toBe('aborted');
    // Every generation A reported is in the file (B wrote nothing), and no more than it started.
    const reported = Math.max(...[...ra.stderr.matchAll(/^generation (\d+)\//gm)].map((m) => Number(m[1])));
    expect(reported).toBeGreaterThanOrEqual(2);
    expect(run.generations.length).toBeGreaterThanOrEqual(reported);
    expect(run.generations.length).toBeLessThanOrEqual(reported + 1);
    expect(run.config.ga.generations).toBe(100000);
    expect(existsSync(`${f}.lock`)).toBe(false);
  }, 600_000);

  it('a stale lock (its process gone) is taken over with a message', async () => {
    const f = copy('stale.json');
    writeFileSync(`${f}.lock`, JSON.stringify({ pid: 999_999_999, host: hostname(), since: 'then' }));
    const r = await cli('--resume', f, '--generations', '2', '--workers', '1', '--quiet');
    expect(r.code, r.stderr).toBe(0);
    expect(r.stderr).toContain(
      `taking over the stale lock ${f}.lock (process 999999999 on ${hostname()}, since then, is gone)`,
    );
    expect(load(f).generations).toHaveLength(2);
    expect(existsSync(`${f}.lock`)).toBe(false);
  }, 600_000);

  it('--resume through a symlink writes the target and leaves the link a link', async () => {
    const target = copy('target.json');
    const link = join(dir, 'link.json');
    symlinkSync(target, link);
    const r = await cli('--resume', link, '--generations', '2', '--workers', '1', '--quiet');
    expect(r.code, r.stderr).toBe(0);
    expect(lstatSync(link).isSymbolicLink()).toBe(true);
    expect(readlinkSync(link)).toBe(target);
    expect(load(target).generations).toHaveLength(2);
  }, 600_000);

  it('/dev/zero, a folder and a file over the limit are refused by what they are, without reading them', async () => {
    for (const [flag, extra] of [
      ['--resume', []],
      ['--config', []],
      ['--replay', ['--generation', '0', '--candidate', '0']],
    ] as const) {
      const r = await cli(flag, '/dev/zero', ...extra);
      expect(r.code).toBe(2);
      expect(r.stderr).toContain(`error: ${flag} /dev/zero: a character device, not a file`);
      const d = await cli(flag, dir, ...extra);
      expect(d.stderr).toContain(`error: ${flag} ${dir}: a folder, not a file`);
    }
    const big = join(dir, 'big.json');
    writeFileSync(big, Buffer.alloc(50 * 1024 * 1024 + 1, 0x20));
    const b = await cli('--resume', big);
    expect(b.code).toBe(2);
    expect(b.stderr).toContain(`error: --resume ${big}: 50 MB, more than the 50 MB a file may have`);
  }, 600_000);

  it('--workers above the population is capped with a message', async () => {
    const f = join(dir, 'capped.json');
    const r = await cli(...TINY, '--generations', '1', '--workers', '300', '--out', f, '--quiet');
    expect(r.code, r.stderr).toBe(0);
    expect(r.stderr).toContain('--workers 300: using 4 (the population is 4; more threads would only wait)');
    expect(r.stdout).toContain('on 4 workers');
  }, 600_000);

  for (const [sig, code] of [
    ['SIGTERM', 143],
    ['SIGHUP', 129],
  ] as const) {
    it(`${sig} stops like Ctrl-C: the file says stopped, the resume hint is printed, exit ${code}`, async () => {
      const f = join(dir, `${sig}.json`);
      const a = startCli([...TINY, '--generations', '50', '--workers', '1', '--out', f, '--quiet']);
      await waitFor(a.stderrText, /^generation 1\//m);
      a.child.kill(sig);
      const r = await a.done;
      expect(r.code).toBe(code);
      expect(r.stderr).toContain(`${sig} received: stopping`);
      expect(r.stdout).toContain(`resume: npm run headless -- --resume ${f}`);
      const run = load(f);
      expect(run.status).toBe('stopped');
      expect(run.stopReason).toBe('aborted');
    }, 600_000);
  }

  it('a closed stderr and stdout never stop a run: it completes and its file is finished', async () => {
    const f = join(dir, 'epipe.json');
    const a = startCli([...TINY, '--generations', '6', '--workers', '1', '--out', f, '--quiet']);
    await waitFor(a.stderrText, /^generation 1\//m);
    a.child.stderr!.destroy();
    a.child.stdout!.destroy();
    const r = await a.done;
    expect(r.code).toBe(0);
    const run = load(f);
    expect(run.status).toBe('complete');
    expect(run.generations).toHaveLength(6);
  }, 600_000);

  it('--resume refuses a consistent but forged file: the result it would breed from does not reproduce', async () => {
    // One generation; candidate 0's fitness raised, and its term, stats and best list recomputed
    // by the project's own functions, so every consistency check passes.
    const run = load(good);
    const g = run.generations[0];
    const [term] = Object.keys(g.terms);
    g.fitness[0] = 0.97;
    g.terms[term][0] = 0.97;
    g.stats = generationStats(g.fitness, (i) => ({ [term]: g.terms[term][i] }) as never);
    run.best = mergeBest(
      [],
      g,
      rebuildGeneration(run, 0).map((c) => c.genome),
    );
    const f = join(dir, 'forged.json');
    writeFileSync(f, serializeRunFile(run));
    const before = readFileSync(f);
    const r = await cli('--resume', f, '--generations', '2', '--workers', '1');
    // Candidate 0 is the next generation's elite: named by the generation it was recorded in.
    expect(r.stderr).toMatch(
      /^error: --resume \S+: generations\[0\]\.fitness\[0\]: the run would breed from this result, and it does not reproduce \(fitness 0\.97 in the file, [0-9.e-]+ simulated\); the file was edited or made by other physics$/m,
    );
    expect(r.code).toBe(2);
    expect(readFileSync(f).equals(before)).toBe(true);
  }, 600_000);

  it("BOM'd UTF-8 and UTF-16 run files are read; UTF-16 without its mark is refused by name", async () => {
    const bom = join(dir, 'bom.json');
    writeFileSync(bom, Buffer.concat([Buffer.from([0xef, 0xbb, 0xbf]), Buffer.from(goodText)]));
    const le = join(dir, 'utf16le.json');
    writeFileSync(le, Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(goodText, 'utf16le')]));
    for (const f of [bom, le]) {
      const r = await cli('--replay', f, '--generation', '0', '--candidate', '0');
      expect(r.code, r.stderr).toBe(0);
      expect(r.stdout).toContain('match: bit-for-bit');
    }
    const bare = join(dir, 'utf16-nomark.json');
    writeFileSync(bare, Buffer.from(goodText, 'utf16le'));
    const r = await cli('--replay', bare, '--generation', '0', '--candidate', '0');
    expect(r.code).toBe(2);
    expect(r.stderr).toContain('not UTF-8 text (it looks like UTF-16 without a byte-order mark: save it as UTF-8)');
  }, 600_000);

  it('file names are quoted and escaped in the summary, so the printed commands paste as they are', async () => {
    const sub = join(dir, "it's here");
    mkdirSync(sub);
    const f = join(sub, 'a\nb.json');
    const r = await cli(...TINY, '--generations', '1', '--workers', '1', '--out', f, '--quiet');
    expect(r.code, r.stderr).toBe(0);
    const quoted = `$'${sub.replace(/'/g, "\\'")}/a\\nb.json'`;
    expect(r.stdout).toContain(`\nfile: ${quoted}\n`);
    expect(r.stdout).toContain(`replay: npm run headless -- --replay ${quoted} --generation`);
    expect(r.stdout.split('\n').filter((l) => l === 'b.json')).toEqual([]);
  }, 600_000);

  it('the run file is created only after every flag is valid: a bad --farm leaves nothing behind', async () => {
    const f = join(dir, 'farm-typo.json');
    const r = await cli(...TINY, '--generations', '1', '--farm', 'redis://127.0.0.1:1', '--out', f);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/^error: --farm: cannot use Redis at redis:\/\/127\.0\.0\.1:1: .*ECONNREFUSED/m);
    expect(existsSync(f)).toBe(false);
    expect(existsSync(`${f}.lock`)).toBe(false);
  }, 300_000);

  it('--out on a folder or a device is named as such', async () => {
    const r = await cli(...TINY, '--out', dir);
    expect(r.code).toBe(2);
    expect(r.stderr).toContain(`error: --out ${dir}: a folder, not a run file; give the path of a new file to write`);
    const link = join(dir, 'full.json');
    symlinkSync('/dev/full', link);
    const d = await cli(...TINY, '--out', link);
    expect(d.code).toBe(2);
    expect(d.stderr).toContain(`error: --out ${link}: a character device, not a run file`);
  }, 300_000);
});
