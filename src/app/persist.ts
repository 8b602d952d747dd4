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
import type { EarlyLink } from './share/early-link.ts';
import { openRunStore } from './store/idb-run-store.ts';
import { StoreError, type RunStore } from './store/run-store.ts';

/** A failed save is tried again this often (besides with every new generation). */
const RETRY_MS = 5000;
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
  /** The link the page was opened by, read and its episode started before the page was built (share/early-link.ts). */
  early?: EarlyLink | null;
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
          early: opts.early,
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
  /** The store refused the run for good (another tab moved it on, or it was deleted): saving stops. */
  let broken = false;
  /** The store the current run is saved in: a store that opens mid-run does not pick the run up halfway. */
  let runStore: RunStore | null = null;
  /** This tab's hold on the stored run it evolves (see store/run-lock.ts). */
  let lock: RunLock | null = null;
  /**
   * What is stored of the current run (its first `saved` generations), and the run as the page
   * has it: a failed save (a full disk, a quota) is retried with the next generation and every
   * RETRY_MS, writing every generation still missing, so nothing is lost once storage frees up.
   */
  let saved = 0;
  let latest: RunFile | null = null;
  let failing = false;
  let ended = false;
  let retry: ReturnType<typeof setInterval> | null = null;
  const letGo = () => {
    lock?.release();
    lock = null;
  };
  const stopRetrying = () => {
    if (retry !== null) clearInterval(retry);
    retry = null;
  };

  /** How much of this run the store holds now (null: none of it, e.g. deleted in another tab). */
  const storedCount = async (id: string): Promise<number | null> => {
    try {
      return (await runStore!.listRuns()).find((r) => r.id === id)?.generations ?? null;
    } catch {
      return null;
    }
  };

  /**
   * Writes what the store is missing of `run` (the run itself if it could not be created, then
   * every generation not stored yet, in order, then its end once it has ended). True when the
   * store holds all of it.
   */
  const flush = async (run: RunFile): Promise<boolean> => {
    if (!runStore || broken) return false;
    try {
      if (currentId === null) {
        currentId = await runStore.createRun(run);
        saved = run.generations.length;
        lock = await tryLockRun(currentId);
      }
      for (const record of run.generations.slice(saved)) {
        await runStore.appendGeneration(currentId, record, run.best, run.status, run.stopReason);
        saved = record.index + 1;
      }
      if (ended) await runStore.setStatus(currentId, run.status, run.stopReason, run.generations.length);
    } catch (e) {
      // Another tab moved the run on, or it was deleted: retrying cannot help, and must not write over that.
      const final = e instanceof StoreError && (e.code === 'conflict' || e.code === 'not-found');
      const have = currentId === null ? null : await storedCount(currentId);
      if (!failing || final) {
        const at = saved < run.generations.length ? `Generation ${saved}` : `The run's end (${run.status})`;
        const kept =
          have === null
            ? 'nothing of this run is stored'
            : `the stored run has ${have === 0 ? 'no generations' : `generations 0-${have - 1}`}`;
        opts.notify(
          'warning',
          `${at} could not be saved: ${errorText(e)}. So far ${kept}; ${final ? 'saving has stopped for this run' : 'saving is retried with every generation and every few seconds, and the page says when it has caught up'}.`,
        );
      }
      failing = true;
      if (final) {
        broken = true;
        stopRetrying();
      } else if (retry === null) retry = setInterval(() => void retryNow(), RETRY_MS);
      return false;
    }
    if (failing)
      opts.notify(
        'warning',
        `Saving works again: all ${run.generations.length} generation${run.generations.length === 1 ? '' : 's'} of this run are stored${ended ? ', and how it ended' : ''}.`,
      );
    failing = false;
    stopRetrying();
    return true;
  };
  let flushing: Promise<boolean> | null = null;
  /** One flush at a time: a timer's retry and a new generation never write the same generation twice. */
  const flushOnce = (run: RunFile): Promise<boolean> =>
    (flushing ??= flush(run).finally(() => {
      flushing = null;
    }));
  const retryNow = async () => {
    if (!latest || flushing) return;
    if ((await flushOnce(latest)) && ended) {
      letGo();
      await refresh();
    }
  };

  /** One run at a time: the page evolves one run, so the sinks share this state. */
  const sinkFor = (resumeId: string | null): RunSink => ({
    async begin(run: RunFile) {
      // A new run: the last one's unsaved rest gets one last try, then is let go.
      if (latest && failing) await flushOnce(latest);
      stopRetrying();
      broken = false;
      failing = false;
      ended = false;
      currentId = null;
      latest = run;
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
        saved = run.generations.length;
      } else {
        saved = 0;
        await flushOnce(run);
      }
      await refresh();
    },
    async generation(_record: GenerationRecord, run: RunFile) {
      latest = run;
      if (!runStore || broken) return;
      await flushOnce(run);
      await refresh();
    },
    async end(run: RunFile) {
      latest = run;
      ended = true;
      if (!runStore || broken) {
        letGo();
        return;
      }
      // Not saved yet: the lock stays while the retries go on (another tab must not take the run halfway).
      if (await flushOnce(run)) letGo();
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
