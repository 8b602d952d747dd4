/**
 * The strict gait report and the gaitWalk term on hand-made traces: walking counts; a hop, a
 * dive in the judging second, shuffling in place, sliding and stepping after a fall do not.
 */
import { describe, expect, it } from 'vitest';
import {
  CONTACT_L,
  CONTACT_R,
  formatGaitReport,
  GAIT_FRAME,
  gaitReport,
  GF,
  type GaitTrace,
} from '../src/core/fitness/gait-report.ts';
import { gaitWalk } from '../src/core/fitness/terms.ts';
import { STANDING_HEAD_Y } from '../src/core/body/model.ts';

const HZ = 60,
  EVERY = 2,
  FPS = HZ / EVERY;

interface Frame {
  head?: number;
  pelvisX: number;
  footL: number;
  footR: number;
  contacts: number;
}

/** A trace of `seconds` of episode plus the judging second, one frame per 1/30 s; x only (z = 0). */
function trace(seconds: number, at: (t: number) => Frame, judge = 1): GaitTrace {
  const episodeFrames = seconds * FPS + 1,
    n = (seconds + judge) * FPS + 1;
  const frames = new Float64Array(n * GAIT_FRAME),
    contacts = new Uint8Array(n);
  for (let f = 0; f < n; f++) {
    const x = at(f / FPS),
      o = f * GAIT_FRAME;
    frames[o + GF.headY] = x.head ?? STANDING_HEAD_Y;
    frames[o + GF.pelvisX] = x.pelvisX;
    frames[o + GF.footLX] = x.footL;
    frames[o + GF.footLZ] = -0.09;
    frames[o + GF.footRX] = x.footR;
    frames[o + GF.footRZ] = 0.09;
    contacts[f] = x.contacts;
  }
  return { stepHz: HZ, every: EVERY, episodeFrames, frames, contacts, dirX: 1, dirZ: 0 };
}

/**
 * Walking at 0.5 m/s with 0.5 s steps: each half second one foot swings 0.25 m past the other
 * (both feet down for the first 0.1 s of each step, then the swing foot in the air).
 */
function walker(t: number, speed = 0.5, stepSeconds = 0.5): Frame {
  const k = Math.floor(t / stepSeconds),
    phase = t - k * stepSeconds;
  const stride = speed * stepSeconds;
  // Foot positions after step k: the stepping foot (L on even k) lands stride/2 ahead of the pelvis.
  const planted = (foot: 0 | 1) => {
    const last = k % 2 === foot ? k : k - 1;
    return last < 0 ? 0 : (last + 1) * stride - stride / 2;
  };
  const swinging: 0 | 1 = (k + 1) % 2 === 0 ? 0 : 1;
  const l = planted(0),
    r = planted(1);
  const air = phase > 0.1;
  return {
    pelvisX: speed * t,
    footL: l,
    footR: r,
    contacts: air ? (swinging === 0 ? CONTACT_R : CONTACT_L) : CONTACT_L | CONTACT_R,
  };
}

describe('gait report', () => {
  it('counts alternating forward touchdowns of a walk, upright through the judging second', () => {
    const r = gaitReport(trace(10, (t) => walker(t)));
    expect(r.upright).toBe(true);
    expect(r.fallSeconds).toBeNull();
    expect(r.distance).toBeCloseTo(5, 9);
    // A touchdown every 0.5 s within the episode: at 0.5, 1.0, ..., 10.0 s.
    expect(r.steps).toBe(20);
    expect(r.flight).toBe(0);
    expect(r.seconds).toBeCloseTo(11, 9);
    expect(formatGaitReport(r)).toBe('5.00 m, 20 steps, upright through 11.0 s, flight 0.0 %');
    expect(
      gaitWalk({ initial: null as never, samples: [], gait: trace(10, (t) => walker(t)) }, { distance: 5, steps: 10 }),
    ).toBe(1);
  });

  it('a hop is not steps: both feet land together, staggered or not', () => {
    const hop =
      (stagger: number) =>
      (t: number): Frame => {
        const k = Math.floor(t / 0.5),
          air = t - k * 0.5 > 0.2;
        const x = 0.3 * k;
        return { pelvisX: x, footL: x + stagger, footR: x, contacts: air ? 0 : CONTACT_L | CONTACT_R };
      };
    for (const stagger of [0, 0.1]) {
      const r = gaitReport(trace(10, hop(stagger)));
      expect(r.steps).toBeLessThanOrEqual(1);
      expect(r.flight).toBeGreaterThan(0.5);
      expect(
        gaitWalk({ initial: null as never, samples: [], gait: trace(10, hop(stagger)) }, { distance: 5, steps: 10 }),
      ).toBeLessThan(0.2);
    }
  });

  it('a dive in the judging second is not upright, and its last half second earns nothing', () => {
    const dive = (t: number): Frame => {
      const w = walker(Math.min(t, 9.8));
      // From 9.8 s the ragdoll lunges forward and its head hits the ground at 10.3 s.
      if (t <= 9.8) return w;
      const u = Math.min(1, (t - 9.8) / 0.5);
      return { ...w, pelvisX: w.pelvisX + 1.5 * u, head: STANDING_HEAD_Y * (1 - 0.8 * u) };
    };
    const r = gaitReport(trace(10, dive));
    expect(r.upright).toBe(false);
    expect(r.fallSeconds).toBeGreaterThan(10);
    expect(r.distance).toBeGreaterThan(5);
    const walked = gaitWalk(
      { initial: null as never, samples: [], gait: trace(10, (t) => walker(t)) },
      { distance: 5, steps: 10 },
    );
    const dived = gaitWalk({ initial: null as never, samples: [], gait: trace(10, dive) }, { distance: 5, steps: 10 });
    expect(dived).toBeLessThan(walked);
  });

  it('shuffling in place is not distance and its touchdowns are not steps', () => {
    const shuffle = (t: number): Frame => {
      const w = walker(t);
      // Alternating touchdowns with the feet side by side, the pelvis rocking by 3 cm.
      const rock = 0.03 * (Math.floor(t / 0.5) % 2);
      return { ...w, pelvisX: rock, footL: 0.02, footR: 0 };
    };
    const r = gaitReport(trace(10, shuffle));
    expect(Math.abs(r.distance)).toBeLessThan(0.05);
    expect(r.steps).toBe(0);
    expect(r.upright).toBe(true);
    expect(
      gaitWalk({ initial: null as never, samples: [], gait: trace(10, shuffle) }, { distance: 5, steps: 10 }),
    ).toBe(0.1);
  });

  it('sliding forward without steps earns no distance credit', () => {
    const slide = (t: number): Frame => ({
      pelvisX: 0.5 * t,
      footL: 0.5 * t,
      footR: 0.5 * t,
      contacts: CONTACT_L | CONTACT_R,
    });
    const r = gaitReport(trace(10, slide));
    expect(r.distance).toBeCloseTo(5, 9);
    expect(r.steps).toBe(0);
    expect(gaitWalk({ initial: null as never, samples: [], gait: trace(10, slide) }, { distance: 5, steps: 10 })).toBe(
      0.1,
    );
  });

  it('steps after a fall do not count; touchdowns closer than 0.1 s count once', () => {
    const fallen = (t: number): Frame => ({ ...walker(t), head: t >= 2.05 ? 0.3 : STANDING_HEAD_Y });
    const r = gaitReport(trace(10, fallen));
    expect(r.fallSeconds).toBeCloseTo(62 / 30, 9);
    expect(r.steps).toBe(4); // 0.5, 1.0, 1.5, 2.0 s
    // Quick alternation (every 1/15 s) counts at most every 0.1 s.
    const fast = (t: number): Frame => {
      const k = Math.floor(t * 15);
      return {
        pelvisX: 0.1 * k,
        footL: k % 2 ? 0.1 * k : 0.1 * k - 0.1,
        footR: k % 2 ? 0.1 * k - 0.1 : 0.1 * k,
        contacts: k % 2 ? CONTACT_L : CONTACT_R,
      };
    };
    expect(gaitReport(trace(1, fast)).steps).toBeLessThanOrEqual(10);
  });

  it('an episode that ended early (no judging second) is not upright', () => {
    const r = gaitReport(trace(10, (t) => walker(t), 0));
    expect(r.upright).toBe(false);
    expect(r.steps).toBe(20);
  });
});
