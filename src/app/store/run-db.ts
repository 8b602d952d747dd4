/**
 * The run store's IndexedDB database (via `idb`): its layout and the transaction helpers.
 *
 * Three object stores:
 * - `runs`, key `id`: one record per run: the run file's header (every field but
 *   `generations`, kept as an empty placeholder so the field order of the original file
 *   survives a round trip). It holds the best genomes verbatim, so it can be large.
 * - `summaries`, key `id` (index `identity`): per run, what the library lists (name, date,
 *   task, encoding, generation count, best fitness, status) and a dedupe identity, so listing
 *   the runs never loads a genome.
 * - `generations`, key `[runId, index]`: one record per completed generation, verbatim.
 *
 * Every completed generation is written in ONE readwrite transaction over all three stores
 * (generation record + updated header + updated summary), so a closed tab or a crash leaves
 * either the whole generation or none of it. IndexedDB runs readwrite transactions with overlapping scopes one
 * after another, across tabs too, so the "is this the next generation?" check inside that
 * transaction is atomic: two tabs appending to the same run cannot interleave or overwrite.
 * How a run ended (stopped, failed) is written the same way: header and summary together.
 */
import { openDB, type DBSchema, type IDBPDatabase, type IDBPTransaction } from 'idb';
import type { GenerationRecord, RunFile } from '../../core/runfile/index.ts';
import { StoreError } from '../model/store-errors.ts';
import type { RunStoreOptions, RunSummary } from './run-store.ts';

export const DEFAULT_DB_NAME = 'ragdoll-ga';
const DB_VERSION = 1;
export type RunHeader = Omit<RunFile, 'generations'> & { generations: [] };

/** The run file's header; heavy (it holds the best genomes verbatim), read only to rebuild the run. */
export interface RunRecord {
  id: string;
  header: RunHeader;
}

/** What the library lists, kept apart from the header so listing never loads genomes. */
export interface SummaryRecord extends RunSummary {
  /** createdAt + seed + config hash: the same run imported twice has the same identity. */
  identity: string;
}

export interface GenerationRow {
  runId: string;
  index: number;
  record: GenerationRecord;
}

export interface RunsDb extends DBSchema {
  runs: { key: string; value: RunRecord };
  summaries: { key: string; value: SummaryRecord; indexes: { identity: string } };
  generations: { key: [string, number]; value: GenerationRow };
}

export type StoreName = 'runs' | 'summaries' | 'generations';
export type WriteTx = IDBPTransaction<RunsDb, StoreName[], 'readwrite'>;
export const ALL: StoreName[] = ['runs', 'summaries', 'generations'];

/**
 * Opens (creating or upgrading) the database. `shutDown` closes the store on it when another tab
 * upgrades it or the browser terminates it, with the reason later calls fail with.
 */
export function openRunDb(
  dbName: string,
  opts: RunStoreOptions,
  shutDown: (reason: string) => void,
): Promise<IDBPDatabase<RunsDb>> {
  return openDB<RunsDb>(dbName, DB_VERSION, {
    upgrade(db, oldVersion) {
      if (oldVersion < 1) {
        db.createObjectStore('runs', { keyPath: 'id' });
        db.createObjectStore('summaries', { keyPath: 'id' }).createIndex('identity', 'identity');
        db.createObjectStore('generations', { keyPath: ['runId', 'index'] });
      }
    },
    blocked() {
      opts.onBlocked?.();
    },
    // Another tab is upgrading: step aside at once so it is not blocked, and say why later calls fail.
    blocking() {
      shutDown('The run database was upgraded in another tab. Reload this page to keep saving runs.');
      opts.onVersionChange?.();
    },
    terminated() {
      shutDown('The browser closed the run database (storage cleared?). Reload the page.');
    },
  });
}

/**
 * Promise.all for requests of one transaction, issued in order by the thunks. When one fails
 * (or throws as it is issued, e.g. a value that cannot be cloned) the transaction aborts and the
 * others reject too (AbortError): those are observed here so they do not surface as unhandled.
 */
export async function together<T extends readonly unknown[]>(
  ...issue: { [K in keyof T]: () => Promise<T[K]> }
): Promise<T> {
  const issued: Promise<unknown>[] = [];
  try {
    for (const f of issue) issued.push(f());
  } finally {
    for (const r of issued) r.catch(() => {});
  }
  return Promise.all(issued) as Promise<unknown> as Promise<T>;
}

/** A transaction's own error (e.g. QuotaExceededError) says more than the AbortError it causes. */
export function commitError(tx: { error: DOMException | null } | null, e: unknown): unknown {
  if (e instanceof StoreError) return e;
  const name = (e as { name?: string } | null)?.name;
  if (name === 'AbortError' && tx?.error) return tx.error;
  return e;
}

export function generationRange(id: string): IDBKeyRange {
  return IDBKeyRange.bound([id, -Infinity], [id, Infinity]);
}
