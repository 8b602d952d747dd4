/**
 * Replay mode (thesis 2.2.4, 3.4, figure 22): a full-window view over the app. Pick a generation
 * and a candidate (pickers, previous / next buttons, arrow keys); the candidate's genome is
 * rebuilt from the run's log and simulated once, in a worker; the recorded fitness and hash are
 * shown next to the re-simulated ones with a "reproduced bit-for-bit" / "diverged" badge. The
 * trajectory plays back with play / pause / restart, a scrubber and 0.25x-8x speed, the follow
 * camera on the ragdoll, and its fitness terms over time.
 */
import { APP_VERSION } from '../../core/version.ts';
import type { RunFile } from '../../core/runfile/index.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { Evaluator } from '../../workers/evaluator.ts';
import {
  candidateCount,
  formatExact,
  GenomeCache,
  replayCandidate,
  recordedCandidate,
  type ReplayOutcome,
} from '../../core/runfile/replay.ts';
import type { EvalRecording } from '../../sim/evaluate.ts';
import { ReplayScene } from './replay-scene.ts';
import { renderQuality } from '../render-quality.ts';
import { sharedGl } from '../scene.ts';
import { episodeSeries } from '../model/series.ts';
import { poolSimulator } from '../model/simulators.ts';
import { TimeChart } from './time-chart.ts';
import { gaitRows } from '../model/format.ts';
import { playedPoses, samePoses } from '../model/replay-poses.ts';
import { playEntry } from '../play/play-entry.ts';
import { ScenarioPanel } from '../scenario/scenario-panel.ts';
import { modalFocus } from './modal-focus.ts';
import { watchContextLoss } from '../gl-loss.ts';

export interface ReplayRun {
  id: string;
  name: string;
  run: RunFile;
}

/** A candidate's motion known before its re-simulation ends (the walker's, shipped with the page): played at once. */
export interface KnownMotion {
  generation: number;
  candidate: number;
  poses: Float32Array;
  lastFrame: number;
}

export interface ReplayView {
  readonly el: HTMLElement;
  /**
   * Covers the page at once with a title and a progress line, before the run is at hand; with
   * `early`, that motion plays meanwhile (open() with the same poses as `known` plays on undisturbed).
   */
  showPending(
    title: string,
    progress: string,
    early?: { task: TaskConfig; poses: Float32Array; lastFrame: number },
  ): void;
  /**
   * Opens the replay of `run` at a generation (default: the last) and candidate (default: its
   * best). With `known` for that candidate, its motion plays while the re-simulation checks it.
   */
  open(run: ReplayRun, generation?: number, candidate?: number, known?: KnownMotion): Promise<void>;
  close(): void;
  /**
   * What is shown (null: closed or pending): the run, candidate and, once re-simulated, its
   * genome. Each new selection dispatches `replay-select` on `el`, closing `replay-close`
   * (the page's address follows them: src/app/share).
   */
  readonly shown: { run: ReplayRun; generation: number; candidate: number; genome: Float32Array | null } | null;
  /** The 3D view (null before the first replay, or without WebGL): what picture and video export record. */
  readonly scene: ReplayScene | null;
  /** A row under the title for the page's own tools (share, export: src/app/share, src/app/export). */
  readonly tools: HTMLElement;
}

const SPEEDS = [0.25, 0.5, 1, 2, 4, 8];
/**
 * How long the check waits at most for a known motion's first frame to be on screen (ms): the
 * page's target for that frame. A slower one is held up by more than the check (a fresh page's
 * own start: workers, the engine's compilation, the first shaders), and the verdict (target 8 s)
 * should not wait on it. Not on any simulation path: it only orders the page's work.
 */
const FIRST_FRAME_WAIT_MS = 1000;
const CURVE_COLORS = ['#3ddc84', '#7aa7ff', '#ffd166', '#c792ea', '#ff8a65'];

function h<K extends keyof HTMLElementTagNameMap>(
  doc: Document,
  tag: K,
  props: Partial<Record<string, string>> = {},
  ...children: (Node | string)[]
): HTMLElementTagNameMap[K] {
  const el = doc.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (v === undefined) continue;
    if (k === 'class') el.className = v;
    else if (k === 'text') el.textContent = v;
    else el.setAttribute(k, v);
  }
  el.append(...children);
  return el;
}

interface LentCanvas {
  take(): void;
  giveBack(): void;
}

/**
 * Moves the page's canvas into the replay in place of the replay's own (a moved canvas keeps its
 * WebGL context), and back where it came from on close.
 */
function lendCanvas(page: HTMLCanvasElement, slot: HTMLCanvasElement): LentCanvas {
  const home = page.ownerDocument.createComment('3D view lent to the replay');
  return {
    take() {
      if (page.parentNode === slot.parentNode && slot.hidden) return;
      page.replaceWith(home);
      slot.before(page);
      slot.hidden = true;
      page.classList.add('replay-canvas');
    },
    giveBack() {
      if (!home.parentNode) return;
      page.classList.remove('replay-canvas');
      home.replaceWith(page);
    },
  };
}

export function createReplayView(
  doc: Document,
  opts: { pool: Evaluator; onOpenChange?(open: boolean): void },
): ReplayView {
  const sim = poolSimulator(opts.pool);
  const cache = new GenomeCache();

  // ---- DOM ----
  const title = h(doc, 'h2', { class: 'replay-title' });
  const closeBtn = h(doc, 'button', {
    type: 'button',
    class: 'replay-close',
    title: 'Leave replay mode (Esc)',
    text: 'Close replay',
  });
  const genSelect = h(doc, 'select', { 'data-testid': 'replay-generation', 'aria-label': 'Generation' });
  const candSelect = h(doc, 'select', { 'data-testid': 'replay-candidate', 'aria-label': 'Candidate' });
  const prevBtn = h(doc, 'button', { type: 'button', title: 'Previous candidate (←)', text: '◀ prev' });
  const nextBtn = h(doc, 'button', { type: 'button', title: 'Next candidate (→)', text: 'next ▶' });
  const playBtn = h(doc, 'button', {
    type: 'button',
    class: 'replay-play',
    title: 'Play / pause (space)',
    text: 'Pause',
  });
  const restartBtn = h(doc, 'button', { type: 'button', title: 'Play from the start', text: 'Restart' });
  const scrub = h(doc, 'input', {
    type: 'range',
    min: '0',
    max: '0',
    step: '1',
    value: '0',
    class: 'replay-scrub',
    'aria-label': 'Timeline',
    'data-testid': 'replay-scrubber',
  });
  const timeOut = h(doc, 'span', { class: 'replay-time', text: '0.00 s' });
  const speedSelect = h(doc, 'select', { 'aria-label': 'Playback speed', title: 'Playback speed' });
  for (const s of SPEEDS) speedSelect.append(h(doc, 'option', { value: String(s), text: `${s}x` }));
  speedSelect.value = '1';
  const followBtn = h(doc, 'button', {
    type: 'button',
    title: 'Toggle the follow camera (drag to orbit, wheel to zoom either way)',
    text: 'Camera: follow',
  });
  const canvas = h(doc, 'canvas', { class: 'replay-canvas' });
  // Play mode (src/app/play): the replay pauses underneath and goes on where it was.
  const play = playEntry(doc, { pause: () => scene?.stop(), resume: () => scene?.start() });
  // Per-scenario results and a picker that re-simulates one scenario (src/app/scenario).
  const scenarioPanel = new ScenarioPanel(doc, {
    pool: opts.pool,
    play,
    load: (task, poses, last) => {
      const s = ensureScene();
      if (!s) return;
      s.load(task, poses, last);
      scrub.max = String(s.lastFrame);
      scrub.value = '0';
      playing = poses;
    },
  });
  const recordedOut = h(doc, 'output', { 'data-testid': 'recorded-fitness', class: 'replay-number' });
  const replayedOut = h(doc, 'output', { 'data-testid': 'replayed-fitness', class: 'replay-number' });
  const recordedHash = h(doc, 'code', { 'data-testid': 'recorded-hash' });
  const replayedHash = h(doc, 'code', { 'data-testid': 'replayed-hash' });
  const badge = h(doc, 'div', {
    'data-testid': 'replay-badge',
    class: 'replay-badge',
    'data-state': 'idle',
    role: 'status',
  });
  const termsBody = h(doc, 'tbody');
  const gaitBody = h(doc, 'tbody');
  const gaitTable = h(doc, 'table', { class: 'replay-terms', 'data-testid': 'replay-gait' }, gaitBody);
  const gaitHead = h(doc, 'h3', {
    text: 'Walking, strictly judged (re-simulated)',
    title: 'The gait report: through the episode and one extra second after it',
  });
  const notes = h(doc, 'p', { class: 'replay-notes' });
  const chartCanvas = h(doc, 'canvas', { class: 'replay-chart', 'data-testid': 'replay-chart' });

  const row = (label: string, a: Node, b: Node) =>
    h(doc, 'tr', {}, h(doc, 'th', { text: label }), h(doc, 'td', {}, a), h(doc, 'td', {}, b));
  const results = h(
    doc,
    'table',
    { class: 'replay-results' },
    h(
      doc,
      'thead',
      {},
      h(doc, 'tr', {}, h(doc, 'th'), h(doc, 'th', { text: 'recorded' }), h(doc, 'th', { text: 're-simulated' })),
    ),
    h(doc, 'tbody', {}, row('fitness', recordedOut, replayedOut), row('trajectory hash', recordedHash, replayedHash)),
  );
  const termsTable = h(
    doc,
    'table',
    { class: 'replay-terms' },
    h(
      doc,
      'thead',
      {},
      h(
        doc,
        'tr',
        {},
        h(doc, 'th', { text: 'term' }),
        h(doc, 'th', { text: 'recorded' }),
        h(doc, 'th', { text: 're-simulated' }),
      ),
    ),
    termsBody,
  );
  const side = h(
    doc,
    'div',
    { class: 'replay-side' },
    h(
      doc,
      'div',
      { class: 'replay-pickers' },
      h(doc, 'label', {}, 'Generation ', genSelect),
      h(doc, 'label', {}, 'Candidate ', candSelect),
      h(doc, 'div', { class: 'replay-step' }, prevBtn, nextBtn),
    ),
    badge,
    results,
    scenarioPanel.el,
    h(doc, 'h3', { text: 'Fitness terms (final)' }),
    termsTable,
    gaitHead,
    gaitTable,
    h(doc, 'h3', { text: 'Over time' }),
    chartCanvas,
    notes,
  );
  const transport = h(
    doc,
    'div',
    { class: 'replay-transport' },
    playBtn,
    restartBtn,
    scrub,
    timeOut,
    speedSelect,
    followBtn,
    play.button,
  );
  const stageWrap = h(doc, 'div', { class: 'replay-stage' }, canvas, transport);
  const tools = h(doc, 'div', { class: 'replay-tools' });
  const el = h(
    doc,
    'div',
    { class: 'replay-overlay', 'data-testid': 'replay-view', role: 'dialog', 'aria-label': 'Replay' },
    h(doc, 'div', { class: 'replay-head' }, title, tools, closeBtn),
    h(doc, 'div', { class: 'replay-body' }, stageWrap, side),
  );
  el.hidden = true;
  doc.body.append(el);
  const modal = modalFocus(el);
  /** Shown while the 3D view's WebGL context is lost (the numbers go on; three rebuilds its state when it is back). */
  const glLost = h(doc, 'p', {
    class: 'replay-gl-lost',
    'data-testid': 'replay-gl-lost',
    role: 'status',
    text: 'The 3D view lost its WebGL context (the browser took it back); it returns when the browser restores it. The numbers below are unaffected.',
  });
  glLost.hidden = true;
  stageWrap.prepend(glLost);
  const opening = () => {
    if (!el.hidden) return;
    el.hidden = false;
    modal.opened();
    opts.onOpenChange?.(true);
  };

  // ---- state ----
  let current: ReplayRun | null = null;
  let gen = 0,
    cand = 0;
  /** The shown candidate's genome once its re-simulation is done (null: not yet). */
  let shownGenome: Float32Array | null = null;
  let token = 0;
  let scene: ReplayScene | null = null;
  let chart: TimeChart | null = null;
  let scrubbing = false;
  /** The poses on screen (null: none yet for this candidate). */
  let playing: Float32Array | null = null;
  /** Motion to play at once for one candidate of the run being opened. */
  let known: KnownMotion | null = null;

  /** The page's canvas while it is lent to the replay (null: the replay has its own canvas). */
  let lent: LentCanvas | null = null;

  /** The 3D view, created on first use; null where WebGL is unavailable (the numbers still work). */
  let sceneFailed: string | null = null;
  const ensureScene = (): ReplayScene | null => {
    if (scene || sceneFailed !== null) return scene;
    try {
      const shared = sharedGl.renderer;
      // A borrowed canvas on a software rasteriser keeps its drawing buffer (see ReplayScene).
      scene = new ReplayScene(shared ?? canvas, renderQuality().quality, {
        keepBuffer: shared !== null && renderQuality().software,
      });
      if (shared) lent = lendCanvas(shared.domElement, canvas);
      lent?.take();
    } catch (e) {
      sceneFailed = e instanceof Error ? e.message : String(e);
      canvas.hidden = true;
      // Nothing can be drawn, so nothing can play: no transport but Play mode (which simulates without a view).
      for (const c of [playBtn, restartBtn, scrub, timeOut, speedSelect, followBtn]) c.hidden = true;
      stageWrap.prepend(
        h(doc, 'p', {
          class: 'replay-no-webgl',
          'data-testid': 'replay-no-webgl',
          text: `The 3D view is off because WebGL could not start (${sceneFailed}): there is no motion to play here; the replay's numbers, verdict and chart still work.`,
        }),
      );
      return null;
    }
    const sc = scene;
    watchContextLoss(sc.canvas, {
      lost: () => {
        glLost.hidden = false;
      },
      restored: () => {
        glLost.hidden = true;
      },
    });
    // Called every animation frame: touch the DOM only when what it shows changes (the
    // comparisons read back plain properties, which costs no layout; other handlers write them too).
    let shownTime = '';
    sc.onFrame = (t, frame) => {
      const f = String(frame);
      if (!scrubbing && scrub.value !== f) scrub.value = f;
      const time = `${t.toFixed(2)} s`;
      if (time !== shownTime) {
        timeOut.textContent = time;
        shownTime = time;
      }
      const play = sc.playback.paused || frame >= sc.lastFrame ? 'Play' : 'Pause';
      if (playBtn.textContent !== play) playBtn.textContent = play;
      chart?.draw(t);
    };
    return sc;
  };

  const setBadge = (state: 'pending' | 'reproduced' | 'diverged' | 'error', text: string) => {
    badge.dataset.state = state;
    badge.textContent = text;
  };

  const fillGenerations = (run: RunFile) => {
    genSelect.replaceChildren(
      ...run.generations.map((g) =>
        h(doc, 'option', { value: String(g.index), text: `${g.index} · best ${g.stats.best.toFixed(4)}` }),
      ),
    );
  };

  const fillCandidates = (run: RunFile, g: number) => {
    const rec = run.generations[g];
    candSelect.replaceChildren(
      ...rec.fitness.map((f, i) =>
        h(doc, 'option', {
          value: String(i),
          text: `${i} · ${f.toFixed(4)}${rec.elite[i] ? ' · elite' : ''}${i === rec.stats.bestIndex ? ' · ★ best' : ''}`,
        }),
      ),
    );
  };

  const showRecorded = (run: RunFile, g: number, c: number) => {
    const rec = recordedCandidate(run, g, c);
    recordedOut.textContent = formatExact(rec.fitness);
    recordedHash.textContent = rec.stateHash;
    replayedOut.textContent = '…';
    replayedHash.textContent = '…';
    gaitBody.replaceChildren();
    gaitHead.hidden = gaitTable.hidden = true;
    termsBody.replaceChildren(
      ...Object.entries(rec.terms).map(([name, v]) =>
        h(
          doc,
          'tr',
          { 'data-term': name },
          h(doc, 'th', { text: name }),
          h(doc, 'td', { text: formatExact(v as number) }),
          h(doc, 'td', { text: '…' }),
        ),
      ),
    );
    prevBtn.disabled = c <= 0;
    nextBtn.disabled = c >= candidateCount(run, g) - 1;
  };

  const showOutcome = (run: RunFile, o: ReplayOutcome<EvalRecording>) => {
    replayedOut.textContent = formatExact(o.result.fitness);
    replayedHash.textContent = o.result.stateHash;
    for (const tr of Array.from(termsBody.rows)) {
      const name = tr.dataset.term!;
      const v = (o.result.terms as Record<string, number | undefined>)[name];
      const cell = tr.cells[2];
      cell.textContent = v === undefined ? '–' : formatExact(v);
      cell.classList.toggle('replay-mismatch', v !== (o.recorded.terms as Record<string, number>)[name]);
    }
    replayedOut.classList.toggle('replay-mismatch', !o.verdict.fitnessEqual);
    replayedHash.classList.toggle('replay-mismatch', !o.verdict.hashEqual);
    play.set({
      task: run.config.task,
      genome: o.genome,
      engine: run.engine,
      label: `${current?.name ?? 'run'} · generation ${gen}, candidate ${cand}`,
    });
    scenarioPanel.show(
      run,
      gen,
      cand,
      o.genome,
      o.result,
      `${current?.name ?? 'run'} · generation ${gen}, candidate ${cand}`,
    );
    setBadge(
      o.verdict.reproduced ? 'reproduced' : 'diverged',
      o.verdict.reproduced ? '✔ reproduced bit-for-bit' : `✘ ${o.verdict.label}`,
    );
    const lines = [
      o.genomeSource === 'rebuilt'
        ? `Genome rebuilt from the run's log (GA operators re-run over generations 0–${o.recorded.generation}, no physics); simulated ${sim.where}.`
        : `Genome taken verbatim from the run's best genomes (the log could not be rebuilt); simulated ${sim.where}.`,
    ];
    if (o.verbatimMatch !== null)
      lines.push(
        o.verbatimMatch
          ? 'It equals the genome the run kept verbatim, bit for bit.'
          : 'Warning: it differs from the genome the run kept verbatim.',
      );
    if (o.result.flags.nonFinite || o.result.flags.outOfArena)
      lines.push(
        `The episode ended early (${o.result.flags.nonFinite ? 'non-finite state' : 'left the arena'}) after ${o.result.steps} steps.`,
      );
    if (run.app.version !== APP_VERSION)
      lines.push(
        `Recorded with ${run.app.name} ${run.app.version}; this page is ${APP_VERSION}: a different version may simulate differently.`,
      );
    notes.textContent = lines.join(' ');

    const g = o.result.gait;
    gaitHead.hidden = gaitTable.hidden = !g;
    if (g)
      gaitBody.replaceChildren(
        ...gaitRows(g).map(([label, value, title]) =>
          h(doc, 'tr', { title }, h(doc, 'th', { text: label }), h(doc, 'td', { text: value })),
        ),
      );

    // The playback runs on through the judging second after the episode: what the report saw.
    const played = playedPoses(o.result);
    if (played.judged > 0) {
      lines.push(
        `The playback goes on for ${(played.judged / run.config.task.stepHz).toFixed(1)} s after the episode (${run.config.task.episodeSeconds} s): the judging second of the gait report.`,
      );
    }
    const s = ensureScene();
    if (playing && samePoses(playing, played.poses)) {
      // The motion already on screen is the re-simulated one, float for float: it plays on undisturbed.
      lines.push('The motion shown from the start (shipped with the page) is this re-simulation, float for float.');
    } else if (s) {
      if (playing)
        lines.push(
          'The motion shown first (shipped with the page) differs from this re-simulation: the re-simulated one plays now.',
        );
      s.load(run.config.task, played.poses, played.lastFrame);
      scrub.max = String(s.lastFrame);
      scrub.value = '0';
    }
    playing = played.poses;
    notes.textContent = lines.join(' ');
    const series = episodeSeries(o.result.poses, run.config.task);
    chart ??= new TimeChart(chartCanvas);
    chart.setData(
      series.time,
      series.curves.map((c, i) => ({
        label: c.label,
        color: CURVE_COLORS[i % CURVE_COLORS.length],
        values: c.values,
        axis: c.axis,
      })),
    );
  };

  /** Shows candidate (g, c): the recorded values at once, the re-simulated ones when ready. */
  const select = async (g: number, c: number, waited = false): Promise<void> => {
    const r = current;
    if (!r) return;
    const my = ++token;
    gen = g;
    cand = c;
    shownGenome = null;
    el.dispatchEvent(new CustomEvent('replay-select', { detail: { id: r.id, generation: g, candidate: c } }));
    if (genSelect.value !== String(g)) genSelect.value = String(g);
    if (candSelect.options.length !== candidateCount(r.run, g) || candSelect.dataset.generation !== String(g)) {
      fillCandidates(r.run, g);
      candSelect.dataset.generation = String(g);
    }
    candSelect.value = String(c);
    showRecorded(r.run, g, c);
    setBadge('pending', `re-simulating candidate ${c} of generation ${g} …`);
    play.set(null, 're-simulating the candidate');
    scenarioPanel.clear();
    notes.textContent = '';
    const k = known && known.generation === g && known.candidate === c ? known : null;
    const sc = k ? ensureScene() : scene;
    if (!k || playing !== k.poses) playing = null;
    if (k && sc) {
      if (playing !== k.poses) {
        sc.load(r.run.config.task, k.poses, k.lastFrame);
        scrub.max = String(sc.lastFrame);
        scrub.value = '0';
        playing = k.poses;
      }
      setBadge(
        'pending',
        `playing the recorded motion; re-simulating candidate ${c} of generation ${g} here to check it bit for bit …`,
      );
    } else sc?.clear();
    try {
      // The genome's rebuild (main thread) and the re-simulation (a worker) compete with the
      // first frame for two cores (on a software rasteriser the frame is CPU work too): with a
      // motion on screen the check waits until its first frame is shown (FIRST_FRAME_WAIT_MS at
      // most); otherwise it yields once, so the pending state is painted before a (possibly long) rebuild.
      if (k && sc && !waited) performance.mark('ragdoll:replay-wait-frame');
      await (k && sc && !waited ? sc.firstShown(FIRST_FRAME_WAIT_MS) : new Promise((res) => setTimeout(res, 0)));
      if (my !== token) return;
      // The marks let the page's timings (bench/page.ts) split the check into its parts.
      performance.mark('ragdoll:replay-check');
      const outcome = await replayCandidate(r.run, g, c, sim, { key: r.id, cache });
      performance.mark('ragdoll:replay-checked');
      if (my !== token) return;
      shownGenome = outcome.genome;
      showOutcome(r.run, outcome);
    } catch (e) {
      if (my !== token) return;
      setBadge('error', `could not replay: ${e instanceof Error ? e.message : String(e)}`);
    }
  };

  const step = (d: number) => {
    if (!current) return;
    const n = candidateCount(current.run, gen);
    const c = Math.max(0, Math.min(n - 1, cand + d));
    if (c !== cand) void select(gen, c);
  };

  genSelect.addEventListener('change', () => {
    if (!current) return;
    const g = Number(genSelect.value);
    void select(g, Math.min(cand, candidateCount(current.run, g) - 1));
  });
  candSelect.addEventListener('change', () => void select(gen, Number(candSelect.value)));
  prevBtn.addEventListener('click', () => step(-1));
  nextBtn.addEventListener('click', () => step(1));
  playBtn.addEventListener('click', () => {
    if (!scene) return;
    const pb = scene.playback;
    // At the end, Play starts over.
    if (pb.paused || pb.frame >= pb.lastFrame) {
      if (pb.frame >= pb.lastFrame) scene.seek(0);
      pb.paused = false;
    } else pb.paused = true;
    playBtn.textContent = pb.paused ? 'Play' : 'Pause';
  });
  restartBtn.addEventListener('click', () => scene?.restart());
  scrub.addEventListener('input', () => {
    scrubbing = true;
    scene?.seek(Number(scrub.value));
  });
  scrub.addEventListener('change', () => {
    scrubbing = false;
  });
  speedSelect.addEventListener('change', () => {
    if (scene) scene.playback.speed = Number(speedSelect.value);
  });
  followBtn.addEventListener('click', () => {
    const rig = ensureScene()?.rig;
    if (!rig) return;
    rig.mode = rig.mode === 'follow' ? 'free' : 'follow';
    followBtn.textContent = `Camera: ${rig.mode}`;
  });
  closeBtn.addEventListener('click', () => view.close());

  const typing = (t: EventTarget | null) =>
    t instanceof HTMLElement &&
    (t.isContentEditable || ['INPUT', 'SELECT', 'TEXTAREA'].includes(t.tagName)) &&
    !(t instanceof HTMLInputElement && t.type === 'range');
  doc.addEventListener('keydown', (e) => {
    if (el.hidden || e.altKey || e.ctrlKey || e.metaKey) return;
    // Escape leaves from anywhere in the replay, a picker or a field included (a dialog's promise);
    // not while play mode, stacked above it, has the keyboard.
    if (e.key === 'Escape' && (el.contains(e.target as Node) || e.target === doc.body)) {
      view.close();
      return;
    }
    if (typing(e.target)) return;
    if (e.key === 'ArrowLeft') {
      e.preventDefault();
      step(-1);
    } else if (e.key === 'ArrowRight') {
      e.preventDefault();
      step(1);
    } else if (e.key === ' ') {
      e.preventDefault();
      playBtn.click();
    }
  });

  const view: ReplayView = {
    el,
    tools,
    get shown() {
      return current ? { run: current, generation: gen, candidate: cand, genome: shownGenome } : null;
    },
    get scene() {
      return scene;
    },
    showPending(name, progress, early) {
      performance.mark(early ? 'ragdoll:replay-pending-motion' : 'ragdoll:replay-pending');
      token++;
      current = null;
      title.textContent = `Replay · ${name}`;
      setBadge('pending', progress);
      for (const o of [recordedOut, replayedOut, recordedHash, replayedHash]) o.textContent = '…';
      termsBody.replaceChildren();
      notes.textContent = '';
      opening();
      lent?.take();
      // The 3D view starts now, while the run is fetched: its first frames compile the stage's shaders.
      playing = null;
      // Nothing is drawn until there is a motion: the frames of an empty stage would only hold the main thread up.
      scene?.clear();
      scene?.stop();
      const sc = early ? ensureScene() : null;
      if (early) performance.mark('ragdoll:replay-scene');
      if (sc && early) {
        sc.load(early.task, early.poses, early.lastFrame);
        scrub.max = String(sc.lastFrame);
        scrub.value = '0';
        playing = early.poses;
        sc.start();
      }
    },
    async open(r, generation, candidate, motion) {
      if (r.run.generations.length === 0) throw new Error(`"${r.name}" has no completed generation to replay yet.`);
      const waited = motion !== undefined && playing === motion.poses && scene !== null;
      if (waited) {
        // Its motion already plays (showPending): its first frame goes on screen before the
        // pickers and tables are built and the check starts, which hold the main thread.
        const my = token;
        performance.mark('ragdoll:replay-wait-frame');
        await scene!.firstShown(FIRST_FRAME_WAIT_MS);
        if (my !== token || el.hidden) return;
      }
      current = r;
      known = motion ?? null;
      title.textContent = `Replay · ${r.name}`;
      fillGenerations(r.run);
      delete candSelect.dataset.generation;
      opening();
      lent?.take();
      ensureScene()?.start();
      const g = generation ?? r.run.generations.length - 1;
      const c = candidate ?? r.run.generations[g]?.stats.bestIndex ?? 0;
      await select(g, c, waited);
    },
    close() {
      token++;
      if (!el.hidden) {
        el.hidden = true;
        modal.closed();
        opts.onOpenChange?.(false);
        el.dispatchEvent(new CustomEvent('replay-close'));
      }
      scene?.stop();
      lent?.giveBack();
      current = null;
      known = null;
      playing = null;
    },
  };
  return view;
}
