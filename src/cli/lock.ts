/**
 * One writer per run file: a process that evolves a run (a new run, --resume, either with
 * --farm) holds `<file>.lock` beside the file it writes, created exclusively (link(2) of a
 * complete temp file, so a lock is never seen half-written) and holding the holder's pid and host.
 * A second process is refused with the holder's name instead of interleaving generations with
 * it (the last writer would win). A lock whose holder is gone (same host, no such pid) is stale:
 * it is taken over with a message. A lock from another host cannot be checked from here: the
 * message says which and how to remove it if that process is gone.
 *
 * Symlinks are resolved first: the lock and every write are on the file the link points to, so
 * a resumed link stays a link and its target is what is updated.
 */
import { randomBytes } from 'node:crypto';
import { hostname } from 'node:os';
import { existsSync, linkSync, mkdirSync, readFileSync, realpathSync, unlinkSync, writeFileSync } from 'node:fs';
import { basename, dirname, join, resolve } from 'node:path';
import { UsageError } from './args.ts';
import { quotePath } from './files.ts';
import { writeError } from './store.ts';

const DISK_FULL = ['ENOSPC', 'EDQUOT', 'EIO', 'EROFS'];
import { safeText } from '../core/text.ts';

export interface RunLock {
  /** The file to write: `file` with its symlinks resolved. */
  readonly target: string;
  readonly path: string;
  release(): void;
}

interface Holder {
  pid: number;
  host: string;
  since: string;
}

/** `file` with every symlink resolved (a file that does not exist yet: its folder's). */
export function resolveTarget(file: string): string {
  try {
    return realpathSync(file);
  } catch {
    try {
      return join(realpathSync(dirname(file)), basename(file));
    } catch {
      return resolve(file);
    }
  }
}

function readHolder(path: string): Holder | null {
  try {
    const x = JSON.parse(readFileSync(path, 'utf8')) as Partial<Holder>;
    if (typeof x.pid === 'number' && typeof x.host === 'string')
      return { pid: x.pid, host: x.host, since: String(x.since ?? '?') };
  } catch {
    /* unreadable or half-removed: treated as no holder we can name */
  }
  return null;
}

function alive(pid: number): boolean {
  try {
    process.kill(pid, 0);
    return true;
  } catch (e) {
    // EPERM: the process exists (another user's).
    return (e as NodeJS.ErrnoException).code === 'EPERM';
  }
}

/**
 * Takes the lock of `file` for `--flag`; a UsageError naming the holder when another live
 * process has it. `say` hears of a stale lock taken over.
 */
export function lockRunFile(file: string, flag: string, say: (line: string) => void): RunLock {
  const target = resolveTarget(file);
  const path = `${target}.lock`;
  const me: Holder = { pid: process.pid, host: hostname(), since: new Date().toISOString() };
  const tmp = join(dirname(target), `.${basename(target)}.lock.${process.pid}-${randomBytes(4).toString('hex')}`);
  try {
    // The run file's folder is made here (as the run file's own write would), so the lock can sit in it.
    mkdirSync(dirname(target), { recursive: true });
    writeFileSync(tmp, JSON.stringify(me) + '\n', { flag: 'wx' });
  } catch (e) {
    try {
      unlinkSync(tmp);
    } catch {
      /* not created */
    }
    const code = (e as NodeJS.ErrnoException).code ?? (e as Error).message;
    // A full disk is the run file's problem as much as the lock's: said as a failed write of it.
    if (DISK_FULL.includes(String(code))) throw writeError(file, e, existsSync(target));
    throw new UsageError(
      `--${flag} ${quotePath(file)}: cannot create its lock file in ${quotePath(dirname(target))} (${code}); the run file could not be written there either`,
    );
  }
  try {
    for (let attempt = 0; ; attempt++) {
      try {
        linkSync(tmp, path);
        break;
      } catch (e) {
        if ((e as NodeJS.ErrnoException).code !== 'EEXIST' || attempt > 2) throw e;
      }
      const holder = readHolder(path);
      if (holder && holder.host === me.host && !alive(holder.pid)) {
        say(
          `taking over the stale lock ${quotePath(path)} (process ${holder.pid} on ${safeText(holder.host, 100)}, since ${safeText(holder.since, 40)}, is gone)`,
        );
        try {
          unlinkSync(path);
        } catch {
          /* another process took it over first: the next link fails and names it */
        }
        continue;
      }
      const who = holder
        ? `process ${holder.pid} on ${safeText(holder.host, 100)} (since ${safeText(holder.since, 40)})`
        : 'another process';
      const fix =
        holder && holder.host !== me.host
          ? `; if that process is gone, delete ${quotePath(path)}`
          : '; wait for it to finish or stop it (Ctrl-C), then try again';
      throw new UsageError(`--${flag} ${quotePath(file)}: the run file is being written by ${who}${fix}`);
    }
  } finally {
    try {
      unlinkSync(tmp);
    } catch {
      /* already gone */
    }
  }
  let held = true;
  const release = () => {
    if (!held) return;
    held = false;
    process.off('exit', release);
    // Only our own lock: a lock taken over after we were presumed gone is the new holder's.
    const h = readHolder(path);
    if (h && h.pid === me.pid && h.host === me.host) {
      try {
        unlinkSync(path);
      } catch {
        /* gone already */
      }
    }
  };
  // A crash or process.exit() still removes it (an unclean kill leaves a stale lock, taken over next time).
  process.on('exit', release);
  return { target, path, release };
}
