/**
 * The page: wires the controls, the controller, the 3D view, the chart, the status read-outs
 * and the runs library together. Everything with logic lives in the modules it imports; this
 * file only connects them.
 */
import './styles.css';
import type { TermValues } from '../core/fitness/terms.ts';
import type { GaitReport } from '../core/fitness/gait-report.ts';
import type { GenerationRecord, RunFile } from '../core/runfile/types.ts';
import { checkContinuable, ResumeError } from '../core/runfile/lifecycle.ts';
import { createBrowserPool, evaluateInWorkers } from './browser-pool.ts';
import type { SimPool } from '../workers/pool.ts';
import { FitnessChart } from './chart.ts';
import { ControlsForm } from './controls-form.ts';
import { EvolveController, type RunState, type Speed } from './model/evolve-controller.ts';
import { configToValues, defaultValues, defaultWorkers, type FormResult } from './model/form-model.ts';
import { InfoOverlay } from './info-overlay.ts';
import { LiveView } from './live-view.ts';
import { setupPersistence, type Persistence } from './persist.ts';
import { renderQuality } from './render-quality.ts';
import { GenerationTimer, RateMeter } from './model/rate.ts';
import { StatusView } from './status.ts';
import { expectationFor } from './model/expectation.ts';
import { defaultRunName } from './model/naming.ts';
import { parseThroughput, throughputOf, type Throughput } from './model/estimate.ts';
import { playIsOpen } from './play/play-view.ts';
import { mountLivePlay } from './play/live-play.ts';
import { mountViewOptions } from './view-options.ts';
import { NewBestCue } from './new-best.ts';
import { watchContextLoss } from './gl-loss.ts';

/** Test and debugging hook: the run as computed in this page (stable; e2e tests read it). */
export interface RagdollHook {
  readonly records: GenerationRecord[];
  readonly run: RunFile | null;
  readonly state: RunState;
  readonly speed: Speed;
  /** Live-view frames rendered in the last full second (none while the replay covers it). */
  readonly fps: number;
  readonly evalsPerSecond: number;
  /** Episodes simulated for the GA since the page loaded. */
  readonly evaluations: number;
  readonly storeId: string | null;
  /** Live-view frames rendered since the page loaded. */
  readonly frames: number;
  readonly quality: string;
  /** The 3D view's WebGL context is lost right now (the page says so; evolution goes on). */
  readonly glLost: boolean;
  /** Screen position of a drawn ragdoll's pelvis (to click it), or null. */
  screenPosition(slot: number): { x: number; y: number } | null;
  /** The live view's layout and show set (index.html #layout, #show-set), the slot clicked (-1: none) and the slots drawn. */
  readonly layout: string;
  readonly show: string;
  readonly selected: number;
  readonly drawnSlots: number[];
  /** "New best" cues given (generation, best, the record it beat), latest last. */
  readonly newBests: readonly { generation: number; best: number; previous: number }[];
  /** Mean cost of one live-view render (ms, smoothed): what the drawing takes from the main thread. */
  readonly renderMs: number;
  /** Genomes evaluated on a fresh pool of this page's workers (browser benchmark, cross-engine test). */
  evaluateInWorkers: typeof evaluateInWorkers;
}
declare global {
  interface Window { __ragdoll?: RagdollHook }
}

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

const status = new StatusView();
// A click on a generation opens the replay of its best candidate (openGeneration, below).
const chart = new FitnessChart($('chart'), { onPick: (g, best) => openGeneration(g, best) });
const evolveBtn = $<HTMLButtonElement>('evolve');
const pauseBtn = $<HTMLButtonElement>('pause');
const stopBtn = $<HTMLButtonElement>('stop');
const cameraBtn = $<HTMLButtonElement>('camera-mode');
const sceneInfo = $('scene-info');
const selectedInfo = $('selected-info');
const newBest = new NewBestCue($('new-best'));

/** The 3D view (null when WebGL is unavailable: everything else still works). */
let view: LiveView | null = null;

// --- The page's one pool: evolution, live view and replays; workers start on first use and
// stop when idle; Evolve sets its size to the form's worker count. ---
const pool = createBrowserPool(defaultWorkers(navigator.hardwareConcurrency));
async function getPool(workers: number): Promise<SimPool> {
  pool.resize(workers);
  return pool;
}

// --- Progress bookkeeping for the status line. ---
const rate = new RateMeter();
const genTimer = new GenerationTimer();
let population = 0, doneInGen = 0;
/** Episodes simulated in this page so far (the test hook's evaluations/s). */
let evaluations = 0;
/** How the last run ended, for the status line while idle. */
let lastOutcome: 'complete' | 'stopped' | 'failed' | null = null;
/** The best fitness of the completed generations (showRunTotals). */
let completedBest: number | null = null;

function runBest(run: RunFile | null): { best: number | null; terms: TermValues | null; gait: GaitReport | null } {
  let best: number | null = null, terms: TermValues | null = null, gait: GaitReport | null = null;
  for (const r of run?.generations ?? []) if (best === null || r.stats.best > best) { best = r.stats.best; terms = r.stats.bestTerms; gait = r.bestGait ?? null; }
  return { best, terms, gait };
}

function showRunTotals(run: RunFile | null): void {
  const completed = run?.generations.length ?? 0;
  status.setCompleted(completed, run?.config.ga.generations ?? 0);
  const { best, terms, gait } = runBest(run);
  completedBest = best;
  status.setBest(best);
  status.setBestTerms(terms, gait);
}

/**
 * The replay view covers the page while it is open: the live scene is not drawn then (on a
 * software renderer that would halve the replay's frame rate), only its clock runs on, so
 * paced generations keep their pace.
 */
let replayOpen = false;

// --- Runs library (IndexedDB); the page works without it. ---
// A run started before the store is open is not saved, and the page says so (persist.ts).
const persistence: Persistence = setupPersistence($('runs-panel'), {
  pool,
  onResume: (id, run) => void resumeStored(id, run).catch((e) => status.message('error', `Could not resume: ${e instanceof Error ? e.message : String(e)}`)),
  notify: (level, text) => status.message(level, text),
  onReplayOpen: (open) => { replayOpen = open; view?.setLent(open); },
});
/** Resolves when the store is open, or after 3 s (a store blocked by another tab must not block Evolve). */
const storeReady = Promise.race([persistence.ready, new Promise<void>((r) => setTimeout(r, 3000))]);

// --- Controls. ---
/** Evolve was pressed and the run is about to start (the store may still be opening). */
let pendingStart = false;

/** A run is in progress (kept from the controller's state events, so the form needs no controller). */
let busy = false;

function updateEvolveEnabled(r: FormResult): void {
  evolveBtn.disabled = !r.ok || busy || pendingStart;
  evolveBtn.title = r.ok ? 'Start a new run with the settings below' : 'Fix the highlighted settings first';
}
const form = new ControlsForm($('controls'), defaultValues(navigator.hardwareConcurrency), (r) => {
  updateEvolveEnabled(r);
  if (r.config) view?.previewTask(r.config.task);
});

// The estimated duration under the form: this browser's measured speed, kept between visits.
const THROUGHPUT_KEY = 'ragdoll-ga.throughput';
function storedThroughput(): Throughput | null {
  try { return parseThroughput(localStorage.getItem(THROUGHPUT_KEY)); } catch { return null; }
}
/** Workers of the run in progress: its measured speed is stored with them. */
let runWorkers = 1;
form.setEstimateInputs({ measured: storedThroughput(), cores: navigator.hardwareConcurrency || 2 });

// --- The controller and its events. ---
const controller: EvolveController = new EvolveController({
  pool: getPool,
  sinks: persistence.sinks,
  events: {
    state(s) {
      busy = s !== 'idle';
      form.setDisabled(busy);
      updateEvolveEnabled(form.result);
      pauseBtn.disabled = !(s === 'running' || s === 'paused');
      pauseBtn.textContent = s === 'paused' ? 'Resume' : 'Pause';
      stopBtn.disabled = !(s === 'running' || s === 'paused');
      refreshStatusLine();
    },
    generationStart(_g, pop) {
      population = pop;
      const now = performance.now();
      genTimer.end(now);
      rate.startGeneration(now);
      refreshStatusLine();
    },
    progress(done) {
      doneInGen = done;
    },
    evaluated() {
      evaluations++;
      rate.tick(performance.now());
    },
    generationDone(record, run) {
      newBest.update(run.generations);
      chart.push(record.stats);
      const measured = throughputOf(rate.rate(), run.config.task, runWorkers);
      if (measured) {
        form.setEstimateInputs({ measured });
        try { localStorage.setItem(THROUGHPUT_KEY, JSON.stringify(measured)); } catch { /* storage off: the figure lasts this visit */ }
      }
      showRunTotals(run);
      refreshStatusLine();
    },
    finished(run, how, message) {
      lastOutcome = how === 'error' ? 'failed' : how;
      // What the run kept: a stopped generation's results are not in it.
      showRunTotals(run);
      const n = run?.generations.length ?? 0;
      if (how === 'complete') status.message('info', `Run complete: ${n} generation${n === 1 ? '' : 's'} (${run?.stopReason ?? 'done'}). The best candidate of the last generation is shown on a loop.`);
      else if (how === 'stopped') status.message('info', `Stopped after ${n} completed generation${n === 1 ? '' : 's'}. ${persistence.currentId !== null ? 'Resume it from the Runs list.' : 'It was not saved, so it cannot be resumed.'}`);
      else status.message('error', `The run failed: ${message ?? 'unknown error'}`);
      refreshStatusLine();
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
  void persistence.replay({ id, name: defaultRunName(run), run: snapshot }, generation, candidate)
    .catch((e) => status.message('error', `Could not replay generation ${generation}: ${e instanceof Error ? e.message : String(e)}`));
}

const STATE_LABEL: Record<RunState, string> = { idle: 'idle', starting: 'starting workers…', running: 'running', paused: 'paused', stopping: 'stopping…' };

function refreshStatusLine(): void {
  const run = controller.run;
  const total = run?.config.ga.generations ?? 0;
  // The counter's figure, not run.generations: the run holds a generation while it is being saved, before the counter counts it.
  const completed = status.completed;
  const now = performance.now();
  const active = controller.state === 'running' || controller.state === 'paused';
  let state = controller.state === 'idle' && lastOutcome ? lastOutcome : STATE_LABEL[controller.state];
  if (controller.state === 'paused' && controller.speed === 'max') state = 'paused (takes effect after this generation at Max)';
  status.setLine({
    state,
    active,
    completed,
    total: active || completed > 0 ? total : 0,
    done: active ? doneInGen : 0,
    population: population || run?.config.ga.population || 0,
    rate: rate.rate(),
    etaMs: active ? genTimer.eta(total - completed) : NaN,
  });
}

/**
 * Best fitness with the results of the generation under way (the candidate box over the view shows
 * them as they arrive): the counter is never below a "final" on screen. A stopped run drops them.
 */
function showBestSoFar(): void {
  const s = controller.shown;
  let best = completedBest;
  if (controller.busy && s.kind === 'generation') for (const f of s.fitness) if (typeof f === 'number' && Number.isFinite(f) && (best === null || f > best)) best = f;
  status.setBest(best);
}

// --- Text overlays, 4 times a second (not per frame: DOM writes are not free). ---
const overlay = new InfoOverlay(sceneInfo, selectedInfo, controller, () => expectationFor(form.result.config));
const updateInfo = () => { overlay.update(view); showBestSoFar(); };

function beginRunDisplay(): void {
  lastOutcome = null;
  newBest.clear();
  status.clearMessages();
  rate.reset();
  genTimer.reset();
  doneInGen = 0;
}

evolveBtn.addEventListener('click', () => {
  const r = form.result;
  if (!r.ok || !r.config || controller.busy) return;
  beginRunDisplay();
  chart.clear();
  showRunTotals(null);
  const { config, seed, workers } = r;
  pendingStart = true;
  updateEvolveEnabled(r);
  // Give the store a moment to open so the run is saved from its first generation.
  void storeReady.then(() => {
    pendingStart = false;
    runWorkers = workers;
    return controller.start(config, seed, workers);
  });
});
pauseBtn.addEventListener('click', () => {
  if (controller.state === 'paused') controller.resumePlay();
  else controller.pause();
});
stopBtn.addEventListener('click', () => controller.stop());

for (const input of document.querySelectorAll<HTMLInputElement>('input[name="speed"]')) {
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

async function resumeStored(id: string, run: RunFile): Promise<void> {
  if (controller.busy || pendingStart) {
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
  form.setValues(values);
  beginRunDisplay();
  chart.clear();
  for (const r of run.generations) chart.push(r.stats);
  showRunTotals(run);
  status.message('info', `Resuming after generation ${run.generations.length}.`);
  runWorkers = current;
  await controller.resume(run, id, current);
}

// --- 3D view. ---
// ?quality=high|low overrides the automatic choice; ?fps=N caps the frame rate. On a software
// renderer the view is drawn frugally, at most 30 times a second and 10 at Max speed: there
// every frame is CPU time taken from the simulation workers.
const { quality, software, fpsParam } = renderQuality();
const maxFps = fpsParam ?? (software ? 30 : Infinity);
const maxFpsAtMax = fpsParam ?? (software ? 10 : Infinity);
try {
  view = new LiveView($<HTMLCanvasElement>('scene'), controller, quality);
} catch (e) {
  // Say why, and take the view's own controls (camera, hide, legend) away with it.
  const why = e instanceof Error ? e.message : String(e);
  $('no-webgl').textContent = `The 3D view is off because this browser could not start WebGL (${why.replace(/\.$/, '')}): evolution, charts, runs and replays' numbers still work.`;
  $('no-webgl').hidden = false;
  document.body.classList.add('no-3d');
  console.warn('3D view unavailable:', e);
}

/** The view's context is gone (see gl-loss.ts): the page says so, and draws again when it is back. */
let glLost = false;
if (view) {
  watchContextLoss($<HTMLCanvasElement>('scene'), {
    lost: () => { glLost = true; $('gl-lost').hidden = false; },
    // Marks the view for a redraw even if nothing moved (a paused or idle stage).
    restored: () => { glLost = false; $('gl-lost').hidden = true; view?.setLent(replayOpen); },
  });
}

if (form.result.config) view?.previewTask(form.result.config.task);
mountViewOptions($<HTMLSelectElement>('layout'), $<HTMLSelectElement>('show-set'), view);

cameraBtn.addEventListener('click', () => {
  const follow = cameraBtn.getAttribute('aria-pressed') !== 'true';
  cameraBtn.setAttribute('aria-pressed', String(follow));
  cameraBtn.textContent = follow ? 'Camera: follow' : 'Camera: free';
  view?.setCameraMode(follow ? 'follow' : 'free');
});

{
  // A click (not a drag: that orbits) selects the ragdoll under the pointer.
  const canvas = $<HTMLCanvasElement>('scene');
  let downX = 0, downY = 0;
  canvas.addEventListener('pointerdown', (e) => { downX = e.clientX; downY = e.clientY; });
  canvas.addEventListener('pointerup', (e) => {
    if (replayOpen || Math.abs(e.clientX - downX) + Math.abs(e.clientY - downY) > 5 || e.button !== 0) return;
    view?.pickAt(e.clientX, e.clientY);
    updateInfo();
  });
}

// Play mode (src/app/play) for the followed or selected candidate of a completed generation.
mountLivePlay(document, cameraBtn.parentElement!, { controller, focusSlot: () => view?.focusSlot ?? -1 });

document.addEventListener('visibilitychange', () => controller.setHidden(document.hidden));

// --- Render loop and fps. ---
// The view yields to evolution: it renders only when something moved (LiveView.frame), at most
// maxFps, and never more often than keeps its own cost under a quarter of the main thread while a
// run is in progress (a software-rendered frame can take 0.25-1 s); "hide the 3D view" stops it.
const hideView = $<HTMLInputElement>('hide-view');
const RENDER_SHARE = 0.25;
hideView.addEventListener('change', () => {
  $('scene').classList.toggle('view-hidden', hideView.checked);
  $('view-hidden-note').hidden = !hideView.checked;
});
let last = performance.now();
let frames = 0, fps = 0, fpsFrames = 0, fpsSince = last;
function tick(now: number): void {
  requestAnimationFrame(tick);
  // Under a frame cap, skip this display refresh (a small slack keeps 30 on a 60 Hz display).
  const capMs = 1000 / (controller.speed === 'max' ? maxFpsAtMax : maxFps);
  const minFrameMs = controller.busy && view ? Math.max(capMs, view.renderMs / RENDER_SHARE) : capMs;
  if (now - last < minFrameMs - 2) return;
  const dt = Math.max(0, (now - last) / 1000);
  last = now;
  if (hideView.checked) { controller.playback.advance(dt); return; }
  if (view && !replayOpen && !playIsOpen()) {
    if (view.frame(dt)) {
      frames++;
      fpsFrames++;
    }
  } else {
    controller.playback.advance(dt);
  }
  if (now - fpsSince >= 1000) {
    fps = (fpsFrames * 1000) / (now - fpsSince);
    fpsFrames = 0;
    fpsSince = now;
  }
}
requestAnimationFrame(tick);

// Text overlays and the status line, 4 times a second.
setInterval(() => {
  if (!replayOpen) updateInfo();
  if (controller.busy) refreshStatusLine();
}, 250);
updateInfo();
refreshStatusLine();
showRunTotals(null);

window.__ragdoll = {
  get records() { return controller.run?.generations ?? []; },
  get run() { return controller.run; },
  get state() { return pendingStart ? 'starting' : controller.state; },
  get speed() { return controller.speed; },
  get fps() { return fps; },
  get evalsPerSecond() { return rate.rate(); },
  get evaluations() { return evaluations; },
  get storeId() { return persistence.currentId; },
  get frames() { return frames; },
  get glLost() { return glLost; },
  screenPosition: (slot) => view?.screenPosition(slot) ?? null,
  get layout() { return view?.layout ?? 'none'; },
  get show() { return view?.show ?? 'none'; },
  get selected() { return view?.selected ?? -1; },
  get drawnSlots() { return view?.drawnSlots() ?? []; },
  get newBests() { return newBest.given; },
  get renderMs() { return view?.renderMs ?? 0; },
  evaluateInWorkers,
  quality: `${quality}${software ? ' (software renderer)' : ''}, max ${maxFps} fps (${maxFpsAtMax} at Max)`,
};
