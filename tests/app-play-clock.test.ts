// Play mode's real-time clock (src/app/model/play-clock.ts), on a clock the test moves: the steps
// asked follow wall time, a backlog beyond MAX_BACKLOG_STEPS is dropped (never fast-forwarded),
// the rates are measured once a second, and the slow-machine notice waits SLOW_NOTICE_MS.
import { describe, expect, it } from 'vitest';
import { MAX_BACKLOG_STEPS, PATH_EVERY_STEPS, PlayClock, SLOW_NOTICE_MS } from '../src/app/model/play-clock.ts';

describe('PlayClock', () => {
  it('asks for the steps wall time has gone through, each step once', () => {
    const c = new PlayClock(60);
    c.start(1000);
    expect(c.due(1000)).toBe(0);
    expect(c.due(1100)).toBe(6);
    expect(c.due(1100)).toBe(0);
    expect(c.due(1250)).toBe(9);
    // 1.5 s in: 90 steps asked in all.
    expect(c.due(2500)).toBe(MAX_BACKLOG_STEPS);
  });

  it('drops a backlog beyond MAX_BACKLOG_STEPS: the walker slows, it never jumps', () => {
    const c = new PlayClock(60);
    c.start(0);
    // 10 s without an answer: one call of MAX_BACKLOG_STEPS, not 600 steps.
    expect(c.due(10_000)).toBe(MAX_BACKLOG_STEPS);
    // Then real time again from there: 0.1 s later, 6 steps (5 as the dropped seconds round).
    expect([5, 6]).toContain(c.due(10_100));
  });

  it('marks a path point on the first answer and every PATH_EVERY_STEPS steps', () => {
    const c = new PlayClock(60);
    c.start(0);
    const points = [1, 3, 5, 6, 7, 11, 12, 30].map((s) => c.answered(s));
    expect(points).toEqual([true, false, false, true, false, false, true, true]);
    expect(PATH_EVERY_STEPS).toBe(6);
  });

  it('measures frames and real time once a second, and says the machine lags only after SLOW_NOTICE_MS', () => {
    const c = new PlayClock(60);
    c.start(0);
    // 10 frames and 30 steps in the first second: 10 fps, half real time.
    for (let i = 1; i < 10; i++) expect(c.frame(i * 100, true, true)).toBe(false);
    c.answered(30);
    expect(c.frame(1000, true, true)).toBe(true);
    expect(c.fps).toBe(10);
    expect(c.realTime).toBe(0.5);
    expect(c.slowText(1000 + SLOW_NOTICE_MS, true)).toBeNull();
    // Still lagging a second later, and past the notice's wait: both shortfalls named.
    for (let i = 1; i < 10; i++) c.frame(1000 + i * 100, true, true);
    c.answered(60);
    c.frame(2000, true, true);
    const text = c.slowText(1001 + SLOW_NOTICE_MS, true);
    expect(text).toContain('it draws 10 frames a second');
    expect(text).toContain('the walker runs at 50 % of real time');
    // Without a 3D view the frame rate is no shortfall.
    expect(c.slowText(1001 + SLOW_NOTICE_MS, false)).not.toContain('frames a second');
  });

  it('a session not yet answering is no lag; a restart measures afresh', () => {
    const c = new PlayClock(60);
    c.start(0);
    for (let i = 1; i <= 10; i++) c.frame(i * 100, false, true);
    expect(c.slowText(5000, true)).toBeNull();
    c.start(5000);
    expect(c.due(5000)).toBe(0);
    expect(c.due(5500)).toBe(30);
  });
});
