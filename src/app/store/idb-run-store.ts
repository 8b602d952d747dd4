/** The browser's run store (run-store.ts), on the IndexedDB database of run-db.ts. */
import type { IDBPDatabase } from 'idb';
import {
  RunFileError,
  validateRunFile,
  type BestGenome,
  type GenerationRecord,
  type RunFile,
} from '../../core/runfile/index.ts';
import { StoreError, toStoreError } from '../model/store-errors.ts';
import { defaultRunName, runIdentity, uniqueName } from '../model/naming.ts';
import {
  ALL,
  commitError,
  DEFAULT_DB_NAME,
  generationRange,
  openRunDb,
  together,
  type RunHeader,
  type RunRecord,
  type RunsDb,
  type StoreName,
  type SummaryRecord,
  type WriteTx,
} from './run-db.ts';
import type { RunStore, RunStoreOptions, RunSummary } from './run-store.ts';

const MAX_NAME_LENGTH = 200;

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
    const db = await openRunDb(dbName, opts, (reason) => store?.shutDown(reason));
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
      const [sum, rec] = await storedRun(
        tx,
        id,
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
        () => tx.objectStore('runs').put(rec),
        () => tx.objectStore('summaries').put(sum),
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
      const [sum, rec] = await storedRun(
        tx,
        id,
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
        () => tx.objectStore('runs').put(rec),
        () => tx.objectStore('summaries').put(sum),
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

/** Run `id`'s summary and header, read together in a write transaction; neither there: a not-found StoreError saying `missing`. */
async function storedRun(tx: WriteTx, id: string, missing: string): Promise<[SummaryRecord, RunRecord]> {
  const [sum, rec] = await together(
    () => tx.objectStore('summaries').get(id),
    () => tx.objectStore('runs').get(id),
  );
  if (!sum || !rec) throw new StoreError('not-found', missing);
  return [sum, rec];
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
