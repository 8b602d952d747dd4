/**
 * Importing a run file (file picker, drag and drop, `?run=<url>`): size limit first, then the
 * run-file parser's full validation and the log's consistency (core/runfile/consistency.ts),
 * then one store transaction. Any failure throws an
 * ImportError naming the source and the problem, before anything is written, so a bad file can
 * never change the stored runs. DOM-light: needs only `File`/`fetch`-shaped inputs.
 */
import { parseRunFile } from '../../core/runfile/index.ts';
import { consistencyProblems } from '../../core/runfile/consistency.ts';
import type { RunFile } from '../../core/runfile/index.ts';
import type { RunStore, RunSummary } from '../store/run-store.ts';
import { safeLines, safeText } from '../../core/text.ts';
import { errorText } from '../../core/util/error-text.ts';

/** Larger files are refused unread: a legitimate run file (an event log) is far smaller. */
export const MAX_RUN_FILE_BYTES = 50 * 1024 * 1024;

export class ImportError extends Error {
  override name = 'ImportError';
}

export type ImportOutcome =
  | { kind: 'imported'; id: string; name: string; run: RunFile; duplicateOf: RunSummary[] }
  | { kind: 'skipped'; run: RunFile; duplicateOf: RunSummary[] };

export interface ImportOptions {
  /** Where the text came from (file name or URL), for messages. */
  source: string;
  /** Name for the stored run; default: the file's base name, else the run's default name. */
  name?: string;
  /**
   * Called when the store already holds this run (same createdAt, seed and config).
   * true: keep both (the new copy gets a distinct name); false: import nothing.
   */
  confirmDuplicate(existing: RunSummary[], run: RunFile): boolean | Promise<boolean>;
  /** Size limit (default MAX_RUN_FILE_BYTES). */
  maxBytes?: number;
  /**
   * `text` already read by parseRunFile (a shipped run the page has just replayed): not read
   * twice, since reading a run file holds the main thread for a noticeable while on a slow machine.
   */
  parsed?: RunFile;
}

export function formatBytes(n: number): string {
  return n >= 1024 * 1024
    ? `${(n / (1024 * 1024)).toFixed(1)} MB`
    : n >= 1024
      ? `${(n / 1024).toFixed(1)} KB`
      : `${n} bytes`;
}

function tooBig(source: string, bytes: number, max: number): ImportError {
  return new ImportError(
    `${safeText(source, 200)} is ${formatBytes(bytes)}; run files larger than ${formatBytes(max)} are refused.`,
  );
}

/** Validates `text` as a run file and stores it. Nothing is written unless every check passes. */
export async function importRunText(store: RunStore, text: string, opts: ImportOptions): Promise<ImportOutcome> {
  // UTF-16 length never exceeds the UTF-8 byte count, so this never refuses a file under the limit.
  const max = opts.maxBytes ?? MAX_RUN_FILE_BYTES;
  if (text.length > max) throw tooBig(opts.source, text.length, max);
  // A shared link to a page about the run (a repository view, a login page) instead of the file itself.
  if (/^\s*</.test(text))
    throw new ImportError(
      `${opts.source} is a web page (HTML), not a run file: link to the .json file itself (on GitHub, its "Raw" address).`,
    );
  let run: RunFile;
  try {
    run = opts.parsed ?? parseRunFile(text, opts.source);
  } catch (e) {
    const msg = errorText(e);
    // The file's own strings (key names, values) are escaped and bounded before they are shown.
    throw new ImportError(safeLines(msg.includes(opts.source) ? msg : `${opts.source}: ${msg}`, 20).join('\n'), {
      cause: e,
    });
  }
  // What the log implies (elites, best list, stats, terms, status), as the CLI's loader checks
  // it: a replay of an inconsistent file would vouch for the wrong genome, a resume carry the
  // damage on. A log that no longer rebuilds is allowed (the replay says so), as for --replay.
  if (!opts.parsed) {
    const problems = consistencyProblems(run, { allowUnrebuilt: true });
    if (problems.length)
      throw new ImportError(
        safeLines(
          `${opts.source}: ${problems[0]}${problems.length > 1 ? ` (and ${problems.length - 1} more problem${problems.length > 2 ? 's' : ''})` : ''}`,
          20,
        ).join('\n'),
      );
  }
  const duplicateOf = (await store.findSameRun?.(run)) ?? [];
  if (duplicateOf.length > 0 && !(await opts.confirmDuplicate(duplicateOf, run))) {
    return { kind: 'skipped', run, duplicateOf };
  }
  const name = opts.name ?? nameFromSource(opts.source);
  const id = await store.createRun(run, name);
  const stored = (await store.listRuns()).find((r) => r.id === id);
  return { kind: 'imported', id, name: stored?.name ?? name ?? '', run, duplicateOf };
}

/** "runs/walk-42.json" or "https://x/y/walk-42.json?dl=1" -> "walk-42"; undefined when nothing useful is left. */
export function nameFromSource(source: string): string | undefined {
  const path = source.split(/[?#]/)[0];
  const base = path.split(/[\\/]/).filter(Boolean).pop() ?? '';
  let name = base;
  try {
    name = decodeURIComponent(base);
  } catch {
    /* keep it raw */
  }
  name = name.replace(/\.json$/i, '').trim();
  return name.length > 0 && name.length <= 200 && !/^[a-z]+:$/i.test(name) ? name : undefined;
}

/** Reads a picked or dropped file, refusing one over the size limit before reading it. */
export async function readRunFile(
  file: Pick<File, 'name' | 'size' | 'text'>,
  maxBytes = MAX_RUN_FILE_BYTES,
): Promise<string> {
  if (file.size > maxBytes) throw tooBig(file.name, file.size, maxBytes);
  try {
    return await file.text();
  } catch (e) {
    throw new ImportError(`${safeText(file.name, 200)} could not be read: ${safeText(errorText(e))}`, { cause: e });
  }
}

/** A `?run=` server that sends nothing for this long (before the headers or mid-body) is given up on. */
export const FETCH_STALL_MS = 30_000;
/**
 * And one that is still sending after this long: a server dripping a byte now and then never
 * stalls, but 50 MB (the size limit) arrive well within this on any link a page is used on.
 */
export const FETCH_TOTAL_MS = 120_000;

/**
 * Fetches a shared run file (`?run=<url>`). Refuses an HTTP error, stops reading once the
 * body passes the size limit instead of buffering an arbitrarily large download, and gives up
 * on a server that stalls (no data for `stallMs`) or is still sending after `totalMs`, instead of
 * leaving the import pending for as long as the server likes.
 */
export async function fetchRunText(
  url: string,
  fetchFn: typeof fetch = fetch,
  maxBytes = MAX_RUN_FILE_BYTES,
  stallMs = FETCH_STALL_MS,
  totalMs = FETCH_TOTAL_MS,
): Promise<string> {
  const shown = safeText(url, 200);
  const ctl = new AbortController();
  let timer: ReturnType<typeof setTimeout> | undefined;
  let stalled: () => void = () => {};
  const stall = new Promise<never>((_, reject) => {
    stalled = () =>
      reject(
        new ImportError(
          `${shown} stopped sending: nothing arrived for ${Math.round(stallMs / 1000)} s, so the import was cancelled. Try again, or download the file and open it here.`,
        ),
      );
  });
  stall.catch(() => {});
  // The overall limit rejects through the same race as a stall.
  const overall = setTimeout(() => {
    stalled = () => {};
    rejectTotal();
    ctl.abort();
  }, totalMs);
  let rejectTotal: () => void = () => {};
  const total = new Promise<never>((_, reject) => {
    rejectTotal = () =>
      reject(
        new ImportError(
          `${shown} was still arriving after ${Math.round(totalMs / 1000)} s (the server sends it very slowly), so the import was cancelled. Try again, or download the file and open it here.`,
        ),
      );
  });
  total.catch(() => {});
  const arm = () => {
    clearTimeout(timer);
    // The stall error first: the abort then rejects the pending read, which the race has already settled.
    timer = setTimeout(() => {
      stalled();
      ctl.abort();
    }, stallMs);
  };
  /** `p`, or the stall error once nothing has arrived for stallMs. */
  const watched = <T>(p: Promise<T>): Promise<T> => {
    arm();
    return Promise.race([p, stall, total]);
  };
  try {
    return await fetchBody(url, shown, fetchFn, maxBytes, ctl.signal, watched);
  } finally {
    clearTimeout(timer);
    clearTimeout(overall);
  }
}

async function fetchBody(
  url: string,
  shown: string,
  fetchFn: typeof fetch,
  maxBytes: number,
  signal: AbortSignal,
  watched: <T>(p: Promise<T>) => Promise<T>,
): Promise<string> {
  let res: Response;
  try {
    res = await watched(fetchFn(url, { signal }));
  } catch (e) {
    if (e instanceof ImportError) throw e;
    throw new ImportError(
      `${shown} could not be fetched (${safeText(errorText(e))}). Is the address right, and does its server allow cross-origin requests (CORS)?`,
      { cause: e },
    );
  }
  if (!res.ok)
    throw new ImportError(
      `${shown} could not be fetched: HTTP ${res.status}${res.statusText ? ` ${safeText(res.statusText, 100)}` : ''}.`,
    );
  const declared = Number(res.headers.get('content-length'));
  if (Number.isFinite(declared) && declared > maxBytes) throw tooBig(url, declared, maxBytes);
  if (!res.body) return watched(res.text());
  const reader = res.body.getReader();
  const chunks: Uint8Array[] = [];
  let total = 0;
  for (;;) {
    let step;
    try {
      step = await watched(reader.read());
    } catch (e) {
      void reader.cancel().catch(() => {});
      throw e;
    }
    const { done, value } = step;
    if (done) break;
    total += value.byteLength;
    if (total > maxBytes) {
      await reader.cancel();
      throw tooBig(url, total, maxBytes);
    }
    chunks.push(value);
  }
  const all = new Uint8Array(total);
  let o = 0;
  for (const c of chunks) {
    all.set(c, o);
    o += c.byteLength;
  }
  return new TextDecoder('utf-8').decode(all);
}
