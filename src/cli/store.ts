/**
 * Run files on disk. Writes are atomic (write a temp file beside the target, fsync, rename over
 * it), so a crash or Ctrl-C mid-write leaves the previous complete file; each write has its own
 * temp name, so two processes never interleave into one; reads never modify the file, and a file
 * that fails validation is reported, not "repaired".
 */
import { randomBytes } from 'node:crypto';
import { closeSync, fsyncSync, mkdirSync, openSync, readFileSync, renameSync, unlinkSync, writeSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { parseRunFile, RunFileError, type RunFile } from '../core/runfile/index.ts';
import { UsageError } from './args.ts';

export function writeFileAtomic(file: string, text: string): void {
  mkdirSync(dirname(file), { recursive: true });
  const tmp = `${file}.${process.pid}-${randomBytes(4).toString('hex')}.tmp`;
  try {
    writeNewFile(tmp, text);
    renameSync(tmp, file);
  } catch (e) {
    // Never leave a half-written temp file behind (a full disk, say).
    try { unlinkSync(tmp); } catch { /* not created, or already renamed */ }
    throw e;
  }
}

/**
 * Creates `file` with `text`, refusing if it already exists (checked by the create itself, so
 * two runs started on the same --out cannot both win).
 */
export function createFileExclusive(file: string, text: string): void {
  mkdirSync(dirname(file), { recursive: true });
  writeNewFile(file, text);
}

/** Writes a file that must not exist yet, and flushes it to disk before returning. */
function writeNewFile(file: string, text: string): void {
  const fd = openSync(file, 'wx');
  try {
    writeSync(fd, text);
    fsyncSync(fd);
  } finally {
    closeSync(fd);
  }
}

/** Reads and validates a run file; any problem is a UsageError (exit 2) naming the flag and file. */
export function readRunFile(file: string, flag: string): RunFile {
  let text: string;
  try {
    text = readFileSync(file, 'utf8');
  } catch (e) {
    throw new UsageError(`--${flag} ${file}: cannot read the file (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
  try {
    return parseRunFile(text, file);
  } catch (e) {
    if (e instanceof RunFileError) throw new UsageError(`--${flag}: ${e.message}`);
    throw e;
  }
}

/** runs/<UTC timestamp>-<random id>.json: sorts by time, and two runs started together never collide. */
export function defaultRunPath(now: Date = new Date(), dir = 'runs'): string {
  const p = (n: number) => String(n).padStart(2, '0');
  const stamp = `${now.getUTCFullYear()}${p(now.getUTCMonth() + 1)}${p(now.getUTCDate())}-${p(now.getUTCHours())}${p(now.getUTCMinutes())}${p(now.getUTCSeconds())}`;
  return join(dir, `${stamp}-${randomBytes(3).toString('hex')}.json`);
}
