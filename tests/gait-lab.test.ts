/**
 * The gait lab (src/core/gait) on recordings made by hand, whose figures are known: a walk of
 * 1 s strides at 1.2 m/s with the left foot down for the first 60 % of its cycle, joint angles
 * set to known curves; and the PD law's work on one joint turning at a known rate.
 */
import { describe, expect, it } from 'vitest';
import { FRAME_FLOATS, POSE_STRIDE } from '../src/core/body/pose.ts';
import { JOINTS, PART, PART_COUNT, PARTS } from '../src/core/body/model.ts';
import { LAB_FRAME_FLOATS, LAB_POSE_STRIDE } from '../src/core/gait/angles.ts';
import { gaitLab, positiveWork, rmsBetween, correlation } from '../src/core/gait/lab.ts';
import { CYCLE_POINTS, GaitLabSchema } from '../src/core/gait/lab-schema.ts';
import { NORM_CURVES, NORMS, normAt } from '../src/core/gait/norms.ts';
import { effortScore, humanGaitScore, labOfTrace, within } from '../src/core/gait/natural.ts';
import { termValue, TermSchema } from '../src/core/fitness/terms.ts';
import type { GaitTrace } from '../src/core/fitness/gait-report.ts';

const HZ = 50; // 50 frames per 1 s stride: the cycle's 51 points fall on frames exactly.
const SPEED = 1.2;
const FOOT_Y = PARTS[PART.footL].center[1];

/** Quaternion of a rotation by `deg` degrees about +z (the model's lateral axis). */
function aboutZ(deg: number): [number, number, number, number] {
  const h = (deg * Math.PI) / 360;
  return [0, 0, Math.sin(h), Math.cos(h)];
}

interface Angles {
  hip(phase: number): number;
  knee(phase: number): number;
}

/**
 * `seconds` of walking at HZ frames a second: phase 0 of the left foot at t = 0, 1, 2 s, the
 * right half a cycle later; each foot down for [0, 0.6) of its cycle, its sole 5 cm up in swing.
 */
function walk(seconds: number, angles: Angles): Float32Array {
  const n = seconds * HZ + 1;
  const a = new Float32Array(n * FRAME_FLOATS);
  const put = (f: number, part: number, p: [number, number, number], q: [number, number, number, number]) => {
    const o = f * FRAME_FLOATS + part * POSE_STRIDE;
    a.set([...p, ...q], o);
  };
  for (let f = 0; f < n; f++) {
    const t = f / HZ;
    for (let i = 0; i < PART_COUNT; i++) {
      const c = PARTS[i].center;
      put(f, i, [c[0] + SPEED * t, c[1], c[2]], [0, 0, 0, 1]);
    }
    for (const [thigh, shin, foot, shift] of [
      [PART.thighL, PART.shinL, PART.footL, 0],
      [PART.thighR, PART.shinR, PART.footR, 0.5],
    ] as const) {
      // From whole frames, so that a phase boundary never rounds to the frame before it.
      const phase = ((((f - shift * HZ) % HZ) + HZ) % HZ) / HZ;
      const hip = angles.hip(phase),
        knee = angles.knee(phase);
      const tq = aboutZ(hip),
        sq = aboutZ(hip - knee);
      const tc = PARTS[thigh].center,
        sc = PARTS[shin].center;
      put(f, thigh, [tc[0] + SPEED * t, tc[1], tc[2]], tq);
      put(f, shin, [sc[0] + SPEED * t, sc[1], sc[2]], sq);
      // The foot: planted where it struck (0.3 m ahead of the pelvis then) through stance, lifted in swing.
      const struck = t - phase;
      const down = phase < 0.6;
      const x = down ? SPEED * struck + 0.3 : SPEED * (struck + 1) + 0.3 - (1 - phase) * SPEED;
      put(f, foot, [x, FOOT_Y + (down ? 0 : 0.05), PARTS[foot].center[2]], [0, 0, 0, 1]);
    }
  }
  return a;
}

const NORMAL: Angles = {
  hip: (p) => normAt(NORMS.hip, p * 100),
  knee: (p) => normAt(NORMS.knee, p * 100),
};

describe('gait lab', () => {
  it('reads a pose frame as core/body/pose.ts lays it out', () => {
    expect(LAB_FRAME_FLOATS).toBe(FRAME_FLOATS);
    expect(LAB_POSE_STRIDE).toBe(POSE_STRIDE);
  });

  it('a two-foot trace of 1 s strides: 120 steps/min, 0.6 m steps, 60 % stance, 20 % double support', () => {
    const lab = gaitLab({ stepHz: HZ, every: 1, poses: walk(6, NORMAL), dirX: 1, dirZ: 0 });
    expect(GaitLabSchema.parse(lab)).toEqual(lab);
    // Left heel strikes at 1..6 s, right at 0.5..5.5 s: 10 cycles; steady (from 2 s on): 7, 2 to 6 s.
    expect(lab.cycles).toBe(10);
    expect(lab.steadyCycles).toBe(7);
    expect(lab.window).toEqual({ from: 2, to: 6, fell: false });
    expect(lab.cadence).toBeCloseTo(120, 9);
    expect(lab.strideSeconds).toBeCloseTo(1, 9);
    expect(lab.speed).toBeCloseTo(SPEED, 4);
    expect(lab.stepLength).toBeCloseTo(0.6, 4);
    expect(lab.stepLengthOverLeg).toBeCloseTo(0.6 / 0.93, 4);
    expect(lab.stanceShare).toBeCloseTo(0.6, 9);
    expect(lab.doubleSupportShare).toBeCloseTo(0.2, 9);
    expect(lab.footClearance).toBeCloseTo(0.05, 4);
    expect(lab.events.filter((e) => e.kind === 'heelStrike').map((e) => `${e.foot} ${e.seconds}`)).toEqual([
      'right 0.5',
      'left 1',
      'right 1.5',
      'left 2',
      'right 2.5',
      'left 3',
      'right 3.5',
      'left 4',
      'right 4.5',
      'left 5',
      'right 5.5',
      'left 6',
    ]);
    expect(lab.effort.costOfTransport).toBeNull();
  });

  it('a hip of the human mean plus a 5 degree sinusoid is 5 sqrt(25/51) degrees RMS from it; the human knee is 0', () => {
    const lab = gaitLab({
      stepHz: HZ,
      every: 1,
      poses: walk(6, { ...NORMAL, hip: (p) => normAt(NORMS.hip, p * 100) + 5 * Math.sin(2 * Math.PI * p) }),
      dirX: 1,
      dirZ: 0,
    });
    const hip = lab.curves.find((c) => c.name === 'hip')!,
      knee = lab.curves.find((c) => c.name === 'knee')!;
    // sum over i = 0..50 of sin^2(2 pi i / 50) is 25.
    expect(hip.rmsFromNorm!).toBeCloseTo(5 * Math.sqrt(25 / 51), 3);
    expect(knee.rmsFromNorm!).toBeCloseTo(0, 3);
    expect(knee.withinBand).toBe(1);
    // Every steady cycle is the same: no spread.
    expect(Math.max(...hip.sd)).toBeLessThan(1e-3);
    expect(lab.swingKneePeak).toBeCloseTo(Math.max(...NORM_CURVES.knee), 3);
  });

  it('RMS and correlation of known curves', () => {
    const s = Array.from({ length: CYCLE_POINTS }, (_, i) => Math.sin((2 * Math.PI * i) / (CYCLE_POINTS - 1)));
    expect(rmsBetween(s, s)).toBe(0);
    expect(
      rmsBetween(
        s,
        s.map((x) => x + 2),
      ),
    ).toBe(2);
    expect(
      correlation(
        s,
        s.map((x) => -3 * x),
      ),
    ).toBeCloseTo(-1, 12);
    expect(correlation(s, new Array(CYCLE_POINTS).fill(1))).toBeNull();
  });

  it('the PD law: a hip turning at 1 rad/s 0.2 rad behind its target does 10 W of positive work', () => {
    const n = 101;
    const a = new Float32Array(n * FRAME_FLOATS);
    for (let f = 0; f < n; f++) for (let i = 0; i < PART_COUNT; i++) a[f * FRAME_FLOATS + i * POSE_STRIDE + 6] = 1; // identity rotations
    const targets = new Float32Array(n * PART_COUNT * 3);
    for (let f = 0; f < n; f++) {
      const th = f / HZ; // rad, 1 rad/s
      const o = f * FRAME_FLOATS + PART.thighL * POSE_STRIDE;
      a[o + 5] = Math.sin(th / 2);
      a[o + 6] = Math.cos(th / 2);
      targets[f * PART_COUNT * 3 + PART.thighL * 3 + 2] = th + 0.2;
    }
    const gains = new Float64Array(JOINTS.length * 2);
    const hip = JOINTS.findIndex((j) => j.child === PART.thighL);
    gains[hip * 2] = 100;
    gains[hip * 2 + 1] = 10;
    const limits = new Float32Array(PART_COUNT).fill(1000);
    const input = { stepHz: HZ, every: 1, poses: a, dirX: 1, dirZ: 0 };
    // tau = 100 * 0.2 - 10 * 1 = 10 N m at 1 rad/s for 2 s.
    expect(positiveWork(input, { targets, gains, limits }, 0, 100)).toBeCloseTo(20, 3);
    // Limited to 4 N m: 4 W.
    expect(positiveWork(input, { targets, gains, limits: limits.fill(4) }, 0, 100)).toBeCloseTo(8, 3);
    // Behind a target that pulls the other way, the motor brakes: no positive work.
    const back = targets.map((x) => (x === 0 ? 0 : x - 0.4));
    expect(positiveWork(input, { targets: back, gains, limits: limits.fill(1000) }, 0, 100)).toBe(0);
  });

  it('a walk that ends in a fall is analysed up to it', () => {
    const poses = walk(6, NORMAL);
    // The head drops below 60 % of standing from 4.2 s on.
    for (let f = 4.2 * HZ; f < poses.length / FRAME_FLOATS; f++)
      poses[f * FRAME_FLOATS + PART.head * POSE_STRIDE + 1] = 0.5;
    const lab = gaitLab({ stepHz: HZ, every: 1, poses, dirX: 1, dirZ: 0 });
    expect(lab.window.fell).toBe(true);
    expect(lab.window.to).toBeLessThanOrEqual(4.2);
    expect(lab.events.every((e) => e.seconds < 4.2)).toBe(true);
  });

  it('the humanGait term: the mean of nine shares, each 1 in the human range', () => {
    expect([0.3, 0.6, 0.7, 0.8, 0.95, 1.1, 1.2].map((x) => within(x, 0.3, 0.6, 0.8, 1.1))).toEqual([
      0, 1, 1, 1, 0.5000000000000003, 0, 0,
    ]);
    const poses = walk(6, NORMAL);
    // A gait trace holding only what the term reads: its rate, direction and lab frames.
    const g = {
      stepHz: HZ,
      every: 1,
      dirX: 1,
      dirZ: 0,
      lab: { poses, targets: null, gains: null, limits: null },
    } as unknown as GaitTrace;
    const lab = labOfTrace(g)!;
    expect(labOfTrace(g)).toBe(lab); // computed once per trace
    // Hip and knee human, ankle not (the foot stays level), trunk upright, 1.2 m/s, 120/min, 0.6 m,
    // 20 % double support: 8 shares but the ankle's and the arms' (no swing).
    const ankle = lab.curves.find((c) => c.name === 'ankle')!.rmsFromNorm!;
    const value = termValue(
      TermSchema.parse({ term: 'humanGait', weight: 1 }),
      { initial: null!, samples: [], gait: g },
      null!,
    );
    expect(value).toBeCloseTo((7 + within(ankle, -1, 0, 5, 25)) / 9, 3);
    expect(humanGaitScore(null)).toBe(0);
    // No motor targets: no effort figures, so the effort term gives nothing.
    expect(effortScore(lab, 2)).toBe(0);
    expect(effortScore({ ...lab, effort: { ...lab.effort, costOfTransport: 0.5 } }, 2)).toBe(0.75);
    expect(effortScore({ ...lab, effort: { ...lab.effort, costOfTransport: 3 } }, 2)).toBe(0);
  });
});
