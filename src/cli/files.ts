/**
 * What the CLI reads and how it names files: every file it reads is a regular file of at most
 * READ_LIMIT bytes (the page's import limit; /dev/zero or a folder is named as such instead of
 * read until memory runs out), decoded from UTF-8 (a byte-order mark is dropped) or UTF-16 with
 * its mark (what some editors save, and what the page imports); and a file name is printed
 * escaped and quoted, so a name holding a newline or a quote cannot break a line or a command.
 */
import { closeSync, fstatSync, openSync, readSync, statSync, type Stats } from 'node:fs';
import { safeText } from '../core/text.ts';
import { UsageError } from './args.ts';

/** The largest file the CLI reads: run files and configs (a long run is a few MB). */
export const READ_LIMIT = 50 * 1024 * 1024;

/** "a folder", "a character device": what a path is when it is not a regular file. */
export function kindOf(st: Stats): string {
  if (st.isDirectory()) return 'a folder';
  if (st.isCharacterDevice()) return 'a character device';
  if (st.isBlockDevice()) return 'a block device';
  if (st.isFIFO()) return 'a named pipe';
  if (st.isSocket()) return 'a socket';
  return 'not a regular file';
}

/** The text of `file` for `--flag`: a UsageError naming both when it is not a readable regular file within the limit. */
export function readTextFile(file: string, flag: string, limit = READ_LIMIT): string {
  const where = `--${flag} ${quotePath(file)}`;
  let fd: number;
  try {
    fd = openSync(file, 'r');
  } catch (e) {
    throw new UsageError(
      `${where}: cannot read the file (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`,
    );
  }
  try {
    const st = fstatSync(fd);
    if (!st.isFile()) throw new UsageError(`${where}: ${kindOf(st)}, not a file`);
    if (st.size > limit) throw new UsageError(`${where}: ${mb(st.size)}, more than the ${mb(limit)} a file may have`);
    // Read to the limit and one byte more whatever the size said: a file may grow while it is read.
    const buf = Buffer.alloc(Math.min(st.size, limit) + 1);
    let n = 0;
    for (;;) {
      if (n === buf.length) break;
      const got = readSync(fd, buf, n, buf.length - n, null);
      if (got === 0) break;
      n += got;
    }
    if (n > limit) throw new UsageError(`${where}: more than the ${mb(limit)} a file may have`);
    return decodeText(buf.subarray(0, n), where);
  } catch (e) {
    if (e instanceof UsageError) throw e;
    throw new UsageError(
      `${where}: cannot read the file (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`,
    );
  } finally {
    closeSync(fd);
  }
}

function mb(n: number): string {
  return `${(n / (1024 * 1024)).toFixed(n < 1024 * 1024 ? 2 : 0)} MB`;
}

/** UTF-8 (a byte-order mark dropped), or UTF-16 LE/BE by its mark; anything else that is not UTF-8 is refused by name. */
export function decodeText(bytes: Uint8Array, where: string): string {
  if (bytes[0] === 0xef && bytes[1] === 0xbb && bytes[2] === 0xbf) return utf8(bytes.subarray(3), where);
  if (bytes[0] === 0xff && bytes[1] === 0xfe) return new TextDecoder('utf-16le').decode(bytes.subarray(2));
  if (bytes[0] === 0xfe && bytes[1] === 0xff) return new TextDecoder('utf-16be').decode(bytes.subarray(2));
  return utf8(bytes, where);
}

function utf8(bytes: Uint8Array, where: string): string {
  // UTF-16 without its mark shows as a NUL every other byte (valid UTF-8, but no JSON has one).
  const nul = bytes.subarray(0, 64).includes(0);
  try {
    if (nul) throw new Error('NUL');
    return new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch {
    throw new UsageError(
      `${where}: not UTF-8 text${nul ? ' (it looks like UTF-16 without a byte-order mark: save it as UTF-8)' : ' (save it as UTF-8)'}`,
    );
  }
}

/**
 * A path as a shell word: as it is when it has only safe characters, in single quotes otherwise,
 * and as $'...' with escapes when it holds control characters, so a printed command can be
 * pasted as it is and a name cannot split a line.
 */
export function quotePath(p: string): string {
  if (/^[\w@%+=:,./-]+$/.test(p)) return p;
  // eslint-disable-next-line no-control-regex
  if (!/[\x00-\x1f\x7f-\x9f]/.test(p)) return `'${p.replace(/'/g, `'\\''`)}'`;
  const body = [...p]
    .map((ch) => {
      const c = ch.codePointAt(0)!;
      if (ch === "'" || ch === '\\') return `\\${ch}`;
      if (ch === '\n') return '\\n';
      if (ch === '\t') return '\\t';
      if (c < 0x20 || (c >= 0x7f && c <= 0x9f)) return `\\x${c.toString(16).padStart(2, '0')}`;
      return ch;
    })
    .join('');
  return `$'${safeText(body, 2000)}'`;
}

/** What is at `p` when it exists and is not a regular file (null: a file, or nothing). */
export function notAFile(p: string): string | null {
  let st: Stats;
  try {
    st = statSync(p);
  } catch {
    return null;
  }
  return st.isFile() ? null : kindOf(st);
}
