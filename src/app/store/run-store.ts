/**
 * The browser's run store, on IndexedDB (via `idb`).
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
import {
  RunFileError,
  validateRunFile,
  type BestGenome,
  type GenerationRecord,
  type RunFile,
} from '../../core/runfile/index.ts';
import { StoreError, toStoreError } from '../model/store-errors.ts';
import { defaultRunName, runIdentity, uniqueName } from '../model/naming.ts';

export { StoreError } from '../model/store-errors.ts';

export interface RunSummary {
  id: string;
  name: string;
  createdAt: string;
  task: string;
  encoding: string;
  generations: number;
  best: number | null;
  status: RunFile['status'];
}

export interface RunStore {
  /** Stores header + any generations of `run` in one transaction; returns the new id. A name already in use gets a " (2)" suffix. */
  createRun(run: RunFile, name?: string): Promise<string>;
  /** Stores one completed generation and the updated header, in one transaction. Refuses (StoreError 'conflict') an index that is not exactly the next one. */
  appendGeneration(
    id: string,
    record: GenerationRecord,
    best: BestGenome[],
    status: RunFile['status'],
    stopReason: string | null,
  ): Promise<void>;
  /**
   * Records how a run ended (stopped, failed, complete) in the header and the summary, in one
   * transaction. With `generations`, refuses (StoreError 'conflict') when the stored run has a
   * different number of generations: another tab has moved it on, and its status is its own.
   */
  setStatus(id: string, status: RunFile['status'], stopReason: string | null, generations?: number): Promise<void>;
  getRun(id: string): Promise<RunFile>;
  /** Newest first. */
  listRuns(): Promise<RunSummary[]>;
  renameRun(id: string, name: string): Promise<void>;
  deleteRun(id: string): Promise<void>;
  /** Stored runs that are the same run as `run` (same createdAt, seed and config): lets an import ask before duplicating. */
  findSameRun?(run: RunFile): Promise<RunSummary[]>;
  close(): void;
}

export interface RunStoreOptions {
  /** Another tab wants a newer database version: this connection has been closed. */
  onVersionChange?(): void;
  /** Opening waits for another tab that keeps an older version open. */
  onBlocked?(): void;
}

export const DEFAULT_DB_NAME = 'ragdoll-ga';
const DB_VERSION = 1;
const MAX_NAME_LENGTH = 200;

type RunHeader = Omit<RunFile, 'generations'> & { generations: [] };

/** The run file's header; heavy (it holds the best genomes verbatim), read only to rebuild the run. */
interface RunRecord {
  id: string;
  header: RunHeader;
}

/** What the library lists, kept apart from the header so listing never loads genomes. */
interface SummaryRecord extends RunSummary {
  /** createdAt + seed + config hash: the same run imported twice has the same identity. */
  identity: string;
}

interface GenerationRow {
  runId: string;
  index: number;
  record: GenerationRecord;
}

interface RunsDb extends DBSchema {
  runs: { key: string; value: RunRecord };
  summaries: { key: string; value: SummaryRecord; indexes: { identity: string } };
  generations: { key: [string, number]; value: GenerationRow };
}

type StoreName = 'runs' | 'summaries' | 'generations';
type WriteTx = IDBPTransaction<RunsDb, StoreName[], 'readwrite'>;
const ALL: StoreName[] = ['runs', 'summaries', 'generations'];

/** Opens (creating or upgrading) the run database. Rejects with a StoreError. */
export async function openRunStore(dbName: string = DEFAULT_DB_NAME, opts: RunStoreOptions = {}): Promise<RunStore> {
  if (typeof indexedDB === 'undefined') {
    throw new StoreError(
      'unavailable',
      'This browser offers no IndexedDB (private browsing or storage disabled?): runs cannot be saved.',
    );
  }
  let store: IdbRunStore | null = null;
  try {
    const db = await openDB<RunsDb>(dbName, DB_VERSION, {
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
        store?.shutDown('The run database was upgraded in another tab. Reload this page to keep saving runs.');
        opts.onVersionChange?.();
      },
      terminated() {
        store?.shutDown('The browser closed the run database (storage cleared?). Reload the page.');
      },
    });
    store = new IdbRunStore(db);
    return store;
  } catch (e) {
    throw toStoreError(e, `opening the run database "${dbName}"`);
  }
}

class IdbRunStore implements RunStore {
  private closedReason: string | null = null;

  constructor(private readonly db: IDBPDatabase<RunsDb>) {}

  shutDown(reason: string): void {
    if (this.closedReason === null) this.closedReason = reason;
    this.db.close();
  }

  close(): void {
    this.shutDown('The run store was closed.');
  }

  private live(): IDBPDatabase<RunsDb> {
    if (this.closedReason !== null) throw new StoreError('unavailable', this.closedReason);
    return this.db;
  }

  async createRun(run: RunFile, name?: string): Promise<string> {
    const gens = run.generations;
    gens.forEach((g, i) => {
      if (g.index !== i)
        throw new StoreError(
          'invalid',
          `run.generations[${i}].index is ${g.index}; generations must be numbered 0, 1, 2, ... in order`,
        );
    });
    const wanted = cleanName(name ?? defaultRunName(run), 'name');
    const id = newId();
    const header: RunHeader = { ...run, generations: [] };
    await this.write(ALL, `saving the new run "${wanted}"`, async (tx) => {
      const summaries = tx.objectStore('summaries');
      // The header and the generations do not depend on the name: issued at once, in the same
      // transaction, and awaited together (one round trip to the main thread, not one per generation).
      const g = tx.objectStore('generations');
      const writes = together(
        () => tx.objectStore('runs').add({ id, header }),
        ...gens.map((record) => () => g.add({ runId: id, index: record.index, record })),
      );
      const taken = new Set((await summaries.getAll()).map((r) => r.name));
      await summaries.add({
        id,
        name: uniqueName(wanted, taken),
        createdAt: run.createdAt,
        task: run.config.task.preset,
        encoding: run.config.task.encoding.name,
        generations: gens.length,
        best: maxBest(run.best, gens),
        status: run.status,
        identity: runIdentity(run),
      });
      await writes;
    });
    return id;
  }

  async appendGeneration(
    id: string,
    record: GenerationRecord,
    best: BestGenome[],
    status: RunFile['status'],
    stopReason: string | null,
  ): Promise<void> {
    await this.write(ALL, `saving generation ${record.index} of run ${id}`, async (tx) => {
      const summaries = tx.objectStore('summaries'),
        runs = tx.objectStore('runs');
      const [sum, rec] = await together(
        () => summaries.get(id),
        () => runs.get(id),
      );
      if (!sum || !rec)
        throw new StoreError(
          'not-found',
          `Cannot save generation ${record.index}: run ${id} is not in the store (deleted in another tab?).`,
        );
      if (record.index !== sum.generations) {
        throw new StoreError(
          'conflict',
          record.index < sum.generations
            ? `Generation ${record.index} of run "${sum.name}" is already stored (it has ${sum.generations} generations): another tab or an earlier session is running it. Nothing was written.`
            : `Generation ${record.index} cannot follow generation ${sum.generations - 1} of run "${sum.name}": generations must be saved in order. Nothing was written.`,
        );
      }
      // add() (not put) so an existing record is never overwritten even if the count were stale.
      rec.header.best = best;
      rec.header.status = status;
      rec.header.stopReason = stopReason;
      sum.generations = record.index + 1;
      sum.best = maxOf(sum.best, maxBest(best, [record]));
      sum.status = status;
      await together(
        () => tx.objectStore('generations').add({ runId: id, index: record.index, record }),
        () => runs.put(rec),
        () => summaries.put(sum),
      );
    });
  }

  async setStatus(
    id: string,
    status: RunFile['status'],
    stopReason: string | null,
    generations?: number,
  ): Promise<void> {
    await this.write(['runs', 'summaries'], `saving the status of run ${id}`, async (tx) => {
      const summaries = tx.objectStore('summaries'),
        runs = tx.objectStore('runs');
      const [sum, rec] = await together(
        () => summaries.get(id),
        () => runs.get(id),
      );
      if (!sum || !rec)
        throw new StoreError(
          'not-found',
          `Cannot save the status of run ${id}: it is not in the store (deleted in another tab?).`,
        );
      if (generations !== undefined && sum.generations !== generations) {
        throw new StoreError(
          'conflict',
          `Run "${sum.name}" has ${sum.generations} stored generations, not ${generations}: another tab or session is running it, so its status was left alone.`,
        );
      }
      rec.header.status = status;
      rec.header.stopReason = stopReason;
      sum.status = status;
      await together(
        () => runs.put(rec),
        () => summaries.put(sum),
      );
    });
  }

  async getRun(id: string): Promise<RunFile> {
    return this.read(`reading run ${id}`, async () => {
      const tx = this.live().transaction(ALL, 'readonly');
      // Three independent reads, issued together.
      const [sum, rec, rows] = await together(
        () => tx.objectStore('summaries').get(id),
        () => tx.objectStore('runs').get(id),
        () => tx.objectStore('generations').getAll(generationRange(id)),
        () => tx.done,
      );
      if (!sum || !rec) throw new StoreError('not-found', `Run ${id} is not in the store (deleted in another tab?).`);
      const generations = rows.map((r, i) => {
        if (r.index !== i)
          throw new StoreError(
            'corrupt',
            `Run "${sum.name}" is damaged: generation ${i} is missing from the store (found ${r.index} in its place).`,
          );
        return r.record;
      });
      if (generations.length !== sum.generations) {
        throw new StoreError(
          'corrupt',
          `Run "${sum.name}" is damaged: it counts ${sum.generations} generations but ${generations.length} are stored.`,
        );
      }
      // Spreading the header keeps its field order, with the placeholder replaced in place.
      const run = { ...rec.header, generations } as RunFile;
      // Checked like a file (storage can be edited or damaged outside this page); the stored
      // object itself is returned, so an export is the imported file byte for byte.
      try {
        validateRunFile(run);
      } catch (e) {
        if (!(e instanceof RunFileError)) throw e;
        throw new StoreError('corrupt', `Run "${sum.name}" is damaged: ${e.message}`);
      }
      return run;
    });
  }

  async listRuns(): Promise<RunSummary[]> {
    return this.read('listing the stored runs', async () => {
      const all = await this.live().getAll('summaries');
      return all
        .map(summary)
        .sort((a, b) =>
          a.createdAt < b.createdAt ? 1 : a.createdAt > b.createdAt ? -1 : a.name.localeCompare(b.name),
        );
    });
  }

  async findSameRun(run: RunFile): Promise<RunSummary[]> {
    return this.read('looking for an existing copy of the run', async () => {
      const all = await this.live().getAllFromIndex('summaries', 'identity', runIdentity(run));
      return all.map(summary);
    });
  }

  async renameRun(id: string, name: string): Promise<void> {
    const clean = cleanName(name, 'the new name');
    await this.write(['summaries'], `renaming run ${id}`, async (tx) => {
      const summaries = tx.objectStore('summaries');
      const sum = await summaries.get(id);
      if (!sum)
        throw new StoreError('not-found', `Cannot rename: run ${id} is not in the store (deleted in another tab?).`);
      sum.name = clean;
      await summaries.put(sum);
    });
  }

  async deleteRun(id: string): Promise<void> {
    await this.write(ALL, `deleting run ${id}`, async (tx) => {
      const summaries = tx.objectStore('summaries');
      if (!(await summaries.getKey(id)))
        throw new StoreError(
          'not-found',
          `Cannot delete: run ${id} is not in the store (already deleted in another tab?).`,
        );
      await tx.objectStore('generations').delete(generationRange(id));
      await tx.objectStore('runs').delete(id);
      await summaries.delete(id);
    });
  }

  /**
   * Runs `body` in one readwrite transaction and waits for the commit. On any failure the
   * transaction is aborted, so requests already issued are rolled back, and the error becomes a
   * StoreError.
   */
  private async write(stores: StoreName[], what: string, body: (tx: WriteTx) => Promise<void>): Promise<void> {
    let tx: WriteTx | null = null;
    try {
      const t: WriteTx = this.live().transaction(stores, 'readwrite');
      tx = t;
      // Quota errors often surface only at commit: keep tx.done observed from the start.
      const done = t.done;
      done.catch(() => {});
      await body(t);
      await done;
    } catch (e) {
      if (tx) {
        try {
          tx.abort();
        } catch {
          /* already finished or aborted */
        }
      }
      throw toStoreError(commitError(tx, e), what);
    }
  }

  private async read<T>(what: string, body: () => Promise<T>): Promise<T> {
    try {
      return await body();
    } catch (e) {
      throw toStoreError(e, what);
    }
  }
}

/**
 * Promise.all for requests of one transaction, issued in order by the thunks. When one fails
 * (or throws as it is issued, e.g. a value that cannot be cloned) the transaction aborts and the
 * others reject too (AbortError): those are observed here so they do not surface as unhandled.
 */
async function together<T extends readonly unknown[]>(...issue: { [K in keyof T]: () => Promise<T[K]> }): Promise<T> {
  const issued: Promise<unknown>[] = [];
  try {
    for (const f of issue) issued.push(f());
  } finally {
    for (const r of issued) r.catch(() => {});
  }
  return Promise.all(issued) as Promise<unknown> as Promise<T>;
}

/** A transaction's own error (e.g. QuotaExceededError) says more than the AbortError it causes. */
function commitError(tx: { error: DOMException | null } | null, e: unknown): unknown {
  if (e instanceof StoreError) return e;
  const name = (e as { name?: string } | null)?.name;
  if (name === 'AbortError' && tx?.error) return tx.error;
  return e;
}

/** The RunSummary fields only (no identity), in the contract's order. */
function summary(r: SummaryRecord): RunSummary {
  return {
    id: r.id,
    name: r.name,
    createdAt: r.createdAt,
    task: r.task,
    encoding: r.encoding,
    generations: r.generations,
    best: r.best,
    status: r.status,
  };
}

function generationRange(id: string): IDBKeyRange {
  return IDBKeyRange.bound([id, -Infinity], [id, Infinity]);
}

function maxOf(a: number | null, b: number | null): number | null {
  if (a === null) return b;
  if (b === null) return a;
  return b > a ? b : a;
}

function maxBest(best: readonly BestGenome[], gens: readonly GenerationRecord[]): number | null {
  let m: number | null = null;
  for (const b of best) m = maxOf(m, Number.isFinite(b.fitness) ? b.fitness : null);
  for (const g of gens) m = maxOf(m, Number.isFinite(g.stats.best) ? g.stats.best : null);
  return m;
}

function cleanName(name: string, what: string): string {
  const s = String(name).trim();
  if (s.length === 0) throw new StoreError('invalid', `${what} is empty: a run needs a name.`);
  if (s.length > MAX_NAME_LENGTH)
    throw new StoreError('invalid', `${what} is ${s.length} characters long; at most ${MAX_NAME_LENGTH} are allowed.`);
  return s;
}

/** 128 random bits in hex; getRandomValues also works on plain http, unlike randomUUID. */
function newId(): string {
  const b = crypto.getRandomValues(new Uint8Array(16));
  return Array.from(b, (x) => x.toString(16).padStart(2, '0')).join('');
}
