/**
 * The live view's render loop and its frame counters. The view yields to evolution: it renders
 * only when something moved (LiveView.frame), at most maxFps, and never more often than keeps its
 * own cost under a quarter of the main thread while a run is in progress (a software-rendered
 * frame can take 0.25-1 s), and under a quarter of the compositor's time while a stopped run plays
 * on (frameCostMs); "hide the 3D view" stops it. While the view is hidden or covered
 * (replay, play), only the playback's clock runs on, so paced generations keep their pace.
 * Play mode draws through this loop too, on the page's one renderer, at the same frame cap
 * (?fps, renderQuality): while it is open it is the one view drawn.
 */
import type { LiveView } from './live-view.ts';
import type { EvolveController } from './model/evolve-controller.ts';
import { MAX_REAL_DT } from './model/playback.ts';

const RENDER_SHARE = 0.25;
/** The most one live frame moves the clock, however far apart frames are (s). */
const LIVE_MAX_DT = 4;
/** Weight of the newest measure in the smoothed frame cost. */
const COST_WEIGHT = 0.3;
/** A 60 Hz display's refresh; on a faster one the cost reads low by a few ms, on a GPU it is 0 either way. */
const REFRESH_MS = 1000 / 60;
const MAX_WAIT_MS = 5000;
/** Animation frames after a drawn one that its cost is read over (see noteTick). */
const TIMED_TICKS = 3;

export interface RenderLoopDeps {
  controller: EvolveController;
  /** Null when WebGL is unavailable: the clock still runs. */
  view: LiveView | null;
  /** "Hide the 3D view, evolve faster". */
  hideView: HTMLInputElement;
  /** Something covers the live scene (the replay or play view): it is not drawn then. */
  covered(): boolean;
  maxFps: number;
  maxFpsAtMax: number;
  /** Play mode: drawn instead of the live view while it is open (its own text and counters). */
  play?: { readonly isOpen: boolean; frame(dt: number, now: number): void };
}

export class RenderLoop {
  private last: number;
  private framesValue = 0;
  private fpsValue = 0;
  private fpsFrames = 0;
  private fpsSince: number;
  /** A drawn frame being timed: when it began, and how many animation frames have begun since. */
  private timing: { at: number; ticks: number } | null = null;
  /** What a drawn frame costs the compositor (ms, smoothed): see noteTick. */
  private frameCostValue = 0;

  constructor(private readonly deps: RenderLoopDeps) {
    this.last = this.fpsSince = performance.now();
  }

  /**
   * What a drawn frame costs beyond the display's pace (ms): about 0 on a GPU, 0.3-1 s on a
   * software rasteriser (SwiftShader), whose work happens in the browser's GPU process where
   * the main thread's renderMs does not see it.
   */
  get frameCostMs(): number {
    return this.frameCostValue;
  }

  /**
   * Times a drawn frame by the animation frames after it: the browser begins one or two more
   * while the frame is composited (Chromium with SwiftShader: one), then none until its swap is
   * done, so the third to begin after it comes the frame's cost (plus up to three display
   * refreshes) later.
   */
  private noteTick(now: number): void {
    const t = this.timing;
    if (!t || ++t.ticks < TIMED_TICKS) return;
    this.timing = null;
    const ms = now - t.at - TIMED_TICKS * REFRESH_MS;
    // A longer wait is no frame's cost: the page was hidden (no animation frames) or the machine slept.
    if (now - t.at > MAX_WAIT_MS) return;
    const cost = Math.max(0, ms);
    this.frameCostValue =
      this.frameCostValue === 0 ? cost : this.frameCostValue + (cost - this.frameCostValue) * COST_WEIGHT;
  }

  /** The clock's time and the frame count when the text over the view was last refreshed (textDue). */
  private textTime = Number.NaN;
  private textFrames = -1;

  /**
   * Whether the text over the view (the episode's time, the followed ragdoll's terms so far) is
   * due for a refresh: it follows the picture, so while the clock runs it changes only after the
   * view drew; each change is a repaint, which a software rasteriser composites in 0.1-0.3 s, and
   * four a second kept it busy after a run was stopped. Always due when the clock stands (what
   * changes then is not the time), without a view to draw (no WebGL) or with the view hidden.
   */
  textDue(): boolean {
    const { view, hideView, controller } = this.deps;
    const t = controller.playback.time;
    const moved = t !== this.textTime;
    this.textTime = t;
    const drew = this.framesValue !== this.textFrames;
    this.textFrames = this.framesValue;
    return !view || hideView.checked || !moved || drew;
  }

  /** Live-view frames rendered since the page loaded. */
  get frames(): number {
    return this.framesValue;
  }
  /** Live-view frames rendered in the last full second. */
  get fps(): number {
    return this.fpsValue;
  }

  start(): void {
    requestAnimationFrame(this.tick);
  }

  private readonly tick = (now: number): void => {
    requestAnimationFrame(this.tick);
    this.noteTick(now);
    const { controller, view, hideView, play } = this.deps;
    if (play?.isOpen) return this.playTick(now);
    // Under a frame cap, skip this display refresh (a small slack keeps 30 on a 60 Hz display).
    const capMs = 1000 / (controller.speed === 'max' ? this.deps.maxFpsAtMax : this.deps.maxFps);
    // The frames' cost stays under RENDER_SHARE of the main thread while a run is in progress,
    // and under RENDER_SHARE of the compositor's time while a stopped or finished run plays on:
    // drawing it whenever the compositor allowed kept a software rasteriser busy, so whatever
    // came next (the replay's first frame) waited behind its swaps, 0.5-1 s each on a loaded
    // machine. (The still stage before Evolve draws only when something changed.)
    const mainMs = controller.busy && view ? view.renderMs / RENDER_SHARE : 0;
    const playsOn = !controller.busy && controller.shown.kind !== 'none';
    const minFrameMs = Math.max(capMs, mainMs, playsOn ? this.frameCostMs / RENDER_SHARE : 0);
    if (now - this.last < minFrameMs - 2) return;
    const dt = Math.max(0, (now - this.last) / 1000);
    this.last = now;
    // The live clock keeps wall time across the frames this loop itself spaces out: a software
    // rasteriser under load draws a 32-ragdoll frame in about a second, so frames come every few
    // seconds, and at the playback's usual 0.5 s a frame a 2x run played at a quarter of real time
    // (generation 0 still on screen a minute after Evolve, ten generations done). A real stall (a
    // tab in the background) still moves it by no more than LIVE_MAX_DT.
    controller.playback.maxRealDt = Math.min(LIVE_MAX_DT, Math.max(MAX_REAL_DT, (2 * minFrameMs) / 1000));
    if (hideView.checked) {
      controller.playback.advance(dt);
      return;
    }
    if (view && !this.deps.covered()) {
      if (view.frame(dt)) {
        this.timing ??= { at: now, ticks: 0 };
        this.framesValue++;
        this.fpsFrames++;
      }
    } else {
      controller.playback.advance(dt);
    }
    if (now - this.fpsSince >= 1000) {
      this.fpsValue = (this.fpsFrames * 1000) / (now - this.fpsSince);
      this.fpsFrames = 0;
      this.fpsSince = now;
    }
  };

  /**
   * A frame of play mode, at the page's frame cap (not the evolution's: play mode is in front,
   * and what it simulates is its own worker's); the live view's playback clock runs on under it.
   */
  private playTick(now: number): void {
    if (now - this.last < 1000 / this.deps.maxFps - 2) return;
    const dt = Math.min(0.25, Math.max(0, (now - this.last) / 1000));
    this.last = now;
    this.deps.controller.playback.advance(dt);
    this.deps.play!.frame(dt, now);
  }
}
