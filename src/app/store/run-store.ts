/**
 * The run store: what the page keeps of its runs (the library, resumable runs) and the promises
 * it makes: a completed generation is stored whole or not at all, generations are stored in
 * order, and two tabs on one run cannot interleave. The browser's store is IndexedDB's
 * (idb-run-store.ts, its layout in run-db.ts).
 */
import type { BestGenome, GenerationRecord, RunFile } from '../../core/runfile/index.ts';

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
