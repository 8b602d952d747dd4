/**
 * The judge's pure parts (src/core/judge): the push sweep's directions, its phases read off an
 * episode's touchdowns, the bisection of a cell, the stands' anchors and figures, the verdict and
 * the report schema. Synthetic gait traces stand in for episodes here; tests/judge-cli.test.ts
 * runs real ones.
 */
import { describe, expect, it } from 'vitest';
import { CONTACT_L, CONTACT_R, GAIT_FRAME, GF, type GaitTrace } from '../src/core/fitness/gait-report.ts';
import { STANDING_HEAD_Y } from '../src/core/body/model.ts';
import {
  bisectLargest,
  bisectionEpisodes,
  sweepDirections,
  sweepPhases,
  sweepPush,
  sweepSummary,
  touchdowns,
} from '../src/core/judge/push-sweep.ts';
import { judgeHeld, judgePushedStand, standAnchor, standingMoment, STAND_RADIUS } from '../src/core/judge/stands.ts';
import { verdictProblems, formatPushSweep } from '../src/core/judge/format.ts';
import {
  JudgeReportSchema,
  JUDGE_FORMAT,
  JUDGE_VERSION,
  type JudgePushSweep,
  type JudgeReport,
} from '../src/core/judge/report.ts';
import { resolveTask } from '../src/core/task.ts';

const HZ = 60,
  EVERY = 2,
  FPS = HZ / EVERY;

/** A trace of `contacts` (one entry per frame), head up unless `fallAt` (frame), pelvis at `pelvis(f)`. */
function trace(
  contacts: number[],
  opts: { fallAt?: number; pelvis?: (f: number) => [number, number]; episodeFrames?: number } = {},
): GaitTrace {
  const n = contacts.length;
  const frames = new Float64Array(n * GAIT_FRAME);
  for (let f = 0; f < n; f++) {
    const o = f * GAIT_FRAME;
    frames[o + GF.headY] = opts.fallAt !== undefined && f >= opts.fallAt ? 0.3 : STANDING_HEAD_Y;
    const [x, z] = opts.pelvis?.(f) ?? [0, 0];
    frames[o + GF.pelvisX] = x;
    frames[o + GF.pelvisZ] = z;
  }
  return {
    stepHz: HZ,
    every: EVERY,
    episodeFrames: opts.episodeFrames ?? n - FPS,
    frames,
    contacts: Uint8Array.from(contacts),
    dirX: 1,
    dirZ: 0,
  };
}

/** Walking: left lands at frame 10 + 30k, right at 25 + 30k (a 1 s cycle), each foot down for 20 frames. */
function walking(seconds: number): number[] {
  const out: number[] = [];
  for (let f = 0; f < seconds * FPS; f++) {
    const l = (f - 10 + 300) % 30 < 20 ? CONTACT_L : 0;
    const r = (f - 25 + 300) % 30 < 20 ? CONTACT_R : 0;
    out.push(l | r);
  }
  return out;
}

describe('push sweep directions', () => {
  it('eight exact unit vectors, counter-clockwise from the walking direction, 90 degrees to its left', () => {
    const d = sweepDirections(8, 1, 0);
    expect(d.map((x) => x.degrees)).toEqual([0, 45, 90, 135, 180, 225, 270, 315]);
    expect([d[0].x, d[0].z]).toEqual([1, 0]);
    // Walking along +x with y up, the left is -z.
    expect([d[2].x + 0, d[2].z]).toEqual([0, -1]);
    expect([d[4].x, d[4].z + 0]).toEqual([-1, 0]);
    for (const x of d) expect(Math.abs(x.x * x.x + x.z * x.z - 1)).toBeLessThan(1e-15);
  });
  it('follow the walking direction, and take 1, 2, 4 or 8 only', () => {
    const d = sweepDirections(2, 0, 1);
    expect(d.map((x) => [x.degrees, x.x, x.z])).toEqual([
      [0, 0, 1],
      [180, 0, -1],
    ]);
    expect(() => sweepDirections(3, 1, 0)).toThrow('directions: 3');
  });
  it("a cell's push: the direction times the force, horizontal, on the pelvis", () => {
    expect(sweepPush({ x: 0, z: -1 }, 4.5, 300, 0.2)).toEqual({
      at: 4.5,
      part: 'pelvis',
      force: { x: 0, y: 0, z: -300 },
      seconds: 0.2,
    });
  });
});

describe('push sweep phases', () => {
  it('touchdowns alternate feet, in frame order, up to a fall', () => {
    const td = touchdowns(trace(walking(3)));
    expect(td.slice(0, 4)).toEqual([
      { frame: 10, foot: CONTACT_L },
      { frame: 25, foot: CONTACT_R },
      { frame: 40, foot: CONTACT_L },
      { frame: 55, foot: CONTACT_R },
    ]);
    expect(touchdowns(trace(walking(3), { fallAt: 41 })).map((t) => t.frame)).toEqual([10, 25, 40]);
  });
  it('the first full cycle from a left touchdown after the settling time, split evenly', () => {
    const p = sweepPhases(trace(walking(8)), 4, 2);
    // Left lands at 70 frames (2.333 s), again 30 frames later.
    expect(p.cycleSeconds).toBeCloseTo(1, 12);
    expect(p.phases.map((x) => x.fraction)).toEqual([0, 0.25, 0.5, 0.75]);
    expect(p.phases[0].at).toBeCloseTo(70 / FPS, 12);
    expect(p.phases[3].at).toBeCloseTo(70 / FPS + 0.75, 12);
  });
  it('a standing candidate (no steps): one phase at the settling time', () => {
    const still = Array.from({ length: 8 * FPS }, () => CONTACT_L | CONTACT_R);
    expect(sweepPhases(trace(still), 4, 3)).toEqual({ cycleSeconds: null, phases: [{ fraction: null, at: 3 }] });
  });
});

describe('bisection', () => {
  const threshold = (t: number) => {
    const tried: number[] = [];
    return { tried, survives: async (n: number) => (tried.push(n), n <= t) };
  };
  it('finds the largest survived force within the tolerance, the fallen one above it', async () => {
    const s = threshold(237);
    const b = await bisectLargest(s.survives, 0, 600, 10);
    expect(b.newtons).toBeLessThanOrEqual(237);
    expect(b.fellAt! - b.newtons).toBeLessThanOrEqual(10);
    expect(b.fellAt!).toBeGreaterThan(237);
    expect(s.tried).toEqual([600, 300, 150, 225, 262.5, 243.75, 234.375]);
    expect(b.episodes).toBe(7);
    expect(bisectionEpisodes(0, 600, 10)).toBe(7);
  });
  it('the top of the bracket survived: one episode; nothing survived: 0 N', async () => {
    expect(await bisectLargest(threshold(1000).survives, 0, 600, 10)).toEqual({
      newtons: 600,
      fellAt: null,
      episodes: 1,
    });
    const none = await bisectLargest(threshold(-1).survives, 0, 600, 10);
    expect(none.newtons).toBe(0);
    expect(none.fellAt).toBe(9.375);
  });
  it('refuses a bracket or tolerance that cannot bisect', async () => {
    await expect(bisectLargest(async () => true, 10, 10, 1)).rejects.toThrow('push bracket 10..10 N');
    await expect(bisectLargest(async () => true, 0, 10, 0)).rejects.toThrow('push tolerance 0 N');
  });
  it('the summary: weakest cell, cells at 250 and 350 N, directions all at 350 N', () => {
    const cells = [400, 360, 240, 600].map((n, k) => ({ direction: k >> 1, phase: k & 1, newtons: n }));
    expect(sweepSummary(cells, 2)).toEqual({
      weakest: { direction: 1, phase: 0, newtons: 240 },
      cellsAt250: 3,
      cellsAt350: 3,
      directionsAt350: 1,
    });
  });
});

describe('stands', () => {
  it('anchor: the start when the ragdoll stands where it starts, else the final flag', () => {
    expect(standAnchor(resolveTask({ preset: 'reach' }))).toMatchObject({ anchor: 'flag' });
    const still = resolveTask({ preset: 'stand', encoding: { name: 'balance', standRadius: 1000 } });
    expect(standAnchor(still)).toEqual({ anchor: 'start', x: still.start.x, z: still.start.z });
  });
  it('held: upright and ending within 0.5 m of the anchor', () => {
    const feet = Array.from({ length: 4 * FPS }, () => CONTACT_L | CONTACT_R);
    const anchor = { anchor: 'start' as const, x: 0, z: 0 };
    const near = trace(feet, { pelvis: (f) => [f * 0.001, 0] });
    expect(judgeHeld(near, true, null, anchor).held).toBe(true);
    const far = trace(feet, { pelvis: (f) => [f * 0.01, 0] });
    const j = judgeHeld(far, true, null, anchor);
    expect(j.held).toBe(false);
    expect(j.distance).toBeCloseTo((4 * FPS - 1) * 0.01, 12);
    expect(judgeHeld(near, false, 2.5, anchor).held).toBe(false);
    expect(STAND_RADIUS).toBe(0.5);
  });
  it('standing moment: both feet down for a second near the anchor, from 2 s on', () => {
    const c = [...walking(3), ...Array.from({ length: 5 * FPS }, () => CONTACT_L | CONTACT_R)];
    const m = standingMoment(trace(c), { anchor: 'start', x: 0, z: 0 });
    // Both feet down from frame 85 on (the walk's last double support), a second more: frame 115.
    expect(m).toBeCloseTo(115 / FPS, 12);
    expect(standingMoment(trace(walking(8)), { anchor: 'start', x: 0, z: 0 })).toBeNull();
    expect(standingMoment(trace(c), { anchor: 'flag', x: 5, z: 0 })).toBeNull();
  });
  it('pushed stand: recovery steps after the push, and both feet down for the last second', () => {
    const still = () => Array.from({ length: FPS }, () => CONTACT_L | CONTACT_R);
    const stepOnce = [...Array(6).fill(CONTACT_R), ...Array(6).fill(CONTACT_L | CONTACT_R)];
    const c = [...still(), ...still(), ...stepOnce, ...still(), ...still(), ...still()];
    const t = trace(c);
    expect(judgePushedStand(t, 2, true)).toEqual({ steps: 1, stoodAgain: true, pass: true });
    expect(judgePushedStand(t, 2, false)).toEqual({ steps: 1, stoodAgain: false, pass: false });
    const moving = trace([...still(), ...still(), ...walking(3)]);
    expect(judgePushedStand(moving, 2, true).stoodAgain).toBe(false);
  });
});

describe('verdict and schema', () => {
  const sweep: JudgePushSweep = {
    part: 'pelvis',
    seconds: 0.2,
    bracket: { from: 0, to: 600 },
    toleranceNewtons: 10,
    surviveSeconds: 5,
    directions: sweepDirections(2, 1, 0).map((d) => ({ degrees: d.degrees, x: d.x, z: d.z })),
    phases: [{ fraction: null, at: 4 }],
    unpushed: { seconds: 12, fallSeconds: null },
    cycleSeconds: null,
    cells: [
      { direction: 0, phase: 0, at: 4, newtons: 600, fellAt: null, episodes: 1 },
      { direction: 1, phase: 0, at: 4, newtons: 234.375, fellAt: 243.75, episodes: 7 },
    ],
    weakest: { direction: 1, phase: 0, newtons: 234.375 },
    cellsAt250: 1,
    cellsAt350: 1,
    directionsAt350: 1,
  };
  const doc: Omit<JudgeReport, 'verdict'> = {
    format: JUDGE_FORMAT,
    version: JUDGE_VERSION,
    app: { name: 'ragdoll-ga', version: '0.1.0' },
    engine: 'e',
    run: {
      file: 'r.json',
      app: { name: 'ragdoll-ga', version: '0.1.0' },
      engine: 'e',
      seed: 1,
      task: 'walk',
      generation: 0,
      candidate: 0,
      fitness: 0.5,
      genomeHash: '0123456789abcdef',
      genomeLength: 34,
    },
    consistency: {
      problems: [],
      genomeSource: 'rebuilt',
      recorded: { fitness: 0.5, stateHash: 'a' },
      recomputed: { fitness: 0.5, stateHash: 'a' },
      reproduced: true,
    },
    episodes: [],
    pushSets: { seeds: [], newtons: 250, seconds: 0.2, count: 4, survived: 0, of: 0 },
    pushSweep: sweep,
  };
  it("names each missed target of a walker's sweep; a standing candidate's sweep is reported, not judged", () => {
    expect(verdictProblems(doc)).toEqual([]);
    const walking = { ...doc, pushSweep: { ...sweep, cycleSeconds: 1 } };
    expect(verdictProblems(walking)).toEqual([
      'push sweep: 1 of 2 cells below 250 N (weakest 234 N)',
      'push sweep: 1 of 2 directions survive 350 N at every phase (target 2)',
    ]);
  });
  it('the table: a row per direction, ">=" where the top of the bracket was survived', () => {
    const lines = formatPushSweep(sweep);
    expect(lines[1]).toContain('a standing candidate');
    expect(formatPushSweep({ ...sweep, unpushed: { seconds: 12, fallSeconds: 1.7 } })[1]).toContain(
      'the unpushed episode falls at 1.7 s',
    );
    expect(lines[3]).toMatch(/^forward 0°\s+>=600$/);
    expect(lines[4]).toMatch(/^back 180°\s+234$/);
  });
  it('the document parses, and a forged consistency section or an unknown field does not', () => {
    const ok = { ...doc, verdict: { pass: false, problems: verdictProblems(doc) } };
    expect(JudgeReportSchema.parse(ok)).toEqual(ok);
    expect(JudgeReportSchema.safeParse({ ...ok, extra: 1 }).success).toBe(false);
    expect(JudgeReportSchema.safeParse({ ...ok, version: 2 }).success).toBe(false);
    expect(JudgeReportSchema.safeParse({ ...ok, consistency: { ...ok.consistency, problems: ['x'] } }).success).toBe(
      false,
    );
  });
});
