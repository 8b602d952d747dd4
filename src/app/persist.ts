/**
 * The page's boundary with the runs library (src/app/store, src/app/runs): every run started
 * here is created in the IndexedDB store when Evolve starts, each completed generation is
 * appended as it completes (one transaction each, so a closed tab loses at most the generation
 * in progress), how the run ended (stopped, failed) is written when it ends, the runs panel is
 * mounted, and its Resume button continues a stored run here.
 *
 * Storage problems never stop an evolution: the run goes on, unsaved, with a visible warning.
 * That includes a run started while the store is still opening (another tab of an older
 * version can hold the upgrade up indefinitely): it is not saved, and the page says so.
 */
import type { GenerationRecord, RunFile } from '../core/runfile/types.ts';
import { mountRuns } from './runs/mount.ts';
import { openRunStore, type RunStore } from './store/run-store.ts';
import { RunLockedError, runLocked, tryLockRun, type RunLock } from './store/run-lock.ts';
import type { RunSink } from '../core/runfile/lifecycle.ts';
import type { RunSinks } from './model/evolve-controller.ts';
import type { Evaluator } from '../workers/evaluator.ts';
import { createReplayView, type ReplayRun, type ReplayView } from './replay/replay-view.ts';
import type { PlayView } from './play/play-view.ts';
import { errorText } from '../core/util/error-text.ts';

export interface Persistence {
  /** The store as the sink of one run: a new one (null) or the stored run it continues. Reports its own failures; never rejects but to refuse a run another tab holds. */
  sinks: RunSinks;
  /** Id of the stored run being evolved (null: not stored). */
  readonly currentId: string | null;
  /** Settles once the store is open or has failed to open (never rejects). */
  readonly ready: Promise<void>;
  /** Opens the page's replay view on a run (the fitness chart's clicks); works without the store too. */
  replay(run: ReplayRun, generation?: number, candidate?: number): Promise<void>;
}

export interface PersistOptions {
  /** The page's evaluator: the runs panel's replays run there, ahead of an evolution's queued work. */
  pool: Evaluator;
  /** Resume: the stored run `id` should continue in the page. */
  onResume(id: string, run: RunFile): void;
  /** A message for the person (storage failures). */
  notify(level: 'warning' | 'error', text: string): void;
  /** The replay view over the page opened (true) or closed (false). */
  onReplayOpen?(open: boolean): void;
  /** The page's play mode, for the replay's Play live. */
  play?: PlayView;
  /** Store name (tests use their own database). */
  dbName?: string;
}

/** Opens the store in the background and returns at once; the sink knows whether it is open yet. */
export function setupPersistence(panel: HTMLElement, opts: PersistOptions): Persistence {
  let store: RunStore | null = null;
  /** Why runs are not saved (null: the store is open, or still opening). */
  let unavailable: string | null = null;
  let opening = true;
  let refresh: () => Promise<void> = async () => {};
  // One replay view for the runs panel and the fitness chart (one overlay, one borrowed canvas).
  let replay: ReplayView | null = null;
  const replayView = (): ReplayView =>
    (replay ??= createReplayView(panel.ownerDocument, {
      pool: opts.pool,
      play: opts.play,
      onOpenChange: opts.onReplayOpen,
    }));

  const ready = openRunStore(opts.dbName, {
    onBlocked: () =>
      opts.notify(
        'warning',
        'The run database is waiting for another tab of this page (an older version) to close it: until that tab is closed or reloaded, runs started here are not saved.',
      ),
    onVersionChange: () =>
      opts.notify(
        'warning',
        'The run database was upgraded in another tab, so this tab has let go of it: runs are no longer saved here. Reload the page to keep saving runs.',
      ),
  })
    .then(
      (s) => {
        store = s;
        const panelApi = mountRuns(panel, {
          store: s,
          onResume: async (id) => {
            // The run this tab evolves holds its lock too: the page answers that one itself.
            if (!(lock && currentId === id) && (await runLocked(id))) return 'locked';
            s.getRun(id).then(
              (run) => opts.onResume(id, run),
              (e) => opts.notify('error', `Could not load the run to resume: ${errorText(e)}`),
            );
            return 'resuming';
          },
          pool: opts.pool,
          onReplayOpen: opts.onReplayOpen,
          // Evolved here while this tab holds its lock (from begin to end).
          liveId: () => (lock ? currentId : null),
          replayView,
        });
        refresh = () => panelApi.refresh();
      },
      (e) => {
        unavailable = errorText(e);
        const p = panel.ownerDocument.createElement('p');
        p.className = 'runs-unavailable';
        p.textContent = `Runs cannot be saved in this browser: ${unavailable}`;
        panel.append(p);
      },
    )
    .catch((e) => opts.notify('error', `The runs panel could not start: ${errorText(e)}`))
    .finally(() => {
      opening = false;
    });

  let currentId: string | null = null;
  /** Set after a failed write: later generations would be refused as out of order anyway. */
  let broken = false;
  /** The store the current run is saved in: a store that opens mid-run does not pick the run up halfway. */
  let runStore: RunStore | null = null;
  /** This tab's hold on the stored run it evolves (see store/run-lock.ts). */
  let lock: RunLock | null = null;
  const letGo = () => {
    lock?.release();
    lock = null;
  };

  /** One run at a time: the page evolves one run, so the sinks share this state. */
  const sinkFor = (resumeId: string | null): RunSink => ({
    async begin(run: RunFile) {
      broken = false;
      currentId = null;
      letGo();
      runStore = store;
      if (!runStore) {
        const why =
          unavailable ??
          (opening
            ? 'the run database has not opened yet (another tab of this page may be holding it)'
            : 'the run database is not available');
        opts.notify('warning', `This run is not being saved: ${why}.`);
        return;
      }
      if (resumeId !== null) {
        // Checked when Resume was pressed; taken now (another tab may have been quicker).
        lock = await tryLockRun(resumeId);
        if (!lock)
          throw new RunLockedError(
            'this run is being evolved in another tab of this page: continue it there, or stop it there first',
          );
        currentId = resumeId;
      } else {
        try {
          currentId = await runStore.createRun(run);
          lock = await tryLockRun(currentId);
        } catch (e) {
          broken = true;
          opts.notify('warning', `This run is not being saved: ${errorText(e)}`);
        }
      }
      await refresh();
    },
    async generation(record: GenerationRecord, run: RunFile) {
      if (!runStore || currentId === null || broken) return;
      try {
        await runStore.appendGeneration(currentId, record, run.best, run.status, run.stopReason);
      } catch (e) {
        broken = true;
        opts.notify(
          'warning',
          `Generation ${record.index + 1} could not be saved, so this run is saved only up to generation ${record.index}: ${errorText(e)}`,
        );
      }
      await refresh();
    },
    async end(run: RunFile) {
      if (!runStore || currentId === null || broken) {
        letGo();
        return;
      }
      try {
        // Checked against the generations this tab saved: if another tab has moved the run on, its status is not ours to set.
        await runStore.setStatus(currentId, run.status, run.stopReason, run.generations.length);
      } catch (e) {
        opts.notify(
          'warning',
          `The run's end (${run.status}) could not be saved; its completed generations are: ${errorText(e)}`,
        );
      } finally {
        letGo();
      }
      await refresh();
    },
  });
  return {
    sinks: sinkFor,
    ready,
    get currentId() {
      return currentId;
    },
    replay: (run, g, c) => replayView().open(run, g, c),
  };
}
