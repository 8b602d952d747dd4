import { describe, expect, it } from 'vitest';
import {
  headHeight,
  reach,
  scoreTrace,
  thesisWalk,
  thesisWalkSample,
  walk,
  type Sample,
  type Trace,
} from '../src/core/fitness/terms.ts';
import { PART, PARTS, STANDING_HEAD_Y } from '../src/core/body/model.ts';
import { resolveTask } from '../src/core/task.ts';
import { GAIT_FRAME, GF, type GaitTrace } from '../src/core/fitness/gait-report.ts';

const at = (name: keyof typeof PART, dx = 0): [number, number, number] => {
  const c = PARTS[PART[name]].center;
  return [c[0] + dx, c[1], c[2]];
};

/** The standing pose, shifted dx along +x. */
function standing(step: number, dx = 0): Sample {
  return {
    step,
    pelvis: at('pelvis', dx),
    head: at('head', dx),
    footL: at('footL', dx),
    footR: at('footR', dx),
    contactL: true,
    contactR: true,
  };
}

/** Lying on the back: everything near the ground. */
function lying(step: number): Sample {
  return {
    step,
    pelvis: [0, 0.12, 0],
    head: [-0.75, 0.1, 0],
    footL: [0.9, 0.06, -0.09],
    footR: [0.9, 0.06, 0.09],
    contactL: true,
    contactR: true,
  };
}

function trace(samples: Sample[]): Trace {
  return { initial: standing(0), samples };
}

const steps = (n: number, f: (s: number) => Sample) => Array.from({ length: n }, (_, i) => f((i + 1) * 15));

describe('fitness terms', () => {
  const task = resolveTask({ preset: 'reach', target: { x: 4, z: 0 } });

  it('headHeight: standing scores 1, lying scores low', () => {
    expect(headHeight(trace(steps(40, (s) => standing(s))))).toBeCloseTo(1, 10);
    expect(headHeight(trace(steps(40, lying)))).toBeLessThan(0.1);
    // Half the time standing, half lying: the mean of the two.
    const half = steps(40, (s) => (s <= 300 ? standing(s) : lying(s)));
    expect(headHeight(trace(half))).toBeCloseTo((1 + 0.1 / STANDING_HEAD_Y) / 2, 10);
  });

  it('reach: 0 where it started, 1 on the target, clamped when moving away', () => {
    expect(reach(trace([standing(600)]), task, 'end')).toBe(0);
    expect(reach(trace([standing(600, 4)]), task, 'end')).toBe(1);
    expect(reach(trace([standing(600, 1)]), task, 'end')).toBeCloseTo(0.25, 12);
    expect(reach(trace([standing(600, -3)]), task, 'end')).toBe(0);
    expect(reach(trace([standing(600, 9)]), task, 'end')).toBe(0); // overshoot by 5 m: farther than the start
  });

  describe('reach with upright: arrive, then stay there, on your feet', () => {
    const HZ = 60,
      EVERY = 2,
      FPS = HZ / EVERY;
    /** A 10 s episode and its judging second, one gait frame per 1/30 s: pelvis x and head height at time t. */
    const gait = (at: (t: number) => { x: number; head?: number }, seconds = 10): GaitTrace => {
      const n = (seconds + 1) * FPS + 1,
        frames = new Float64Array(n * GAIT_FRAME);
      for (let f = 0; f < n; f++) {
        const p = at(f / FPS);
        frames[f * GAIT_FRAME + GF.headY] = p.head ?? STANDING_HEAD_Y;
        frames[f * GAIT_FRAME + GF.pelvisX] = p.x;
      }
      return {
        stepHz: HZ,
        every: EVERY,
        episodeFrames: seconds * FPS + 1,
        frames,
        contacts: new Uint8Array(n).fill(3),
        dirX: 1,
        dirZ: 0,
      };
    };
    const withGait = (endX: number, g: GaitTrace): Trace => ({
      initial: standing(0),
      samples: [standing(600, endX)],
      gait: g,
    });

    it('standing on the target through the judging second scores 1; without upright the thesis value', () => {
      const walkThenStand = (t: number) => ({ x: Math.min(4, t) });
      expect(reach(withGait(4, gait(walkThenStand)), task, 'end', true)).toBe(1);
      expect(reach(withGait(4, gait(walkThenStand)), task, 'end')).toBe(1);
    });

    it('walking on through the zone in the judging second scores where it got to', () => {
      // At the target at 10 s, 0.5 m past it one second later: 1 - 0.5 / 4.
      const t = withGait(
        4,
        gait((t) => ({ x: 0.4 * t + (t > 10 ? 0.1 * (t - 10) : 0) })),
      );
      expect(reach(t, task, 'end', true)).toBeCloseTo(1 - 0.5 / 4, 12);
      expect(reach(t, task, 'end', false)).toBe(1);
    });

    it('a fall scales the score by the share of the 11 s before it: a dive into the zone earns little', () => {
      const dive = withGait(
        4,
        gait((t) => ({ x: Math.min(4, t), head: t >= 5 ? 0.3 : undefined })),
      );
      expect(reach(dive, task, 'end', true)).toBeCloseTo(150 / 330, 12);
      // No gait trace to judge by (a trace rebuilt without one): nothing is credited.
      expect(reach({ initial: standing(0), samples: [standing(600, 4)] }, task, 'end', true)).toBe(0);
    });
  });

  it('reach mean: the mean over samples every 0.5 s', () => {
    // Samples every 0.25 s; only every other one (steps multiple of 30) counts.
    const s = [standing(15, 4), standing(30, 1), standing(45, 4), standing(60, 2)];
    expect(reach(trace(s), task, 'mean')).toBeCloseTo((0.25 + 0.5) / 2, 12);
  });

  it('thesisWalk: standing scores 1, feet above the head score 0, airborne loses the head part', () => {
    expect(thesisWalkSample(standing(15))).toBeCloseTo(1, 10);
    const flipped: Sample = { ...standing(15), head: [0, 0.3, 0], footL: [0, 1.2, -0.09], footR: [0, 1.2, 0.09] };
    expect(thesisWalkSample(flipped)).toBe(0);
    const footOverHead: Sample = { ...standing(15), footL: [0, 1.8, -0.09] };
    expect(thesisWalkSample(footOverHead)).toBe(0);
    // A foot lifted 0.5 m: the "feet near the ground" part drops, the rest stays.
    const lift = (0.5 - PARTS[PART.footL].center[1]) / 2;
    const footUp: Sample = { ...standing(15), footL: [0.07, 0.5, -0.09] };
    expect(thesisWalkSample(footUp)).toBeCloseTo((1 - lift / 0.4 + 1 + 1) / 3, 10);
    const airborne: Sample = { ...standing(15), contactL: false, contactR: false };
    expect(thesisWalkSample(airborne)).toBeCloseTo(2 / 3, 10);
    expect(thesisWalk(trace(steps(40, lying)))).toBeLessThan(0.5);
    expect(thesisWalk(trace(steps(40, (s) => standing(s))))).toBeCloseTo(1, 10);
  });

  it('walk: upright progress counts, falling forward does not, going back subtracts', () => {
    const walkTask = resolveTask({ preset: 'walk', target: { x: 6, z: 0, radius: 0.5 } }); // target 6 m ahead
    // Upright all the way to 3 m: half the distance.
    expect(walk(trace(steps(40, (s) => standing(s, (3 * s) / 600))), walkTask)).toBeCloseTo(0.5, 10);
    // Lying, slid 3 m forward: the head is down, no credit.
    const slid = steps(40, (s) => {
      const l = lying(s);
      return { ...l, pelvis: [(3 * s) / 600, 0.12, 0] };
    });
    expect(walk(trace(slid), walkTask)).toBe(0);
    // 2 m forward then 2 m back, upright: nothing gained.
    const rock = steps(40, (s) => standing(s, s <= 300 ? (2 * s) / 300 : 2 - (2 * (s - 300)) / 300));
    expect(walk(trace(rock), walkTask)).toBeCloseTo(0, 10);
  });

  it('with endOnFall the mean terms count the samples an early-ended episode missed as 0', () => {
    const task = resolveTask({ preset: 'stand', endOnFall: true });
    // Upright for the first 2.5 s of a 10 s episode (10 of 40 samples), then the episode ended.
    const t = trace(steps(10, (s) => standing(s)));
    expect(scoreTrace(t, task).terms.headHeight).toBeCloseTo(0.25, 12);
    expect(scoreTrace(t, { ...task, endOnFall: false }).terms.headHeight).toBeCloseTo(1, 12);
  });

  it('a task combines its terms as a weighted mean', () => {
    const mixed = resolveTask({
      endOnFall: false,
      fitness: {
        terms: [
          { term: 'reach', weight: 3 },
          { term: 'headHeight', weight: 1 },
        ],
      },
    });
    const t = trace([standing(600, 1)]);
    const r = scoreTrace(t, mixed);
    expect(r.terms.reach).toBeCloseTo(0.25, 12);
    expect(r.terms.headHeight).toBeCloseTo(1, 10);
    expect(r.fitness).toBeCloseTo((3 * 0.25 + 1) / 4, 12);
  });
});
