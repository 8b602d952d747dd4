/**
 * Replay mode (thesis 2.2.4, 3.4, figure 22): a full-window view over the app. Pick a generation
 * and a candidate (pickers, previous / next buttons, arrow keys); the candidate's genome is
 * rebuilt from the run's log and simulated once, in a worker; the recorded fitness and hash are
 * shown next to the re-simulated ones with a "reproduced bit-for-bit" / "diverged" badge. The
 * trajectory plays back with play / pause / restart, a scrubber and 0.25x-8x speed, the follow
 * camera on the ragdoll, and its fitness terms over time. A new selection cancels the episode
 * of the one before (LatestOnly): ten quick clicks on "next" leave one episode to finish.
 */
import type { RunFile } from '../../core/runfile/index.ts';
import type { TaskConfig } from '../../core/task.ts';
import { candidateCount, GenomeCache, replayCandidate, type ReplayOutcome } from '../../core/runfile/replay.ts';
import { errorText } from '../../core/util/error-text.ts';
import type { EvalRecording } from '../../sim/evaluate.ts';
import { watchContextLoss } from '../gl-loss.ts';
import { LatestOnly } from '../latest-only.ts';
import type { GrowingMotion } from '../model/growing-motion.ts';
import { episodeSeries } from '../model/series.ts';
import { playedPoses, samePoses } from '../model/replay-poses.ts';
import { poolSimulator } from '../model/simulators.ts';
import { playEntry, type PlayEntry } from '../play/play-entry.ts';
import { renderQuality } from '../render-quality.ts';
import { ScenarioPanel } from '../scenario/scenario-panel.ts';
import { GaitPanel } from '../gait/gait-panel.ts';
import { sharedGl } from '../scene.ts';
import { h } from '../ui/dom.ts';
import { lendCanvas, type LentCanvas } from '../ui/lend-canvas.ts';
import { modalFocus } from './modal-focus.ts';
import { ReplayPanel } from './replay-panel.ts';
import { showRecorded, showResimulated } from './replay-results.ts';
import { ReplayScene } from './replay-scene.ts';
import { mountRace } from './race.ts';
import { TimeChart } from './time-chart.ts';
import type { KnownMotion, ReplayRun, ReplayView, ReplayViewOptions } from './replay-types.ts';

export type { KnownMotion, ReplayRun, ReplayView, ReplayViewOptions } from './replay-types.ts';

/**
 * How long the check waits at most for a known motion's first frame to be on screen (ms): the
 * page's target for that frame. A slower one is held up by more than the check (a fresh page's
 * own start: workers, the engine's compilation, the first shaders), and the verdict (target 8 s)
 * should not wait on it. Not on any simulation path: it only orders the page's work.
 */
const FIRST_FRAME_WAIT_MS = 1000;
const CURVE_COLORS = ['#3ddc84', '#7aa7ff', '#ffd166', '#c792ea', '#ff8a65'];

export function createReplayView(doc: Document, opts: ReplayViewOptions): ReplayView {
  return new Replay(doc, opts);
}

class Replay implements ReplayView {
  private readonly p: ReplayPanel;
  private readonly play: PlayEntry | null;
  private readonly scenarios: ScenarioPanel;
  /** The gait lab of the shown candidate (src/app/gait). */
  private readonly gait: GaitPanel;
  private readonly modal: ReturnType<typeof modalFocus>;
  private readonly cache = new GenomeCache();
  private readonly sim: ReturnType<typeof poolSimulator>;
  /** The selection whose episode is simulated: a newer one cancels it. */
  private readonly latest = new LatestOnly();
  private current: ReplayRun | null = null;
  private gen = 0;
  private cand = 0;
  /** The shown candidate's genome once its re-simulation is done (null: not yet). */
  private shownGenome: Float32Array | null = null;
  private sceneValue: ReplayScene | null = null;
  /** Why the 3D view could not start (null: it did, or was not tried yet). */
  private sceneFailed: string | null = null;
  private chart: TimeChart | null = null;
  private scrubbing = false;
  /** The poses on screen (null: none yet for this candidate). */
  private playing: Float32Array | null = null;
  /** Motion to play at once for one candidate of the run being opened. */
  private known: KnownMotion | null = null;
  /** The page's canvas while it is lent to the replay (null: the replay has its own canvas). */
  private lent: LentCanvas | null = null;

  constructor(
    private readonly doc: Document,
    private readonly opts: ReplayViewOptions,
  ) {
    this.sim = poolSimulator(opts.pool);
    // Play mode (src/app/play): the replay pauses underneath and goes on where it was.
    this.play = opts.play
      ? playEntry(doc, opts.play, { pause: () => this.sceneValue?.stop(), resume: () => this.sceneValue?.start() })
      : null;
    // Per-scenario results and a picker that re-simulates one scenario (src/app/scenario).
    this.scenarios = new ScenarioPanel(doc, {
      pool: opts.pool,
      play: this.play,
      load: (task, poses, last) => void this.load(task, poses, last),
    });
    this.p = new ReplayPanel(doc, { scenarios: this.scenarios.el, playButton: this.play?.button ?? null });
    this.gait = new GaitPanel(doc);
    this.scenarios.el.after(this.gait.el);
    this.modal = modalFocus(this.p.el);
    this.wire();
    // Compare generations: their bests side by side in lanes (race.ts).
    const self = this;
    mountRace(
      {
        el: this.p.el,
        tools: this.p.tools,
        get scene() {
          return self.sceneValue;
        },
        run: () => this.current,
        reselect: () => void (this.current && this.select(this.gen, this.cand)),
      },
      opts.pool,
    );
  }

  get el(): HTMLElement {
    return this.p.el;
  }
  get tools(): HTMLElement {
    return this.p.tools;
  }
  get scene(): ReplayScene | null {
    return this.sceneValue;
  }
  get shown(): ReplayView['shown'] {
    const r = this.current;
    return r ? { run: r, generation: this.gen, candidate: this.cand, genome: this.shownGenome } : null;
  }

  /** The one way a recording goes on screen: loaded from its start, the scrubber reset. */
  private load(task: TaskConfig, poses: Float32Array, lastFrame: number, growing?: GrowingMotion): ReplayScene | null {
    const s = this.ensureScene();
    if (!s) return null;
    s.load(task, poses, lastFrame);
    this.p.scrub.max = String(s.lastFrame);
    this.p.scrub.value = '0';
    this.playing = poses;
    // Once the episode ends its recording replaces the frames so far (the same floats: it plays on).
    if (growing)
      s.follow(growing, () => {
        this.p.scrub.max = String(s.lastFrame);
        this.playing = growing.poses;
      });
    return s;
  }

  private opening(): void {
    if (!this.el.hidden) return;
    this.el.hidden = false;
    this.modal.opened();
    this.opts.onOpenChange?.(true);
  }

  /** The 3D view, created on first use; null where WebGL is unavailable (the numbers still work). */
  private ensureScene(): ReplayScene | null {
    if (this.sceneValue || this.sceneFailed !== null) return this.sceneValue;
    const { p } = this;
    let sc: ReplayScene;
    try {
      const shared = sharedGl.renderer;
      const q = renderQuality(shared?.getContext());
      // A borrowed canvas on a software rasteriser keeps its drawing buffer (see ReplayScene).
      sc = new ReplayScene(shared ?? p.canvas, q.quality, { keepBuffer: shared !== null && q.software });
      if (shared) this.lent = lendCanvas(shared.domElement, p.canvas, { className: 'replay-canvas' });
      this.lent?.take();
    } catch (e) {
      this.sceneFailed = errorText(e);
      p.showNoWebgl(this.sceneFailed);
      return null;
    }
    this.sceneValue = sc;
    watchContextLoss(sc.canvas, { lost: () => (p.glLost.hidden = false), restored: () => (p.glLost.hidden = true) });
    // Called every animation frame: touch the DOM only when what it shows changes (the
    // comparisons read back plain properties, which costs no layout; other handlers write them too).
    let shownTime = '';
    sc.onFrame = (t, frame) => {
      const f = String(frame);
      if (!this.scrubbing && p.scrub.value !== f) p.scrub.value = f;
      const time = `${t.toFixed(2)} s`;
      if (time !== shownTime) {
        p.timeOut.textContent = time;
        shownTime = time;
      }
      const label = sc.playback.paused || frame >= sc.lastFrame ? 'Play' : 'Pause';
      if (p.playBtn.textContent !== label) p.playBtn.textContent = label;
      this.chart?.draw(t);
    };
    return sc;
  }

  private showOutcome(run: RunFile, o: ReplayOutcome<EvalRecording>, where: string): void {
    const label = `${this.current?.name ?? 'run'} · generation ${this.gen}, candidate ${this.cand}`;
    this.play?.set({ task: run.config.task, genome: o.genome, engine: run.engine, label });
    this.scenarios.show(run, this.gen, this.cand, o.genome, o.result, label);
    this.gait.show(run.config.task, o.result);
    const played = playedPoses(o.result);
    const lines = showResimulated(this.p, run, o, where, played.judged);
    if (this.playing && samePoses(this.playing, played.poses)) {
      // The motion already on screen is the re-simulated one, float for float: it plays on undisturbed.
      lines.push(
        this.known?.growing
          ? 'The motion shown from the start is this re-simulation, played frame by frame as it ran.'
          : 'The motion shown from the start (shipped with the page) is this re-simulation, float for float.',
      );
    } else {
      if (this.playing && this.sceneValue)
        lines.push(
          'The motion shown first (shipped with the page) differs from this re-simulation: the re-simulated one plays now.',
        );
      this.load(run.config.task, played.poses, played.lastFrame);
    }
    this.playing = played.poses;
    this.p.notes.textContent = lines.join(' ');
    const series = episodeSeries(o.result.poses, run.config.task);
    this.chart ??= new TimeChart(this.p.chartCanvas);
    this.chart.setData(
      series.time,
      series.curves.map((c, i) => ({
        label: c.label,
        color: CURVE_COLORS[i % CURVE_COLORS.length],
        values: c.values,
        axis: c.axis,
      })),
    );
  }

  /** Shows candidate (g, c): the recorded values at once, the re-simulated ones when ready. */
  private async select(g: number, c: number, waited = false): Promise<void> {
    const r = this.current;
    if (!r) return;
    const { p } = this;
    const signal = this.latest.next();
    this.gen = g;
    this.cand = c;
    this.shownGenome = null;
    this.el.dispatchEvent(new CustomEvent('replay-select', { detail: { id: r.id, generation: g, candidate: c } }));
    if (p.genSelect.value !== String(g)) p.genSelect.value = String(g);
    if (p.candSelect.options.length !== candidateCount(r.run, g) || p.candSelect.dataset.generation !== String(g)) {
      p.fillCandidates(r.run, g);
      p.candSelect.dataset.generation = String(g);
    }
    p.candSelect.value = String(c);
    showRecorded(p, r.run, g, c);
    p.setBadge('pending', `re-simulating candidate ${c} of generation ${g} …`);
    this.play?.set(null, 're-simulating the candidate');
    this.scenarios.clear();
    this.gait.clear();
    p.notes.textContent = '';
    const k = this.known && this.known.generation === g && this.known.candidate === c ? this.known : null;
    if (!k || this.playing !== k.poses) this.playing = null;
    const sc = k ? this.ensureScene() : this.sceneValue;
    if (k && sc) {
      if (this.playing !== k.poses) this.load(r.run.config.task, k.poses, k.lastFrame, k.growing);
      p.setBadge(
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
      if (signal.aborted) return;
      // The marks let the page's timings (bench/page.ts) split the check into its parts.
      performance.mark('ragdoll:replay-check');
      const outcome = await replayCandidate(r.run, g, c, this.sim, { key: r.id, cache: this.cache, signal });
      performance.mark('ragdoll:replay-checked');
      if (signal.aborted) return;
      this.shownGenome = outcome.genome;
      this.showOutcome(r.run, outcome, this.sim.where);
    } catch (e) {
      if (signal.aborted) return;
      p.setBadge('error', `could not replay: ${errorText(e)}`);
    }
  }

  private step(d: number): void {
    if (!this.current) return;
    const n = candidateCount(this.current.run, this.gen);
    const c = Math.max(0, Math.min(n - 1, this.cand + d));
    if (c !== this.cand) void this.select(this.gen, c);
  }

  private togglePlay(): void {
    const sc = this.sceneValue;
    if (!sc) return;
    const pb = sc.playback;
    // At the end, Play starts over.
    if (pb.paused || pb.frame >= pb.lastFrame) {
      if (pb.frame >= pb.lastFrame) sc.seek(0);
      pb.paused = false;
    } else pb.paused = true;
    this.p.playBtn.textContent = pb.paused ? 'Play' : 'Pause';
  }

  private wire(): void {
    const { p } = this;
    p.genSelect.addEventListener('change', () => {
      if (!this.current) return;
      const g = Number(p.genSelect.value);
      void this.select(g, Math.min(this.cand, candidateCount(this.current.run, g) - 1));
    });
    p.candSelect.addEventListener('change', () => void this.select(this.gen, Number(p.candSelect.value)));
    p.prevBtn.addEventListener('click', () => this.step(-1));
    p.nextBtn.addEventListener('click', () => this.step(1));
    p.playBtn.addEventListener('click', () => this.togglePlay());
    p.restartBtn.addEventListener('click', () => this.sceneValue?.restart());
    p.scrub.addEventListener('input', () => {
      this.scrubbing = true;
      this.sceneValue?.seek(Number(p.scrub.value));
    });
    p.scrub.addEventListener('change', () => {
      this.scrubbing = false;
    });
    p.speedSelect.addEventListener('change', () => {
      if (this.sceneValue) this.sceneValue.playback.speed = Number(p.speedSelect.value);
    });
    p.followBtn.addEventListener('click', () => {
      const rig = this.ensureScene()?.rig;
      if (!rig) return;
      rig.mode = rig.mode === 'follow' ? 'free' : 'follow';
      p.followBtn.textContent = `Camera: ${rig.mode}`;
    });
    p.closeBtn.addEventListener('click', () => this.close());

    const typing = (t: EventTarget | null) =>
      t instanceof HTMLElement &&
      (t.isContentEditable || ['INPUT', 'SELECT', 'TEXTAREA'].includes(t.tagName)) &&
      !(t instanceof HTMLInputElement && t.type === 'range');
    this.doc.addEventListener('keydown', (e) => {
      if (this.el.hidden || e.altKey || e.ctrlKey || e.metaKey) return;
      // Escape leaves from anywhere in the replay, a picker or a field included (a dialog's promise);
      // not while play mode, stacked above it, has the keyboard.
      if (e.key === 'Escape' && (this.el.contains(e.target as Node) || e.target === this.doc.body)) {
        this.close();
        return;
      }
      if (typing(e.target)) return;
      const act = { ArrowLeft: () => this.step(-1), ArrowRight: () => this.step(1), ' ': () => this.togglePlay() }[
        e.key
      ];
      if (!act) return;
      e.preventDefault();
      act();
    });
  }

  showPending(name: string, progress: string, early?: { task: TaskConfig; poses: Float32Array; lastFrame: number }) {
    const { p } = this;
    performance.mark(early ? 'ragdoll:replay-pending-motion' : 'ragdoll:replay-pending');
    this.latest.cancel();
    this.current = null;
    p.title.textContent = `Replay · ${name}`;
    p.setBadge('pending', progress);
    for (const o of [p.recordedOut, p.replayedOut, p.recordedHash, p.replayedHash]) o.textContent = '…';
    p.termsBody.replaceChildren();
    p.notes.textContent = '';
    this.opening();
    this.lent?.take();
    // The 3D view starts now, while the run is fetched: its first frames compile the stage's shaders.
    this.playing = null;
    // Nothing is drawn until there is a motion: the frames of an empty stage would only hold the main thread up.
    this.sceneValue?.clear();
    this.sceneValue?.stop();
    if (!early) return;
    const sc = this.ensureScene();
    performance.mark('ragdoll:replay-scene');
    if (sc && this.load(early.task, early.poses, early.lastFrame)) sc.start();
  }

  async open(r: ReplayRun, generation?: number, candidate?: number, motion?: KnownMotion): Promise<void> {
    if (r.run.generations.length === 0) throw new Error(`"${r.name}" has no completed generation to replay yet.`);
    const sc = this.sceneValue;
    const waited = motion !== undefined && this.playing === motion.poses && sc !== null;
    if (waited) {
      // Its motion already plays (showPending): its first frame goes on screen before the
      // pickers and tables are built and the check starts, which hold the main thread.
      const signal = this.latest.next();
      performance.mark('ragdoll:replay-wait-frame');
      await sc.firstShown(FIRST_FRAME_WAIT_MS);
      if (signal.aborted || this.el.hidden) return;
    }
    this.current = r;
    this.known = motion ?? null;
    this.p.title.textContent = `Replay · ${r.name}`;
    this.p.fillGenerations(r.run);
    delete this.p.candSelect.dataset.generation;
    this.opening();
    this.lent?.take();
    this.ensureScene()?.start();
    const g = generation ?? r.run.generations.length - 1;
    const c = candidate ?? r.run.generations[g]?.stats.bestIndex ?? 0;
    await this.select(g, c, waited);
  }

  close(): void {
    this.latest.cancel();
    if (!this.el.hidden) {
      this.el.hidden = true;
      this.modal.closed();
      this.opts.onOpenChange?.(false);
      this.el.dispatchEvent(new CustomEvent('replay-close'));
    }
    this.sceneValue?.stop();
    this.lent?.giveBack();
    this.current = null;
    this.known = null;
    this.playing = null;
  }
}
