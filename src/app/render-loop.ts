/**
 * The live view's render loop and its frame counters. The view yields to evolution: it renders
 * only when something moved (LiveView.frame), at most maxFps, and never more often than keeps its
 * own cost under a quarter of the main thread while a run is in progress (a software-rendered
 * frame can take 0.25-1 s); "hide the 3D view" stops it. While the view is hidden or covered
 * (replay, play), only the playback's clock runs on, so paced generations keep their pace.
 */
import type { LiveView } from './live-view.ts';
import type { EvolveController } from './model/evolve-controller.ts';

const RENDER_SHARE = 0.25;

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
}

export class RenderLoop {
  private last: number;
  private framesValue = 0;
  private fpsValue = 0;
  private fpsFrames = 0;
  private fpsSince: number;

  constructor(private readonly deps: RenderLoopDeps) {
    this.last = this.fpsSince = performance.now();
  }

  /** Live-view frames rendered since the page loaded. */
  get frames(): number { return this.framesValue; }
  /** Live-view frames rendered in the last full second. */
  get fps(): number { return this.fpsValue; }

  start(): void {
    requestAnimationFrame(this.tick);
  }

  private readonly tick = (now: number): void => {
    requestAnimationFrame(this.tick);
    const { controller, view, hideView } = this.deps;
    // Under a frame cap, skip this display refresh (a small slack keeps 30 on a 60 Hz display).
    const capMs = 1000 / (controller.speed === 'max' ? this.deps.maxFpsAtMax : this.deps.maxFps);
    const minFrameMs = controller.busy && view ? Math.max(capMs, view.renderMs / RENDER_SHARE) : capMs;
    if (now - this.last < minFrameMs - 2) return;
    const dt = Math.max(0, (now - this.last) / 1000);
    this.last = now;
    if (hideView.checked) { controller.playback.advance(dt); return; }
    if (view && !this.deps.covered()) {
      if (view.frame(dt)) {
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
}
