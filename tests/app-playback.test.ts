import { describe, expect, it } from 'vitest';
import { Playback } from '../src/app/model/playback.ts';
import { FRAME_FLOATS } from '../src/core/body/pose.ts';
import { GenerationTimer, RateMeter, formatDuration } from '../src/app/model/rate.ts';

/** A recording of `frames` frames whose first float counts the frame. */
function track(frames: number): Float32Array {
  const a = new Float32Array(frames * FRAME_FLOATS);
  for (let f = 0; f < frames; f++) a[f * FRAME_FLOATS] = f;
  return a;
}

describe('Playback clock', () => {
  it('steps a fixed 1/stepHz accumulator at real time x speed, with the blend towards the next frame', () => {
    const pb = new Playback();
    pb.reset(1, 60, 60); // 1 s episode, 61 frames
    pb.speed = 2;
    pb.setTrack(0, track(61));
    const s = { a: 0, b: 0, alpha: 0 };
    pb.advance(0.0125); // 0.025 s of episode = 1.5 steps
    expect(pb.frame).toBe(1);
    pb.sample(0, s);
    expect(s.a).toBe(1);
    expect(s.b).toBe(2);
    expect(s.alpha).toBeCloseTo(0.5, 9);
    expect(pb.time).toBeCloseTo(0.025, 9);
  });

  it('waits at the spawn pose until every track is in, or maxWait after the first', () => {
    const pb = new Playback();
    pb.reset(3, 60, 60);
    pb.maxWait = 0.5;
    pb.advance(0.05);
    expect(pb.running).toBe(false);
    pb.setTrack(0, track(61));
    pb.advance(0.05);
    expect(pb.running).toBe(false);
    expect(pb.frame).toBe(0);
    pb.setTrack(2, track(61));
    pb.setTrack(1, track(61));
    expect(pb.running).toBe(true);

    const late = new Playback();
    late.reset(2, 60, 60);
    late.maxWait = 0.2;
    late.setTrack(0, track(61));
    for (let i = 0; i < 5; i++) late.advance(0.05);
    expect(late.running).toBe(true);
    expect(late.frame).toBeGreaterThan(0);
    // The late track joins at the clock's time, not at its own start.
    late.setTrack(1, track(61));
    const s = { a: 0, b: 0, alpha: 0 };
    late.sample(1, s);
    expect(s.a).toBe(late.frame);
  });

  it('finishes only when every track has arrived and the clock passed the episode; resolves waiters', async () => {
    const pb = new Playback();
    pb.reset(2, 60, 30); // 0.5 s
    pb.speed = 8;
    let done = false;
    const w = pb.whenFinished().then(() => {
      done = true;
    });
    pb.setTrack(0, track(31));
    pb.maxWait = 0;
    for (let i = 0; i < 20; i++) pb.advance(0.05);
    expect(pb.frame).toBe(30);
    expect(pb.finished).toBe(false); // slot 1 still missing
    pb.setTrack(1, track(31));
    expect(pb.finished).toBe(true);
    await w;
    expect(done).toBe(true);
  });

  it('a dropped slot is not waited for; a track that ended early holds its last frame', () => {
    const pb = new Playback();
    pb.reset(2, 60, 60);
    pb.setTrack(0, track(20)); // fell out of the arena after 19 steps
    pb.drop(1);
    expect(pb.running).toBe(true);
    for (let i = 0; i < 30; i++) pb.advance(0.05);
    const s = { a: 0, b: 0, alpha: 0 };
    pb.sample(0, s);
    expect([s.a, s.b, s.alpha]).toEqual([19, 19, 0]);
    expect(pb.sample(1, s)).toBe(false);
    expect(pb.finished).toBe(true);
  });

  it('loops for the Max view and never finishes; pause freezes the clock; skip and release end a wait', async () => {
    const pb = new Playback();
    pb.reset(1, 60, 6, true);
    pb.setTrack(0, track(7));
    for (let i = 0; i < 10; i++) pb.advance(1 / 60);
    expect(pb.frame).toBe(10 % 7);
    expect(pb.finished).toBe(false);
    pb.paused = true;
    const f = pb.frame;
    pb.advance(0.05);
    expect(pb.frame).toBe(f);

    const paced = new Playback();
    paced.reset(1, 60, 600);
    paced.setTrack(0, track(601));
    const w = paced.whenFinished();
    paced.skip();
    await w;
    const stuck = new Playback();
    stuck.reset(2, 60, 60);
    const w2 = stuck.whenFinished();
    stuck.release();
    await w2;
  });

  it('clamps a long stall (hidden tab) to one small step instead of jumping through the episode', () => {
    const pb = new Playback();
    pb.reset(1, 60, 600);
    pb.setTrack(0, track(601));
    pb.advance(30);
    expect(pb.frame).toBe(30);
  });
});

describe('progress figures', () => {
  it('evaluations per second count only the time the workers were busy', () => {
    const r = new RateMeter();
    r.startGeneration(0);
    for (let i = 1; i <= 10; i++) r.tick(i * 100); // 10 in 1 s
    expect(r.rate()).toBeCloseTo(10, 9);
    // A long paced playback before the next generation does not dilute the rate.
    r.startGeneration(10_000);
    for (let i = 1; i <= 5; i++) r.tick(10_000 + i * 100);
    expect(r.rate()).toBeCloseTo(10, 9);
  });

  it('ETA is the mean generation time times what is left', () => {
    const t = new GenerationTimer();
    expect(Number.isNaN(t.eta(3))).toBe(true);
    t.start(0);
    t.end(2000);
    t.end(6000);
    expect(t.eta(5)).toBe(15000);
    expect(formatDuration(15000)).toBe('15 s');
    expect(formatDuration(1_169_000)).toBe('19 min 29 s');
    expect(formatDuration(3_725_000)).toBe('1 h 02 min');
    expect(formatDuration(NaN)).toBe('—');
  });
});
