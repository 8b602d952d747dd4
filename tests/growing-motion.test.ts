/**
 * A recording played while it arrives (model/growing-motion.ts, Playback.bound): frames in order,
 * gaps and repeats ignored, the clock waiting at the last frame in, and the whole recording taking
 * over at the end without moving the clock back.
 */
import { describe, expect, it } from 'vitest';
import { FRAME_FLOATS } from '../src/core/body/pose.ts';
import { GrowingMotion } from '../src/app/model/growing-motion.ts';
import { Playback } from '../src/app/model/playback.ts';

/** `n` frames whose every float is its frame's index. */
function frames(from: number, n: number): Float32Array {
  const out = new Float32Array(n * FRAME_FLOATS);
  for (let k = 0; k < n; k++) out.fill(from + k, k * FRAME_FLOATS, (k + 1) * FRAME_FLOATS);
  return out;
}

describe('GrowingMotion', () => {
  it('takes frames in order, ignores a gap and a repeat, grows past its expected length', () => {
    const m = new GrowingMotion(9);
    let changes = 0;
    m.subscribe(() => changes++);
    m.add(0, frames(0, 3));
    expect(m.frames).toBe(3);
    m.add(5, frames(5, 2)); // a gap: frames 3-4 missing
    expect(m.frames).toBe(3);
    m.add(0, frames(0, 2)); // a retried episode starting again: nothing new
    expect(m.frames).toBe(3);
    m.add(3, frames(3, 9));
    expect(m.frames).toBe(12);
    expect(m.lastFrame).toBe(11);
    expect(m.poses[11 * FRAME_FLOATS]).toBe(11);
    expect(m.poses[2 * FRAME_FLOATS + 5]).toBe(2);
    expect(changes).toBe(2);
  });

  it('is replaced by the whole recording when done, and takes no frames after', () => {
    const m = new GrowingMotion(20);
    m.add(0, frames(0, 4));
    const whole = frames(0, 8);
    m.finish(whole, 7);
    expect(m.done).toBe(true);
    expect(m.poses).toBe(whole);
    expect(m.frames).toBe(8);
    expect(m.lastFrame).toBe(7);
    m.add(8, frames(8, 2));
    expect(m.frames).toBe(8);
  });
});

describe('Playback.bound', () => {
  it('the clock waits at the last frame in, goes on as frames come, and ends where the recording does', () => {
    const pb = new Playback();
    const m = new GrowingMotion(59);
    pb.reset(1, 60, 59);
    pb.setTrack(0, m.poses, 0);
    pb.bound = -1;
    const at = { a: 0, b: 0, alpha: 0 };
    pb.advance(0.2);
    expect(pb.frame).toBe(0);
    expect(pb.sample(0, at)).toBe(false);
    m.add(0, frames(0, 5));
    pb.setTrack(0, m.poses, m.frames);
    pb.bound = m.frames - 1;
    pb.advance(0.5); // 30 steps of clock, 4 frames in
    expect(pb.frame).toBe(4);
    expect(pb.sample(0, at)).toBe(true);
    expect(at.a).toBe(4);
    expect(pb.finished).toBe(false);
    m.add(5, frames(5, 15));
    pb.setTrack(0, m.poses, m.frames);
    pb.bound = m.frames - 1;
    pb.advance(0.1);
    expect(pb.frame).toBe(10);
    // The episode ended at frame 14 (a fall): the clock ends there.
    m.finish(frames(0, 15), 14);
    pb.setTrack(0, m.poses, m.frames);
    pb.end(m.lastFrame);
    expect(pb.lastFrame).toBe(14);
    expect(pb.frame).toBe(10);
    pb.advance(1);
    expect(pb.frame).toBe(14);
    expect(pb.finished).toBe(true);
  });

  it('a new generation lifts the bound', () => {
    const pb = new Playback();
    pb.reset(1, 60, 59);
    pb.bound = 3;
    pb.reset(1, 60, 59);
    pb.setTrack(0, frames(0, 60));
    pb.advance(0.5);
    expect(pb.frame).toBe(30);
  });
});
