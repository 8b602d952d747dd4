/**
 * A full disk, for real: a tiny tmpfs mounted for the test. The CLI must fail with one line that
 * names the file and says the last good version is intact (exit 2), and that version must be a
 * valid run file; a run whose very first write does not fit leaves no file at all. Mounting
 * needs root (CAP_SYS_ADMIN): without it the tests are skipped with the reason.
 */
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { parseRunFile } from '../src/core/runfile/index.ts';
import { cli } from './cli-helper.ts';

const mnt = mkdtempSync(join(tmpdir(), 'ragdoll-full-'));

function mount(sizeBytes: number): string | null {
  try {
    execFileSync('mount', ['-t', 'tmpfs', '-o', `size=${sizeBytes}`, 'tmpfs', mnt], { stdio: 'pipe' });
    return null;
  } catch (e) {
    return `cannot mount a tmpfs (${String((e as { stderr?: Buffer }).stderr ?? (e as Error).message).trim()}); run as root to test a full disk`;
  }
}

function unmount(): void {
  try {
    execFileSync('umount', [mnt], { stdio: 'pipe' });
  } catch {
    /* not mounted */
  }
}

const probe = mount(8192);
unmount();
if (probe) console.warn(`durable-write tests skipped: ${probe}`);

afterAll(() => {
  unmount();
  rmSync(mnt, { recursive: true, force: true });
});

const RUN = ['--population', '4', '--episode-seconds', '1', '--seed', '5', '--quiet'];

describe.skipIf(probe !== null)('run files on a full disk (tmpfs)', () => {
  it('the write that does not fit fails with one line, exit 2; the last good version is a valid run file and no temp file is left', async () => {
    // 12 KiB = three pages: the run's lock, and the first files beside their temp copy; one past 4 KiB does not fit.
    mount(12288);
    try {
      const file = join(mnt, 'run.json');
      const r = await cli(...RUN, '--generations', '12', '--out', file);
      expect(r.stdout).not.toMatch(/run complete/);
      expect(r.code).toBe(2);
      const lines = r.stderr.split('\n').filter((l) => l && !/^generation \d+\//.test(l));
      expect(lines).toEqual([
        `error: cannot write ${file}: the disk is full (ENOSPC); the last good version of ${file} is intact`,
      ]);
      const kept = parseRunFile(readFileSync(file, 'utf8'), file);
      expect(kept.generations.length).toBeGreaterThan(0);
      expect(kept.generations.length).toBeLessThan(12);
      expect(readdirSync(mnt)).toEqual(['run.json']);
    } finally {
      unmount();
    }
  });

  it('a new run whose first write does not fit: one line, exit 2, and no file is created', async () => {
    mount(8192);
    try {
      // Fill the disk so not even the empty run (~2.5 KB) fits.
      mkdirSync(join(mnt, 'runs'));
      try {
        writeFileSync(join(mnt, 'filler'), Buffer.alloc(8192));
      } catch {
        /* filled as far as it goes */
      }
      writeFileSync(join(mnt, 'filler2'), '');
      try {
        writeFileSync(join(mnt, 'filler2'), Buffer.alloc(4096));
      } catch {
        /* full */
      }
      const file = join(mnt, 'runs', 'new.json');
      const r = await cli(...RUN, '--generations', '2', '--out', file);
      expect(r.code).toBe(2);
      expect(r.stderr.trim()).toBe(`error: cannot write ${file}: the disk is full (ENOSPC); ${file} was not created`);
      expect(readdirSync(join(mnt, 'runs'))).toEqual([]);
    } finally {
      unmount();
    }
  });
});
