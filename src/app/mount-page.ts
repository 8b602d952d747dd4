/**
 * The page: builds its parts in the order they depend on one another (state, status, chart,
 * pool, runs library, form, controller, live view, play, view options, render loop) and returns
 * the test hook. What the page keeps between events is one record (model/page-state.ts) changed
 * through `page.update`; the parts that show it subscribe to its fields. Everything with logic
 * lives in the modules it imports; this file only connects them.
 */
import type { RunFile } from '../core/runfile/types.ts';
import { checkContinuable, ResumeError } from '../core/runfile/lifecycle.ts';
import { createBrowserPool, evaluateInWorkers, warmWhenIdle } from './browser-pool.ts';
import type { SimPool } from '../workers/pool.ts';
import { FitnessChart } from './chart.ts';
import { ControlsForm } from './controls-form.ts';
import { EvolveController, type Speed } from './model/evolve-controller.ts';
import { configToValues, defaultValues, defaultWorkers } from './model/form-model.ts';
import { enginePackage } from '../sim/engines.ts';
import { createPageState } from './model/page-state.ts';
import { InfoOverlay } from './info-overlay.ts';
import { LiveView } from './live-view.ts';
import { setupPersistence, type Persistence } from './persist.ts';
import type { EarlyLink } from './share/early-link.ts';
import { renderQuality } from './render-quality.ts';
import { StatusView } from './status.ts';
import { expectationFor } from './model/expectation.ts';
import { defaultRunName } from './model/naming.ts';
import { parseThroughput, throughputOf, type Throughput } from './model/estimate.ts';
import { PlayView } from './play/play-view.ts';
import { mountLivePlay } from './play/live-play.ts';
import { mountViewOptions } from './view-options.ts';
import { NewBestCue } from './new-best.ts';
import { watchContextLoss } from './gl-loss.ts';
import type { RagdollHook } from './ragdoll-hook.ts';
import { RenderLoop } from './render-loop.ts';
import { RunReadouts } from './run-readouts.ts';
import { errorText } from '../core/util/error-text.ts';

/** The estimated duration under the form: this browser's measured speed, kept between visits. */
const THROUGHPUT_KEY = 'ragdoll-ga.throughput';
function storedThroughput(): Throughput | null {
  try {
    return parseThroughput(localStorage.getItem(THROUGHPUT_KEY));
  } catch {
    return null;
  }
}

/** Mounts the page on `doc` and returns its test hook; `opts`: the pool and the link main.ts started early. */
export function mountPage(doc: Document, opts: { pool?: SimPool; early?: EarlyLink | null } = {}): RagdollHook {
  const $ = <T extends HTMLElement>(id: string) => doc.getElementById(id) as T;
  performance.mark('ragdoll:mount');
  const page = createPageState();

  // --- Status read-outs and the run's buttons. ---
  const status = new StatusView();
  const newBest = new NewBestCue($('new-best'));
  const readouts = new RunReadouts(status, page, newBest);
  const evolveBtn = $<HTMLButtonElement>('evolve');
  const pauseBtn = $<HTMLButtonElement>('pause');
  const stopBtn = $<HTMLButtonElement>('stop');
  const cameraBtn = $<HTMLButtonElement>('camera-mode');
  page.subscribe(['form', 'busy', 'pendingStart'], ({ form, busy, pendingStart }) => {
    evolveBtn.disabled = !form?.ok || busy || pendingStart;
    evolveBtn.title = form?.ok ? 'Start a new run with the settings below' : 'Fix the highlighted settings first';
  });

  // A click on a generation opens the replay of its best candidate (openGeneration, below).
  const chart = new FitnessChart($('chart'), { onPick: (g, best) => openGeneration(g, best) });

  // --- The page's one pool: evolution, live view and replays; workers start when the page is
  // idle (so the first replay or run does not wait for them) and stop when idle; Evolve sets its
  // size to the form's worker count. ---
  const pool = opts.pool ?? createBrowserPool(defaultWorkers(navigator.hardwareConcurrency));
  // A link's episode is under way already (share/early-link.ts): the other workers start after it.
  const early = opts.early ?? null;
  if (early) void early.settled.then(() => warmWhenIdle(pool));
  else warmWhenIdle(pool);
  const getPool = async (workers: number): Promise<SimPool> => {
    pool.resize(workers);
    return pool;
  };

  // Play mode (src/app/play): one per page, opened from the replay and the live view; it draws
  // on the page's canvas through the render loop (below) while it covers the page.
  const play = new PlayView(doc, { onOpenChange: (open) => page.update({ playOpen: open }) });

  // --- Runs library (IndexedDB); the page works without it. ---
  // A run started before the store is open is not saved, and the page says so (persist.ts).
  const persistence: Persistence = setupPersistence($('runs-panel'), {
    pool: early?.evaluator ?? pool,
    early,
    onResume: (id, run) =>
      void resumeStored(id, run).catch((e) => status.message('error', `Could not resume: ${errorText(e)}`)),
    notify: (level, text) => status.message(level, text),
    onReplayOpen: (open) => page.update({ replayOpen: open }),
    play,
  });
  /** Resolves when the store is open, or after 3 s (a store blocked by another tab must not block Evolve). */
  void persistence.ready.then(() => performance.mark('ragdoll:store-open')); // for bench/page.ts link
  const storeReady = Promise.race([persistence.ready, new Promise<void>((r) => setTimeout(r, 3000))]);

  // --- Controls (the form reports its first result while it is built). ---
  const form = new ControlsForm($('controls'), defaultValues(navigator.hardwareConcurrency), (r) =>
    page.update({ form: r }),
  );
  form.setEstimateInputs({ measured: storedThroughput(), cores: navigator.hardwareConcurrency || 2 });

  // --- The controller and its events. ---
  const controller: EvolveController = new EvolveController({
    pool: getPool,
    sinks: persistence.sinks,
    events: {
      state(s) {
        const busy = s !== 'idle';
        page.update({ busy });
        form.setDisabled(busy);
        // (A browser may still report the disabled button as focused for a while, or already the page.)
        const lost = [evolveBtn, stopBtn, doc.body].includes(doc.activeElement as HTMLButtonElement);
        pauseBtn.disabled = !(s === 'running' || s === 'paused');
        pauseBtn.textContent = s === 'paused' ? 'Resume' : 'Pause';
        stopBtn.disabled = !(s === 'running' || s === 'paused');
        // Evolve (then Stop) is disabled under the keyboard's focus, which would fall to the page:
        // it goes to the button that acts next (Pause once the run runs, Evolve once it ended).
        if (lost && s === 'running') pauseBtn.focus({ preventScroll: true });
        else if (lost && s === 'idle') evolveBtn.focus({ preventScroll: true });
        readouts.refreshLine(controller);
      },
      generationStart(_g, population) {
        page.update({ population });
        const now = performance.now();
        readouts.genTimer.end(now);
        readouts.rate.startGeneration(now);
        readouts.refreshLine(controller);
      },
      progress(doneInGen) {
        page.update({ doneInGen });
      },
      evaluated() {
        page.update({ evaluations: page.state.evaluations + 1 });
        readouts.rate.tick(performance.now());
      },
      generationDone(record, run) {
        newBest.update(run.generations);
        chart.push(record.stats);
        const measured = throughputOf(readouts.rate.rate(), run.config.task, page.state.runWorkers);
        if (measured) {
          form.setEstimateInputs({ measured });
          try {
            localStorage.setItem(THROUGHPUT_KEY, JSON.stringify(measured));
          } catch {
            /* storage off: the figure lasts this visit */
          }
        }
        readouts.showTotals(run);
        readouts.refreshLine(controller);
      },
      finished(run, how, message) {
        page.update({ lastOutcome: how === 'error' ? 'failed' : how });
        // What the run kept: a stopped generation's results are not in it.
        readouts.showTotals(run);
        const n = run?.generations.length ?? 0;
        if (how === 'complete')
          status.message(
            'info',
            `Run complete: ${n} generation${n === 1 ? '' : 's'} (${run?.stopReason ?? 'done'}). The best candidate of the last generation is shown on a loop.`,
          );
        else if (how === 'stopped')
          status.message(
            'info',
            `Stopped after ${n} completed generation${n === 1 ? '' : 's'}. ${persistence.currentId !== null ? 'Resume it from the Runs list.' : 'It was not saved, so it cannot be resumed.'}`,
          );
        else status.message('error', `The run failed: ${message ?? 'unknown error'}`);
        readouts.refreshLine(controller);
      },
    },
  });

  /**
   * The replay of one generation of the run on the page (the fitness chart's clicks), in the page's
   * one replay view. A copy of the run as it is now: the replay does not follow generations that
   * complete while it is open.
   */
  function openGeneration(generation: number, candidate: number): void {
    const run = controller.run;
    if (!run || generation >= run.generations.length) return;
    const id = persistence.currentId ?? 'this-page';
    const snapshot: RunFile = { ...run, generations: run.generations.slice() };
    void persistence
      .replay({ id, name: defaultRunName(run), run: snapshot }, generation, candidate)
      .catch((e) => status.message('error', `Could not replay generation ${generation}: ${errorText(e)}`));
  }

  /** Continues a stored run (the Runs list's Resume) with the form's worker count. */
  async function resumeStored(id: string, run: RunFile): Promise<void> {
    if (controller.busy || page.state.pendingStart) {
      status.message('warning', 'A run is in progress: stop it before resuming another.');
      return;
    }
    try {
      // The engine-free checks now; the rest once the workers report their engine (controller.resume).
      checkContinuable(run);
    } catch (e) {
      if (!(e instanceof ResumeError)) throw e;
      status.message('info', `That run cannot be continued: ${e.message}.`);
      return;
    }
    const values = configToValues(run.config, run.seed);
    const current = form.result.ok ? form.result.workers : defaultWorkers(navigator.hardwareConcurrency);
    values.workers = String(current);
    // The form shows the build the run continues on (controller.resume loads the run's own).
    values.engine = enginePackage(run.engine);
    form.setValues(values);
    readouts.beginRun();
    chart.clear();
    for (const r of run.generations) chart.push(r.stats);
    readouts.showTotals(run);
    status.message('info', `Resuming after generation ${run.generations.length}.`);
    page.update({ runWorkers: current });
    await controller.resume(run, id, current);
  }

  // --- Text overlays, 4 times a second (not per frame: DOM writes are not free). ---
  const overlay = new InfoOverlay($('scene-info'), $('selected-info'), controller, () =>
    expectationFor(form.result.config, form.result.ok ? form.result.seed : undefined),
  );

  evolveBtn.addEventListener('click', () => {
    const r = form.result;
    if (!r.ok || !r.config || controller.busy) return;
    readouts.beginRun();
    chart.clear();
    readouts.showTotals(null);
    const { config, seed, workers, engine } = r;
    page.update({ pendingStart: true });
    // Give the store a moment to open so the run is saved from its first generation.
    void storeReady.then(() => {
      page.update({ pendingStart: false, runWorkers: workers });
      return controller.start(config, seed, workers, engine);
    });
  });
  pauseBtn.addEventListener('click', () => {
    if (controller.state === 'paused') controller.resumePlay();
    else controller.pause();
  });
  stopBtn.addEventListener('click', () => controller.stop());

  for (const input of doc.querySelectorAll<HTMLInputElement>('input[name="speed"]')) {
    input.addEventListener('change', () => {
      if (!input.checked) return;
      controller.setSpeed(input.value === 'max' ? 'max' : (Number(input.value) as Speed));
      form.setEstimateInputs({ speed: controller.speed });
    });
    if (input.checked) {
      controller.setSpeed(input.value === 'max' ? 'max' : (Number(input.value) as Speed));
      form.setEstimateInputs({ speed: controller.speed });
    }
  }

  // --- 3D view (null when WebGL is unavailable: everything else still works). ---
  // ?quality=high|low overrides the automatic choice; ?fps=N caps the frame rate. On a software
  // renderer the view is drawn frugally, at most 30 times a second and 10 at Max speed: there
  // every frame is CPU time taken from the simulation workers.
  const { quality, software, fpsParam } = renderQuality();
  const maxFps = fpsParam ?? (software ? 30 : Infinity);
  const maxFpsAtMax = fpsParam ?? (software ? 10 : Infinity);
  const canvas = $<HTMLCanvasElement>('scene');
  const view = startView(doc, canvas, controller, quality);
  if (!view) {
    // Nothing to watch: 1x-8x would only record poses nobody sees; Max is the default.
    const max = doc.querySelector<HTMLInputElement>('input[name="speed"][value="max"]');
    if (max && !max.checked) {
      max.checked = true;
      max.dispatchEvent(new Event('change'));
    }
  }
  if (view) {
    // The replay view covers the page while it is open: the live scene is not drawn then (on a
    // software renderer that would halve the replay's frame rate), and its orbit controls rest.
    page.subscribe(['replayOpen', 'playOpen'], ({ replayOpen, playOpen }) => view.setLent(replayOpen || playOpen));
    page.subscribe(['form'], ({ form: r }) => {
      if (r?.config) view.previewTask(r.config.task);
    });
    // The view's context is gone (see gl-loss.ts): the page says so, and draws again when it is back.
    page.subscribe(['glLost'], ({ glLost, replayOpen }) => {
      $('gl-lost').hidden = !glLost;
      // Marks the view for a redraw even if nothing moved (a paused or idle stage).
      if (!glLost) view.setLent(replayOpen || page.state.playOpen);
    });
    watchContextLoss(canvas, {
      lost: () => page.update({ glLost: true }),
      restored: () => page.update({ glLost: false }),
    });
  }
  const updateInfo = () => {
    overlay.update(view);
    readouts.showBestSoFar(controller);
  };

  if (form.result.config) view?.previewTask(form.result.config.task);
  mountViewOptions($<HTMLSelectElement>('layout'), $<HTMLSelectElement>('show-set'), view);
  const numbers = $<HTMLInputElement>('show-numbers');
  numbers.addEventListener('change', () => view?.setLabels(numbers.checked));

  cameraBtn.addEventListener('click', () => {
    const follow = cameraBtn.getAttribute('aria-pressed') !== 'true';
    cameraBtn.setAttribute('aria-pressed', String(follow));
    cameraBtn.textContent = follow ? 'Camera: follow' : 'Camera: free';
    view?.setCameraMode(follow ? 'follow' : 'free');
  });

  {
    // A click (not a drag: that orbits) selects the ragdoll under the pointer.
    const down = { x: 0, y: 0 };
    canvas.addEventListener('pointerdown', (e) => {
      down.x = e.clientX;
      down.y = e.clientY;
    });
    canvas.addEventListener('pointerup', (e) => {
      if (
        page.state.replayOpen ||
        page.state.playOpen ||
        Math.abs(e.clientX - down.x) + Math.abs(e.clientY - down.y) > 5 ||
        e.button !== 0
      )
        return;
      view?.pickAt(e.clientX, e.clientY);
      updateInfo();
    });
    // The keyboard's selection, while the view has focus: ] next candidate, [ previous, Escape
    // back to following the best (the arrow keys pan the camera).
    canvas.addEventListener('keydown', (e) => {
      if (!view || e.altKey || e.ctrlKey || e.metaKey) return;
      if (e.key === ']' || e.key === '[') view.selectStep(e.key === ']' ? 1 : -1);
      else if (e.key === 'Escape' && view.selected >= 0) view.select(-1);
      else return;
      e.preventDefault();
      updateInfo();
    });
  }

  // Play mode (src/app/play) for the followed or selected candidate of a completed generation.
  mountLivePlay(doc, cameraBtn.parentElement!, { controller, focusSlot: () => view?.focusSlot ?? -1, play });

  doc.addEventListener('visibilitychange', () => controller.setHidden(doc.hidden));

  // --- Render loop and fps (render-loop.ts); "hide the 3D view" stops the drawing. ---
  const hideView = $<HTMLInputElement>('hide-view');
  hideView.addEventListener('change', () => {
    canvas.classList.toggle('view-hidden', hideView.checked);
    $('view-hidden-note').hidden = !hideView.checked;
  });
  const loop = new RenderLoop({
    controller,
    view,
    hideView,
    // A link's replay is about to cover the view: drawing it meanwhile would only delay the replay.
    covered: () => page.state.replayOpen || (early?.opening ?? false),
    play,
    maxFps,
    maxFpsAtMax,
  });
  loop.start();

  // Text overlays and the status line, 4 times a second.
  setInterval(() => {
    // The scene's text only when the picture moved with it (RenderLoop.textDue); the box's every time.
    if (!page.state.replayOpen) {
      if (loop.textDue()) overlay.update(view);
      readouts.showBestSoFar(controller);
    }
    if (controller.busy) readouts.refreshLine(controller);
  }, 250);
  updateInfo();
  readouts.refreshLine(controller);
  readouts.showTotals(null);

  return {
    get records() {
      return controller.run?.generations ?? [];
    },
    get run() {
      return controller.run;
    },
    get state() {
      return page.state.pendingStart ? 'starting' : controller.state;
    },
    get speed() {
      return controller.speed;
    },
    get fps() {
      return loop.fps;
    },
    get evalsPerSecond() {
      return readouts.rate.rate();
    },
    get evaluations() {
      return page.state.evaluations;
    },
    get storeId() {
      return persistence.currentId;
    },
    get frames() {
      return loop.frames;
    },
    get glLost() {
      return page.state.glLost;
    },
    screenPosition: (slot) => view?.screenPosition(slot) ?? null,
    get layout() {
      return view?.layout ?? 'none';
    },
    get show() {
      return view?.show ?? 'none';
    },
    get selected() {
      return view?.selected ?? -1;
    },
    get drawnSlots() {
      return view?.drawnSlots() ?? [];
    },
    get newBests() {
      return newBest.given;
    },
    get renderMs() {
      return view?.renderMs ?? 0;
    },
    evaluateInWorkers,
    quality: `${quality}${software ? ' (software renderer)' : ''}, max ${maxFps} fps (${maxFpsAtMax} at Max)`,
  };
}

/** The live view, or null with the page saying why, and its own controls (camera, hide, legend) taken away with it. */
function startView(
  doc: Document,
  canvas: HTMLCanvasElement,
  controller: EvolveController,
  quality: ReturnType<typeof renderQuality>['quality'],
): LiveView | null {
  try {
    return new LiveView(canvas, controller, quality);
  } catch (e) {
    const why = errorText(e);
    const note = doc.getElementById('no-webgl')!;
    note.textContent = `The 3D view is off because this browser could not start WebGL (${why.replace(/\.$/, '')}): evolution, charts, runs and replays' numbers still work.`;
    note.hidden = false;
    doc.body.classList.add('no-3d');
    console.warn('3D view unavailable:', e);
    return null;
  }
}
