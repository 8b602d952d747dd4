// The live view's render loop against a model of the browser's frame pipeline (animation frames
// on a virtual clock): on a software rasteriser, where a drawn frame keeps the compositor busy for
// hundreds of ms, a stopped run's view (playing on) takes at most about a quarter of the compositor's time, so
// whatever comes next (the replay's first frame) rarely waits behind one of its swaps; on a GPU,
// where a frame costs nothing there, the loop draws at its frame cap as before.
import { afterEach, beforeEach, describe, expect, it } from 'vitest';
import { RenderLoop, type RenderLoopDeps } from '../src/app/render-loop.ts';
import { Playback } from '../src/app/model/playback.ts';

const REFRESH = 1000 / 60;

interface Pipeline {
  draws: number[];
  run(ms: number): void;
}

/**
 * Animation frames every display refresh; after a frame that drew, one more begins while it is
 * composited, and the next waits until its swap is done (`costMs` after it was drawn), as
 * Chromium's does with SwiftShader.
 */
function pipeline(costMs: number, busy = false): Pipeline {
  let queue: FrameRequestCallback[] = [];
  const g = globalThis as unknown as { requestAnimationFrame: (cb: FrameRequestCallback) => number };
  g.requestAnimationFrame = (cb) => {
    queue.push(cb);
    return queue.length;
  };
  const draws: number[] = [];
  let now = performance.now();
  const view = {
    renderMs: 2,
    frame: () => {
      draws.push(now);
      return true;
    },
  };
  const deps = {
    controller: { speed: 1, busy, shown: { kind: 'generation' }, playback: { advance: () => {}, time: 0 } },
    view,
    hideView: { checked: false },
    covered: () => false,
    maxFps: 30,
    maxFpsAtMax: 10,
  } as unknown as RenderLoopDeps;
  const loop = new RenderLoop(deps);
  loop.start();
  return {
    draws,
    run(ms) {
      const end = now + ms;
      // Swaps one after another; a tick waits for the swap of the frame drawn two ticks before it.
      let swapEnd = -Infinity,
        gate = -Infinity;
      while (now < end) {
        const cbs = queue;
        queue = [];
        const drawn = draws.length;
        for (const cb of cbs) cb(now);
        const next = Math.max(now + REFRESH, gate);
        gate = -Infinity;
        if (draws.length > drawn) {
          swapEnd = Math.max(swapEnd, now) + costMs;
          gate = swapEnd + REFRESH;
        }
        now = next;
      }
    },
  };
}

describe("RenderLoop pacing by the compositor's cost", () => {
  let saved: unknown;
  beforeEach(() => {
    saved = (globalThis as { requestAnimationFrame?: unknown }).requestAnimationFrame;
  });
  afterEach(() => {
    (globalThis as { requestAnimationFrame?: unknown }).requestAnimationFrame = saved;
  });

  it("keeps a stopped run's view under about a quarter of the compositor on a software rasteriser (500 ms a frame)", () => {
    const p = pipeline(500);
    p.run(60_000);
    // Busy share: drawn frames times their cost over the minute. Drawing whenever the pipeline
    // lets it (as before) keeps the compositor busy all the time: about 117 frames.
    const share = (p.draws.length * 500) / 60_000;
    expect(p.draws.length).toBeGreaterThan(10);
    expect(share).toBeLessThanOrEqual(0.3);
    // After the first few frames (the cost is learnt from them) no two frames are closer than the cost over the share.
    const gaps = p.draws.slice(4).map((t, i) => t - p.draws[i + 3]);
    expect(Math.min(...gaps)).toBeGreaterThanOrEqual(0.25 ** -1 * 500 * 0.8);
  });

  it("while a run is in progress, paces by the main thread's cost alone, as before (the run's own rule)", () => {
    const p = pipeline(500, true);
    p.run(60_000);
    // renderMs 2 ms allows every frame the pipeline lets through: the compositor busy throughout.
    expect((p.draws.length * 500) / 60_000).toBeGreaterThan(0.9);
  });

  it('draws at its frame cap (30 a second) where a frame costs the compositor nothing', () => {
    const p = pipeline(0);
    p.run(10_000);
    // 300 at the cap; a 60 Hz display's refreshes allow 30 a second exactly (every other one).
    expect(p.draws.length).toBeGreaterThanOrEqual(295);
    expect(p.draws.length).toBeLessThanOrEqual(301);
  });

  it('has the text over the view follow the picture: refreshed after a frame or while the clock stands, not as the clock runs undrawn', () => {
    const playback = { time: 0, advance: () => {} };
    const frames: FrameRequestCallback[] = [];
    (globalThis as unknown as { requestAnimationFrame: (cb: FrameRequestCallback) => number }).requestAnimationFrame = (
      cb,
    ) => frames.push(cb);
    const hideView = { checked: false };
    const loop = new RenderLoop({
      controller: { speed: 1, busy: false, shown: { kind: 'generation' }, playback },
      view: { renderMs: 2, frame: () => true },
      hideView,
      covered: () => false,
      maxFps: 30,
      maxFpsAtMax: 10,
    } as unknown as RenderLoopDeps);
    loop.start();
    expect(loop.textDue()).toBe(true);
    // The clock runs, the view has not drawn: not due.
    playback.time = 0.25;
    expect(loop.textDue()).toBe(false);
    playback.time = 0.5;
    expect(loop.textDue()).toBe(false);
    // A frame drawn: due.
    frames.shift()!(performance.now() + 1000);
    expect(loop.frames).toBe(1);
    playback.time = 0.75;
    expect(loop.textDue()).toBe(true);
    // The clock stands (paused, ended): due every time (speed, selection and form changes show).
    expect(loop.textDue()).toBe(true);
    // The view hidden: due.
    playback.time = 1;
    hideView.checked = true;
    expect(loop.textDue()).toBe(true);
  });

  it('draws play mode instead of the live view while it is open, at the page cap, the playback clock running on', () => {
    const frames: FrameRequestCallback[] = [];
    (globalThis as unknown as { requestAnimationFrame: (cb: FrameRequestCallback) => number }).requestAnimationFrame = (
      cb,
    ) => frames.push(cb);
    let advanced = 0;
    const liveDraws: number[] = [],
      playDraws: number[] = [];
    const play = { isOpen: false, frame: (_dt: number, now: number) => void playDraws.push(now) };
    const loop = new RenderLoop({
      // A run in progress with a costly view: play mode is not held to the evolution's pacing.
      controller: {
        speed: 1,
        busy: true,
        shown: { kind: 'generation' },
        playback: { time: 0, advance: () => advanced++ },
      },
      view: { renderMs: 500, frame: (dt: number) => liveDraws.push(dt) > 0 },
      hideView: { checked: false },
      covered: () => false,
      maxFps: 20,
      maxFpsAtMax: 10,
      play,
    } as unknown as RenderLoopDeps);
    loop.start();
    let now = performance.now();
    const run = (ms: number) => {
      for (const end = now + ms; now < end; now += REFRESH) frames.shift()!(now);
    };
    play.isOpen = true;
    run(10_000);
    expect(liveDraws).toEqual([]);
    // 20 a second, the page's cap: every third refresh of a 60 Hz display.
    expect(playDraws.length).toBeGreaterThanOrEqual(195);
    expect(playDraws.length).toBeLessThanOrEqual(201);
    expect(advanced).toBe(playDraws.length);
    play.isOpen = false;
    const before = playDraws.length;
    run(2000);
    expect(playDraws.length).toBe(before);
    expect(liveDraws.length).toBeGreaterThan(0);
  });

  it("keeps the live clock on wall time when it spaces a run's frames seconds apart (a costly frame), at the chosen speed", () => {
    const frames: FrameRequestCallback[] = [];
    (globalThis as unknown as { requestAnimationFrame: (cb: FrameRequestCallback) => number }).requestAnimationFrame = (
      cb,
    ) => frames.push(cb);
    // A generation of 10 s episodes at 60 Hz, played at 2x.
    const playback = new Playback();
    playback.reset(1, 60, 600, true);
    playback.setTrack(0, new Float32Array(601 * 8 * 7));
    playback.speed = 2;
    // A frame costing 1 s of the main thread during a run: the loop draws one every 4 s.
    const loop = new RenderLoop({
      controller: { speed: 2, busy: true, shown: { kind: 'generation' }, playback },
      view: { renderMs: 1000, frame: (dt: number) => (playback.advance(dt), true) },
      hideView: { checked: false },
      covered: () => false,
      maxFps: 30,
      maxFpsAtMax: 10,
    } as unknown as RenderLoopDeps);
    loop.start();
    let now = performance.now();
    for (let i = 0; i < 4; i++) {
      now += 4000;
      frames.shift()!(now);
      while (frames.length > 1) frames.shift();
    }
    // 16 s of wall time at 2x: 32 s of episodes (looped), not the 4 x 0.5 x 2 = 4 s of a clock capped at 0.5 s a frame.
    expect(playback.maxRealDt).toBe(4);
    expect(loop.frames).toBeGreaterThanOrEqual(3);
    expect(playback.frame).toBe((32 * 60) % 601);
  });
});
