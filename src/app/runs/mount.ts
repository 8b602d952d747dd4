/**
 * The runs library panel: stored runs with rename / delete / export / resume / replay, an
 * opened run's generations and chart, import (file input, drop on the page, `?run=<url>`), and
 * the replay mode. Every failure lands in the panel's message area.
 */
import type { Evaluator } from '../../workers/evaluator.ts';
import type { RunStore, RunSummary } from '../store/run-store.ts';
import { createReplayView, type ReplayView } from '../replay/replay-view.ts';
import { exportRun } from './export-run.ts';
import { wireImports } from './import-ui.ts';
import { createMessageArea, errorText } from './messages.ts';
import { createRunDetail } from './run-detail.ts';
import { renderRunsTable } from './runs-table.ts';
import {
  knownMotion,
  loadWalkerRun,
  SHIPPED_RUNS,
  storeWalker,
  warmEngine,
  WalkerFiles,
  type ShippedRunKey,
} from './watch-walker.ts';
import { mountLinks, type Links } from '../share/links.ts';
import type { EarlyLink } from '../share/early-link.ts';
import './runs.css';

export interface RunsContext {
  store: RunStore;
  /** Resume the stored run `id` here; 'locked': another tab is evolving it (nothing was started). */
  onResume(id: string): Promise<'resuming' | 'locked'>;
  /** The page's one evaluator: replays go ahead of an evolution's queued work there. */
  pool: Evaluator;
  /** The replay view (over the whole page) opened or closed: the page stops drawing what it hides. */
  onReplayOpen?(open: boolean): void;
  /** The page's one replay view, when the page shares it (the fitness chart opens it too). */
  replayView?(): ReplayView;
  /** The stored run this tab is evolving now (null: none): its card says so. */
  liveId?(): string | null;
  /** The link the page was opened by, read before the page was built (share/early-link.ts). */
  early?: EarlyLink | null;
}

export function mountRuns(panel: HTMLElement, ctx: RunsContext): { refresh(): Promise<void> } {
  const doc = panel.ownerDocument;
  const { store } = ctx;
  panel.classList.add('runs-panel');

  const header = doc.createElement('div');
  header.className = 'runs-header';
  const h2 = doc.createElement('h2');
  h2.textContent = 'Runs';
  const importLabel = doc.createElement('label');
  importLabel.className = 'runs-import';
  importLabel.title =
    'Import a run file (.json) written by this page or by npm run headless. You can also drop a file anywhere on the page, or open the page with ?run=<url>.';
  const input = doc.createElement('input');
  input.type = 'file';
  input.accept = '.json,application/json';
  input.multiple = true;
  input.dataset.testid = 'import-run';
  importLabel.append('Import run file', input);
  const hint = doc.createElement('span');
  hint.className = 'runs-hint';
  hint.textContent = 'or drop one on the page';
  header.append(h2, importLabel, hint);

  const messages = createMessageArea(doc);
  const list = doc.createElement('div');
  list.className = 'runs-list';
  const detail = createRunDetail(
    doc,
    (id, g, c) => void openReplay(id, g, c).catch(fail(`Could not replay generation ${g}`)),
  );
  panel.append(header, messages.el, list, detail.el);

  detail.el.addEventListener('run-detail-hidden', () => {
    for (const tr of Array.from(list.querySelectorAll('.run-open'))) tr.classList.remove('run-open');
  });

  /** The shipped walker's files, fetched once for this page (watch-walker.ts). */
  const walkerFiles = new WalkerFiles();
  let replay: ReplayView | null = null;
  let runs: RunSummary[] = [];

  let links: Links | null = null;
  const fail = (what: string) => (e: unknown) => messages.show('error', `${what}: ${errorText(e)}`);

  async function openDetail(id: string): Promise<void> {
    const r = runs.find((x) => x.id === id);
    const run = await store.getRun(id);
    detail.show(id, r?.name ?? id, run);
    for (const tr of Array.from(list.querySelectorAll<HTMLElement>('[data-run-id]')))
      tr.classList.toggle('run-open', tr.dataset.runId === id);
  }

  const replayView = (): ReplayView =>
    (replay ??= ctx.replayView?.() ?? createReplayView(doc, { pool: ctx.pool, onOpenChange: ctx.onReplayOpen }));

  async function openReplay(id: string, generation?: number, candidate?: number): Promise<void> {
    const name = runs.find((x) => x.id === id)?.name ?? id;
    const run = await store.getRun(id);
    await replayView().open({ id, name, run }, generation, candidate);
  }

  async function resume(r: RunSummary): Promise<void> {
    if ((await ctx.onResume(r.id)) === 'resuming') return;
    const view = await messages.ask(
      `"${r.name}" is being evolved in another tab of this page, so it cannot be resumed here. Continue it in that tab, or look at it here, read-only.`,
      [
        { label: 'View read-only', value: true },
        { label: 'Dismiss', value: false },
      ],
    );
    if (view) await openDetail(r.id);
  }

  const actions = {
    open: (r: RunSummary) => void openDetail(r.id).catch(fail(`Could not open "${r.name}"`)),
    replay: (r: RunSummary) => void openReplay(r.id).catch(fail(`Could not replay "${r.name}"`)),
    resume: (r: RunSummary) => void resume(r).catch(fail(`Could not resume "${r.name}"`)),
    link: (r: RunSummary) => {
      const url = links?.storedHref(r.id);
      if (url)
        void copyText(url).then((copied) =>
          messages.show(
            'success',
            `${copied ? 'Copied the link' : 'The link'} to "${r.name}" in this browser (it opens only here; to share the run, export it): ${url}`,
          ),
        );
    },
    exportRun: (r: RunSummary) =>
      void exportRun(store, r.id, r.name, doc)
        .then((file) => messages.show('success', `Exported "${r.name}" as ${file}.`))
        .catch(fail(`Could not export "${r.name}"`)),
    rename: async (r: RunSummary, name: string) => {
      try {
        await store.renameRun(r.id, name);
      } catch (e) {
        fail(`Could not rename "${r.name}"`)(e);
      }
      await refresh();
    },
    remove: async (r: RunSummary) => {
      try {
        await store.deleteRun(r.id);
        if (detail.runId === r.id) detail.hide();
        messages.show('info', `Deleted "${r.name}".`);
      } catch (e) {
        fail(`Could not delete "${r.name}"`)(e);
      }
      await refresh();
    },
  };

  // Refreshes run one after another, so an older listing never overwrites a newer one.
  let chain: Promise<void> = Promise.resolve();
  function refresh(): Promise<void> {
    chain = chain.then(async () => {
      try {
        runs = await store.listRuns();
      } catch (e) {
        fail('Could not list the stored runs')(e);
        return;
      }
      list.replaceChildren(renderRunsTable(doc, runs, actions, detail.runId, ctx.liveId?.() ?? null));
      const open = detail.runId && runs.find((r) => r.id === detail.runId);
      if (open && open.generations !== detail.generations)
        await openDetail(open.id).catch(fail(`Could not update "${open.name}"`));
    });
    return chain;
  }

  wireImports({
    input,
    dropTarget: doc.body,
    store,
    messages,
    onImported: async (outcome) => {
      await refresh();
      await openDetail(outcome.id).catch(fail('Could not open the imported run'));
    },
  });

  /**
   * The walker plays from the file shipped with the page, not from the store: the overlay covers
   * the page on the click, the shipped motion plays as soon as the two small files are here (they
   * are fetched while the page is idle), the re-simulation's check runs meanwhile, and the run is
   * stored in the library (one transaction) once the check is done.
   */
  // The other shipped runs (SHIPPED_RUNS) the same way, without a shipped motion: the replay
  // shows its pending state until the re-simulation has the poses.
  async function watchWalker(key: ShippedRunKey = 'walker', g?: number, c?: number): Promise<void> {
    const { name, file } = SHIPPED_RUNS[key];
    const view = replayView();
    view.showPending(name, `loading ${file} …`);
    // Another candidate than its best (a link to one): no shipped motion for it.
    const files = key === 'walker' ? walkerFiles.get() : null;
    const run = files?.run ?? loadWalkerRun(fetch, key);
    const motion = files ? await files.motion : null;
    if (motion && !view.el.hidden)
      view.showPending(name, "playing the walker's recorded motion; reading its run file to check it …", motion);
    const w = await run;
    try {
      // Closed while loading: nothing more to show (the run is still stored).
      if (!view.el.hidden) {
        const gen = g ?? w.generation,
          cand = c ?? (g === undefined || g === w.generation ? w.candidate : undefined);
        const best = gen === w.generation && cand === w.candidate;
        await view.open(
          { id: file, name, run: w.run },
          gen,
          cand,
          best ? (knownMotion(w, motion) ?? undefined) : undefined,
        );
        messages.show(
          'success',
          `Replaying ${file}: generation ${gen}, candidate ${view.shown?.candidate ?? cand}, re-simulated here and checked against its record.`,
        );
      }
    } finally {
      // Stored after the check, not beside it: writing the run's generations (and its first
      // frames) would hold up the genome's rebuild on the main thread, and so the verdict.
      await storeWalker(store, w.text, key, w.run).then(
        () => refresh(),
        fail(`Could not keep ${file} in the runs list`),
      );
    }
  }
  /**
   * "Play with a walker" (?watch=course&play): play mode on the course walker, the shipped walker
   * that was evolved to turn (the walker and the robust walker fall at a flag moved 90 degrees
   * aside: docs/page.md), once its replay has re-simulated the candidate (open() resolves then),
   * through the Play toggle's own click; not if the replay was closed meanwhile.
   */
  async function playWhenWatched(watched: Promise<void>): Promise<void> {
    await watched;
    const view = replayView(),
      b = view.el.querySelector<HTMLButtonElement>('[data-testid="play-toggle"]');
    if (b && !b.disabled && !view.el.hidden) b.click();
  }

  // The walker's files are read before the click asks for them (most visitors' first look), and
  // its first second simulated once so the check does not pay the engine's first-episode cost.
  if (doc.defaultView) walkerFiles.prefetch(doc.defaultView, (w) => void warmEngine(ctx.pool, w));
  const listed = refresh();
  // The address opens what it names (share/links.ts): a shipped run at once (it does not need the
  // listing), a run file or a stored run once the library is listed; the header's links go through it.
  links = mountLinks({
    doc,
    early: ctx.early ?? null,
    replayView,
    store,
    messages,
    listed,
    storedName: (id) => runs.find((r) => r.id === id)?.name,
    refresh,
    watch: (key, play, g, c) => {
      const watched = watchWalker(key, g, c);
      return play ? playWhenWatched(watched) : watched;
    },
  });

  return { refresh };
}

/** Copies `text` to the clipboard when the page may (true), else false (the caller shows it). */
async function copyText(text: string): Promise<boolean> {
  try {
    await navigator.clipboard.writeText(text);
    return true;
  } catch {
    return false;
  }
}
