/**
 * Run files on disk. Every write is durable or fails loudly: the text goes to a temp file beside
 * the target, every byte is checked as written, the file is fsynced, renamed over the old one
 * and the folder fsynced, so a crash, a Ctrl-C or a full disk leaves the previous complete file
 * (never a truncated one that reports success). Each write has its own temp name, so two
 * processes never interleave into one; reads never modify the file, and a file that fails
 * validation is reported, not "repaired".
 */
import { randomBytes } from 'node:crypto';
import { closeSync, fsyncSync, mkdirSync, openSync, renameSync, statSync, unlinkSync, writeSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';
import { parseRunFile, RunFileError, type RunFile } from '../core/runfile/index.ts';
import { consistencyProblems } from '../core/runfile/consistency.ts';
import { UsageError } from './args.ts';
import { readTextFile } from './files.ts';

/**
 * A run file could not be written (a full disk, an I/O error, a quota). The message is one line
 * that names the file and says what is still on disk; the CLI exits 2 with it.
 */
export class WriteError extends Error {
  override name = 'WriteError';
  constructor(
    message: string,
    readonly code: string,
  ) {
    super(message);
  }
}

/** Errors a person fixes by freeing space or replacing hardware, as opposed to a path problem. */
const DISK_CODES: Record<string, string> = {
  ENOSPC: 'the disk is full',
  EDQUOT: 'the disk quota is exhausted',
  EIO: 'an I/O error',
  EFBIG: 'the file is too large for this file system',
  EROFS: 'the file system is read-only',
};

function codeOf(e: unknown): string {
  return (e as NodeJS.ErrnoException).code ?? (e instanceof Error ? e.name : 'unknown');
}

export function writeError(file: string, e: unknown, existed: boolean): WriteError {
  const code = codeOf(e);
  const what = DISK_CODES[code] ?? (e as Error).message ?? String(e);
  const kept = existed ? `the last good version of ${file} is intact` : `${file} was not created`;
  return new WriteError(`cannot write ${file}: ${what} (${code}); ${kept}`, code);
}

/**
 * Replaces `file` with `text` durably (see the module comment). Throws a WriteError naming the
 * file when anything fails; the old file, if any, is then unchanged and no temp file remains.
 */
export function writeFileAtomic(file: string, text: string): void {
  const dir = dirname(file);
  mkdirSync(dir, { recursive: true });
  let existed = true;
  try {
    statSync(file);
  } catch {
    existed = false;
  }
  const tmp = join(dir, `.${basename(file)}.${process.pid}-${randomBytes(4).toString('hex')}.tmp`);
  try {
    writeNewFile(tmp, text);
    renameSync(tmp, file);
  } catch (e) {
    // Never leave a half-written temp file behind (a full disk, say).
    try {
      unlinkSync(tmp);
    } catch {
      /* not created, or already renamed */
    }
    throw writeError(file, e, existed);
  }
  syncFolder(dir, file);
}

/**
 * Creates `file` with `text`, refusing (EEXIST) if it already exists (checked by the create
 * itself, so two runs started on the same --out cannot both win). A write that fails after the
 * create removes the partial file: a full disk never leaves a truncated new run file behind.
 */
export function createFileExclusive(file: string, text: string): void {
  const dir = dirname(file);
  mkdirSync(dir, { recursive: true });
  let created = false;
  try {
    writeNewFile(file, text, () => {
      created = true;
    });
  } catch (e) {
    if (!created) throw e;
    try {
      unlinkSync(file);
    } catch {
      /* already gone */
    }
    throw writeError(file, e, false);
  }
  syncFolder(dir, file);
}

/** Writes a file that must not exist yet, every byte checked, and flushes it to disk before returning. */
function writeNewFile(file: string, text: string, onCreated?: () => void): void {
  const bytes = Buffer.from(text, 'utf8');
  const fd = openSync(file, 'wx');
  onCreated?.();
  try {
    // writeSync may write less than asked (a disk filling up): go on until all is written or it throws.
    let at = 0;
    while (at < bytes.length) {
      const n = writeSync(fd, bytes, at, bytes.length - at);
      if (n <= 0) throw Object.assign(new Error(`wrote ${at} of ${bytes.length} bytes`), { code: 'ENOSPC' });
      at += n;
    }
    fsyncSync(fd);
  } finally {
    closeSync(fd);
  }
}

/** The rename is durable only once the folder's entry is on disk. */
function syncFolder(dir: string, file: string): void {
  let fd: number | null = null;
  try {
    fd = openSync(dir, 'r');
    fsyncSync(fd);
  } catch (e) {
    // Some file systems (and Windows) cannot fsync a folder: only a real I/O failure counts.
    const code = codeOf(e);
    if (code === 'EIO' || code === 'ENOSPC' || code === 'EDQUOT') throw writeError(file, e, true);
  } finally {
    if (fd !== null) closeSync(fd);
  }
}

/** Reads and validates a run file; any problem is a UsageError (exit 2) naming the flag and file. */
export function readRunFile(file: string, flag: string): RunFile {
  // A regular file within the read limit, UTF-8 or UTF-16 with its mark (files.ts).
  const text = readTextFile(file, flag);
  let run: RunFile;
  try {
    run = parseRunFile(text, file);
  } catch (e) {
    if (e instanceof RunFileError) throw new UsageError(`--${flag}: ${e.message}`);
    throw e;
  }
  // What the log implies (elites, best list, stats, terms, status): a resume would carry an
  // inconsistency forward and a replay would vouch for it. One line, the field named.
  const problems = consistencyProblems(run, { allowUnrebuilt: flag === 'replay' });
  if (problems.length)
    throw new UsageError(
      `--${flag} ${file}: ${problems[0]}${problems.length > 1 ? ` (and ${problems.length - 1} more problem${problems.length > 2 ? 's' : ''})` : ''}`,
    );
  return run;
}

/** runs/<UTC timestamp>-<random id>.json: sorts by time, and two runs started together never collide. */
export function defaultRunPath(now: Date = new Date(), dir = 'runs'): string {
  const p = (n: number) => String(n).padStart(2, '0');
  const stamp = `${now.getUTCFullYear()}${p(now.getUTCMonth() + 1)}${p(now.getUTCDate())}-${p(now.getUTCHours())}${p(now.getUTCMinutes())}${p(now.getUTCSeconds())}`;
  return join(dir, `${stamp}-${randomBytes(3).toString('hex')}.json`);
}
