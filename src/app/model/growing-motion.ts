/**
 * A recording that arrives while its episode runs: chunks of frames from the worker
 * (sim/evaluate.ts onFrames, in the order a replay plays them), then the whole recording once
 * the episode ends. A replay plays the frames in so far (its clock waits at the last one:
 * Playback.bound) and swaps in the final recording when it comes; the verdict is given from that
 * final result only, never from the chunks. Pure: no DOM.
 */
import { FRAME_FLOATS, frameCount } from '../../core/body/pose.ts';

export class GrowingMotion {
  /** The frames so far (a buffer of `lastFrame + 1` frames, the first `frames` filled); once done, the recording. */
  poses: Float32Array;
  /** Frames in so far, contiguous from frame 0. */
  frames = 0;
  /** The most frames less one the episode can have; once done, the recording's last frame. */
  lastFrame: number;
  done = false;
  private readonly listeners = new Set<() => void>();

  /** `lastFrame`: the longest the episode can be (its steps and the judging second's). */
  constructor(lastFrame: number) {
    this.lastFrame = lastFrame;
    this.poses = new Float32Array((lastFrame + 1) * FRAME_FLOATS);
  }

  /** Frames `from`, from + 1, …: ignored once done, or when they would leave a gap (a chunk lost). */
  add(from: number, chunk: Float32Array): void {
    if (this.done || from > this.frames || !(from >= 0) || chunk.length % FRAME_FLOATS !== 0) return;
    const end = from + chunk.length / FRAME_FLOATS;
    if (end > this.lastFrame + 1) {
      // Longer than expected (another scenario's length): room for it.
      const bigger = new Float32Array(end * FRAME_FLOATS);
      bigger.set(this.poses.subarray(0, this.frames * FRAME_FLOATS));
      this.poses = bigger;
      this.lastFrame = end - 1;
    }
    this.poses.set(chunk, from * FRAME_FLOATS);
    if (end <= this.frames) return;
    this.frames = end;
    this.notify();
  }

  /** The episode ended: its whole recording (as played) and last frame replace the chunks. */
  finish(poses: Float32Array, lastFrame: number): void {
    if (this.done) return;
    this.done = true;
    this.poses = poses;
    this.frames = frameCount(poses);
    this.lastFrame = lastFrame;
    this.notify();
  }

  /** Called after each change (frames added, finished); returns the unsubscribe. */
  subscribe(f: () => void): () => void {
    this.listeners.add(f);
    return () => this.listeners.delete(f);
  }

  private notify(): void {
    for (const f of [...this.listeners]) f();
  }
}
