/**
 * Plays recorded episodes back together on one clock. Pure logic (no DOM, no Three.js), so it
 * is tested in Node.
 *
 * Every candidate of a generation was simulated in its own world; here they share a clock
 * that runs at real time x speed. The clock is a fixed-step accumulator over the physics steps
 * (1 / stepHz): `frame` is the last whole step reached and `alpha` how far the clock is
 * towards the next one, so the view interpolates between two recorded physics frames instead of
 * showing steps that judder against the display's refresh rate.
 *
 * Recordings arrive one by one while the pool works (streaming); a track that is not there yet
 * is simply not shown. The clock waits at the spawn pose until every track is in, or at most
 * `maxWait` seconds after the first one arrived, so a small population starts together and a
 * large one does not stall the view; a track arriving after the start joins at the clock's
 * time (its pose there is exactly what its world computed). A paced generation ends when every expected track has arrived and the
 * clock has passed the longest of them; `loop` (used for Max speed) wraps the clock instead.
 */
import { frameCount } from '../../core/body/pose.ts';

/**
 * Longest wall-clock step the clock takes in one update: a stall (tab in the background, a
 * long GC) does not jump through the episode, while a slow display (down to 2 fps, e.g. a
 * software renderer) still plays at the chosen speed.
 */
export const MAX_REAL_DT = 0.5;

export class Playback {
  /** Recorded poses per slot (null until its recording arrives). */
  readonly tracks: (Float32Array | null)[] = [];
  /** Frames per slot, cached (0 for a missing track). */
  private frames: number[] = [];
  private expected = 0;
  private arrived = 0;
  private stepDt = 1 / 60;
  /** Frames of the full episode: the clock's end even if every track ended early. */
  private episodeFrames = 1;
  /** Last whole physics step the clock has reached. */
  frame = 0;
  /** Seconds accumulated past `frame`, in [0, stepDt). */
  private acc = 0;
  speed = 1;
  paused = false;
  loop = false;
  private started = false;
  /** Real seconds since the first track arrived, while the clock has not started. */
  private waited = 0;
  /** Longest real wait (s) for the remaining tracks before the clock starts anyway. */
  maxWait = 1;
  /**
   * Longest wall-clock step per update (MAX_REAL_DT). A video recording lifts it: its frames are
   * stamped with wall time, so the clock must keep wall time too, however slowly frames come.
   */
  maxRealDt = MAX_REAL_DT;
  private waiters: Array<() => void> = [];
  /**
   * The last frame the clock may reach for now (a recording still arriving: growing-motion.ts):
   * at it the clock waits instead of treating the track as ended. Infinity: no bound.
   */
  bound = Infinity;

  /** Starts a new generation of `count` slots simulated at `stepHz` for `episodeSteps` steps. */
  reset(count: number, stepHz: number, episodeSteps: number, loop = false): void {
    this.release();
    this.tracks.length = count;
    this.frames.length = count;
    for (let i = 0; i < count; i++) {
      this.tracks[i] = null;
      this.frames[i] = 0;
    }
    this.expected = count;
    this.arrived = 0;
    this.stepDt = 1 / stepHz;
    this.episodeFrames = episodeSteps + 1;
    this.frame = 0;
    this.acc = 0;
    this.loop = loop;
    this.started = false;
    this.waited = 0;
    this.bound = Infinity;
  }

  /** The episode turned out `lastFrame` frames long (a recording that arrived in chunks). */
  end(lastFrame: number): void {
    this.episodeFrames = lastFrame + 1;
    this.bound = Infinity;
    if (this.frame > lastFrame) this.frame = lastFrame;
    this.settle();
  }

  /** Hands slot `i` its recording, of which `frames` are in (see the class comment for when the clock starts). */
  setTrack(i: number, poses: Float32Array, frames = frameCount(poses)): void {
    if (i < 0 || i >= this.tracks.length)
      throw new RangeError(`playback slot ${i} out of range 0..${this.tracks.length - 1}`);
    if (this.tracks[i] === null) this.arrived++;
    this.tracks[i] = poses;
    this.frames[i] = Math.min(frames, frameCount(poses));
    if (this.allArrived) this.started = true;
    this.settle();
  }

  /** Slot `i` will get no recording (nothing to draw): the generation does not wait for it. */
  drop(i: number): void {
    if (i < 0 || i >= this.tracks.length || this.tracks[i] !== null) return;
    this.expected--;
    if (this.arrived > 0 && this.allArrived) this.started = true;
    this.settle();
  }

  get count(): number {
    return this.tracks.length;
  }
  get lastFrame(): number {
    return this.episodeFrames - 1;
  }
  /** Seconds of one recorded step (1 / stepHz). */
  get stepSeconds(): number {
    return this.stepDt;
  }
  /** Seconds into the episode the clock shows. */
  get time(): number {
    return (this.frame + this.acc / this.stepDt) * this.stepDt;
  }
  get allArrived(): boolean {
    return this.arrived >= this.expected;
  }
  /** A paced generation is over: every track is in and the clock reached the episode's end. */
  get finished(): boolean {
    return !this.loop && this.allArrived && (this.frame >= this.lastFrame || this.arrived === 0);
  }
  /** Whether the clock runs (false while waiting for the first tracks). */
  get running(): boolean {
    return this.started;
  }

  /** Advances the clock by `realDt` seconds of wall time (scaled by speed). */
  advance(realDt: number): void {
    if (this.paused || !(realDt > 0)) return;
    if (!this.started) {
      if (this.arrived === 0) return;
      this.waited += realDt;
      if (this.waited < this.maxWait && !this.allArrived) return;
      this.started = true;
    }
    this.acc += Math.min(realDt, this.maxRealDt) * this.speed;
    const last = Math.min(this.lastFrame, this.bound);
    while (this.acc >= this.stepDt) {
      if (this.frame < last) {
        this.frame++;
        this.acc -= this.stepDt;
      } else if (this.loop && last === this.lastFrame) {
        this.frame = 0;
        this.acc -= this.stepDt;
      } else {
        this.acc = 0;
        break;
      }
    }
    if (!this.loop && this.frame >= last) this.acc = 0;
    this.settle();
  }

  /**
   * Where slot `i` stands: the two recorded frames around the clock and the blend between them.
   * A track that ended early (fell out of the arena) holds its last frame. Returns false when
   * the slot has no recording yet. Writes into `out` to keep the render loop allocation-free.
   */
  sample(i: number, out: { a: number; b: number; alpha: number }): boolean {
    const n = this.frames[i];
    if (!n) return false;
    if (this.frame >= n - 1) {
      out.a = n - 1;
      out.b = n - 1;
      out.alpha = 0;
    } else {
      out.a = this.frame;
      out.b = this.frame + 1;
      out.alpha = this.acc / this.stepDt;
    }
    return true;
  }

  /** Jumps to the end (e.g. when switching to Max, or when the page is hidden and nobody watches). */
  skip(): void {
    this.frame = this.lastFrame;
    this.acc = 0;
    this.started = true;
    this.settle();
  }

  /** Resolves once the generation's playback is over (immediately if it already is). */
  whenFinished(): Promise<void> {
    if (this.finished) return Promise.resolve();
    return new Promise((resolve) => this.waiters.push(resolve));
  }

  /** Lets whoever waits go on without the playback finishing (stop, mode change). */
  release(): void {
    const w = this.waiters;
    this.waiters = [];
    for (const f of w) f();
  }

  private settle(): void {
    if (this.waiters.length > 0 && this.finished) this.release();
  }
}
