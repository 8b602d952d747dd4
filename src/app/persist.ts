/**
 * The page's boundary with the runs library (src/app/store, src/app/runs): every run started
 * here is created in the IndexedDB store when Evolve starts, each completed generation is
 * appended as it completes (one transaction each, so a closed tab loses at most the generation
 * in progress), the runs panel is mounted, and its Resume button continues a stored run here.
 *
 * Storage problems never stop an evolution: the run goes on, unsaved, with a visible warning.
 */
import type { GenerationRecord, RunFile } from '../core/runfile/types.ts';
import { mountRuns } from './runs/mount.ts';
import { openRunStore, type RunStore } from './store/run-store.ts';
import type { RunSink } from './evolve-controller.ts';
import { createBrowserPool, lazyPool } from './browser-pool.ts';

export interface Persistence {
  sink: RunSink;
  /** Id of the stored run being evolved (null: not stored). */
  readonly currentId: string | null;
}

export interface PersistOptions {
  /** Resume: the stored run `id` should continue in the page. */
  onResume(id: string, run: RunFile): void;
  /** A message for the person (storage failures). */
  notify(level: 'warning' | 'error', text: string): void;
  /** Store name (tests use their own database). */
  dbName?: string;
}

function text(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

export async function setupPersistence(panel: HTMLElement, opts: PersistOptions): Promise<Persistence> {
  let store: RunStore | null = null;
  let refresh: () => Promise<void> = async () => {};
  try {
    store = await openRunStore(opts.dbName);
  } catch (e) {
    const p = panel.ownerDocument.createElement('p');
    p.className = 'runs-unavailable';
    p.textContent = `Runs cannot be saved in this browser: ${text(e)}`;
    panel.append(p);
  }
  if (store) {
    const s = store;
    const panelApi = mountRuns(panel, {
      store: s,
      onResume: (id) => {
        s.getRun(id).then((run) => opts.onResume(id, run), (e) => opts.notify('error', `Could not load the run to resume: ${text(e)}`));
      },
      // Replays get their own single worker, started on first use: they neither queue behind
      // nor get cancelled with the evolution's simulations.
      pool: lazyPool(() => createBrowserPool(1)),
    });
    refresh = () => panelApi.refresh();
  }

  let currentId: string | null = null;
  /** Set after a failed write: later generations would be refused as out of order anyway. */
  let broken = false;

  const sink: RunSink = {
    async begin(run: RunFile, resumeId: string | null) {
      broken = false;
      currentId = resumeId;
      if (!store) return;
      if (resumeId === null) {
        try {
          currentId = await store.createRun(run);
        } catch (e) {
          broken = true;
          opts.notify('warning', `This run is not being saved: ${text(e)}`);
        }
      }
      await refresh();
    },
    async generation(record: GenerationRecord, run: RunFile) {
      if (!store || currentId === null || broken) return;
      try {
        await store.appendGeneration(currentId, record, run.best, run.status, run.stopReason);
      } catch (e) {
        broken = true;
        opts.notify('warning', `Generation ${record.index + 1} could not be saved, so this run is saved only up to generation ${record.index}: ${text(e)}`);
      }
      await refresh();
    },
  };
  return { sink, get currentId() { return currentId; } };
}
