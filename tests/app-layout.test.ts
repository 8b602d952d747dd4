/**
 * The live view's layouts (src/app/model/layout.ts) and its "new best" rule
 * (src/app/model/record-cue.ts): pure arithmetic, checked on exact values.
 */
import { describe, expect, it } from 'vitest';
import {
  GRID_ACROSS,
  GRID_ALONG,
  LANE_GAP,
  LANE_SPACING,
  acrossExtent,
  gridColumns,
  laneCentres,
  nearestSlot,
  TrackExtents,
  heading,
  layoutOffsets,
  layoutRadius,
  visibleSlots,
} from '../src/app/model/layout.ts';
import { newBestOf } from '../src/app/model/record-cue.ts';
import { FRAME_FLOATS, POSE_STRIDE } from '../src/core/body/pose.ts';

const f = Math.fround;
const pairs = (a: Float32Array, slots: number[]) => slots.map((s) => [a[s * 2], a[s * 2 + 1]]);

describe('visibleSlots', () => {
  const elite = [true, true, false, false, false];
  it('all: every slot, in order', () => {
    expect(visibleSlots('all', 5, 3, elite)).toEqual([0, 1, 2, 3, 4]);
  });
  it('best only: the best slot, slot 0 while no result is known', () => {
    expect(visibleSlots('best', 5, 3, elite)).toEqual([3]);
    expect(visibleSlots('best', 5, -1, elite)).toEqual([0]);
  });
  it('best + elites: the elites and the best, ascending, once each', () => {
    expect(visibleSlots('elites', 5, 3, elite)).toEqual([0, 1, 3]);
    expect(visibleSlots('elites', 5, 1, elite)).toEqual([0, 1]);
  });
  it('nothing to show: nothing drawn', () => {
    expect(visibleSlots('all', 0, -1, [])).toEqual([]);
    expect(visibleSlots('best', 0, -1, [])).toEqual([]);
  });
});

describe('layoutOffsets', () => {
  const east = { x: 1, z: 0 };
  it('overlap draws every ragdoll where it was simulated', () => {
    const out = layoutOffsets('overlap', 4, [0, 1, 2, 3], east);
    expect(Array.from(out)).toEqual(new Array(8).fill(0));
  });
  it('lanes: one lane per drawn slot, across the heading, centred on the start', () => {
    const out = layoutOffsets('lanes', 3, [0, 1, 2], east);
    // Heading +x: the lanes lie along z, LANE_SPACING apart, the middle one on the start.
    expect(pairs(out, [0, 1, 2])).toEqual([
      [0, f(LANE_SPACING)],
      [0, 0],
      [0, f(-LANE_SPACING)],
    ]);
  });
  it('lanes pack the drawn slots with no gaps; hidden slots are not moved', () => {
    const out = layoutOffsets('lanes', 6, [1, 4], east);
    expect(pairs(out, [1, 4])).toEqual([
      [0, f(LANE_SPACING / 2)],
      [0, f(-LANE_SPACING / 2)],
    ]);
    expect(pairs(out, [0, 2, 3, 5])).toEqual([
      [0, 0],
      [0, 0],
      [0, 0],
      [0, 0],
    ]);
  });
  it('lanes turn with the task: heading +z puts them along x', () => {
    const out = layoutOffsets('lanes', 2, [0, 1], heading({ x: 0, z: 0 }, { x: 0, z: 5 }));
    expect(pairs(out, [0, 1])).toEqual([
      [f(-LANE_SPACING / 2), 0],
      [f(LANE_SPACING / 2), 0],
    ]);
  });
  it('the best alone is drawn on the start spot in every layout', () => {
    for (const l of ['overlap', 'lanes', 'grid'] as const)
      expect(pairs(layoutOffsets(l, 16, [7], east), [7])).toEqual([[0, 0]]);
  });
  it('grid: the smallest square, rows along the heading, every cell its own place', () => {
    expect([1, 2, 4, 5, 9, 10, 16].map(gridColumns)).toEqual([1, 2, 2, 3, 3, 4, 4]);
    const slots = Array.from({ length: 16 }, (_, i) => i);
    const out = layoutOffsets('grid', 16, slots, east);
    const places = new Set(pairs(out, slots).map(([x, z]) => `${x},${z}`));
    expect(places.size).toBe(16);
    // Slot 0: first column, front row (ahead of the start, along +x); slot 15: last column, back row.
    expect(pairs(out, [0, 15])).toEqual([
      [f(1.5 * GRID_ALONG), f(1.5 * GRID_ACROSS)],
      [f(-1.5 * GRID_ALONG), f(-1.5 * GRID_ACROSS)],
    ]);
  });
  it('reuses the buffer it is given and clears slots no longer drawn', () => {
    const buf = layoutOffsets('lanes', 4, [0, 1, 2, 3], east);
    const again = layoutOffsets('lanes', 4, [2], east, buf);
    expect(again).toBe(buf);
    expect(Array.from(again)).toEqual(new Array(8).fill(0));
  });
  it('the framed radius grows with the ragdolls drawn', () => {
    expect(layoutRadius('lanes', 1)).toBe(layoutRadius('overlap', 16));
    expect(layoutRadius('lanes', 16)).toBe(7.5 * LANE_SPACING + 1.5);
    expect(layoutRadius('grid', 16)).toBeLessThan(layoutRadius('lanes', 16));
    expect(layoutRadius('grid', 16)).toBeGreaterThan(layoutRadius('grid', 4));
  });
});

describe('heading', () => {
  it('points from the start to the target, +x when they coincide', () => {
    expect(heading({ x: 1, z: 2 }, { x: 4, z: 6 })).toEqual({ x: 0.6, z: 0.8 });
    expect(heading({ x: 3, z: 3 }, { x: 3, z: 3 })).toEqual({ x: 1, z: 0 });
  });
});

describe('newBestOf', () => {
  const gens = (...best: number[]) => best.map((b) => ({ stats: { best: b } }));
  it('a generation that beats every earlier one is a new best, with the record it beat', () => {
    expect(newBestOf(gens(0.2, 0.5, 0.4, 0.6))).toEqual({ generation: 3, best: 0.6, previous: 0.5 });
  });
  it('equal to the record, below it, or the first generation: no cue', () => {
    expect(newBestOf(gens(0.2, 0.5, 0.5))).toBeNull();
    expect(newBestOf(gens(0.2, 0.5, 0.4))).toBeNull();
    expect(newBestOf(gens(0.2))).toBeNull();
    expect(newBestOf([])).toBeNull();
  });
});

describe('lanes never overlap', () => {
  const east = { x: 1, z: 0 };
  const start = { x: 0, z: 0 };
  /** A recording of `frames` frames whose bodies all sit at (x, z) of frame k. */
  const track = (at: (k: number) => [number, number], frames = 5) => {
    const poses = new Float32Array(frames * FRAME_FLOATS);
    for (let k = 0; k < frames; k++)
      for (let b = 0; b < FRAME_FLOATS; b += POSE_STRIDE) {
        const [x, z] = at(k);
        poses[k * FRAME_FLOATS + b] = x;
        poses[k * FRAME_FLOATS + b + 2] = z;
      }
    return poses;
  };

  it("acrossExtent: the bodies' reach across the heading, over the whole recording", () => {
    // Heading +x: "across" is -z. A walker drifting to +z by 2 m strays to -2 across.
    const e = acrossExtent(
      track((k) => [k, k * 0.5]),
      start,
      east,
    );
    expect(e).toEqual({ lo: -2, hi: 0 });
    expect(acrossExtent(new Float32Array(0), start, east)).toEqual({ lo: 0, hi: 0 });
    // Another heading (+z): across is +x.
    expect(
      acrossExtent(
        track(() => [0.75, 3]),
        start,
        { x: 0, z: 1 },
      ),
    ).toEqual({ lo: 0.75, hi: 0.75 });
  });

  it('no extents, or small ones: the lanes of before, LANE_SPACING apart', () => {
    expect(laneCentres(3, () => null)).toEqual([-LANE_SPACING, 0, LANE_SPACING]);
    const small = { lo: -0.3, hi: 0.3 };
    expect(laneCentres(3, () => small)).toEqual([-LANE_SPACING, 0, LANE_SPACING]);
    const plain = layoutOffsets('lanes', 3, [0, 1, 2], east);
    expect(Array.from(layoutOffsets('lanes', 3, [0, 1, 2], east, undefined, [small, small, small]))).toEqual(
      Array.from(plain),
    );
  });

  it('neighbours that veer towards each other get lanes far enough apart, whatever the extents', () => {
    let n = 12345;
    const rnd = () => ((n = (Math.imul(n, 1103515245) + 12345) >>> 0) / 2 ** 32) * 6 - 3;
    for (let trial = 0; trial < 50; trial++) {
      const ext = Array.from({ length: 8 }, () => {
        const a = rnd(),
          b = rnd();
        return { lo: Math.min(a, b), hi: Math.max(a, b) };
      });
      const u = laneCentres(8, (r) => ext[r]);
      for (let r = 1; r < 8; r++) {
        expect(u[r] - u[r - 1]).toBeGreaterThanOrEqual(LANE_SPACING - 1e-9);
        // The strip lane r's bodies sweep starts at least LANE_GAP beyond where lane r-1's ends.
        expect(u[r] + ext[r].lo - (u[r - 1] + ext[r - 1].hi)).toBeGreaterThanOrEqual(LANE_GAP - 1e-9);
      }
      expect(u[0] + u[7]).toBeCloseTo(0, 12);
    }
    // Through layoutOffsets, by slot: slot 2 veers 2 m towards slot 3's lane.
    const ext = [null, null, { lo: -0.2, hi: 2 }, { lo: -0.2, hi: 0.2 }];
    const out = layoutOffsets('lanes', 4, [0, 1, 2, 3], east, undefined, ext);
    // Heading +x: across is -z, so the across offset is -z.
    const across = (s: number) => -out[s * 2 + 1];
    expect(across(3) - across(2)).toBeCloseTo(2 + 0.2 + LANE_GAP, 6);
    expect(across(1) - across(0)).toBeCloseTo(LANE_SPACING, 6);
    expect(layoutRadius('lanes', 4, Math.abs(across(3)))).toBeGreaterThan(layoutRadius('lanes', 4));
  });
});

describe('measured once per recording; a click near a figure', () => {
  it('TrackExtents measures a slot when its recording arrives or changes, not again', () => {
    const e = new TrackExtents();
    const poses = new Float32Array(FRAME_FLOATS);
    for (let b = 0; b < FRAME_FLOATS; b += POSE_STRIDE) poses[b + 2] = -1; // z = -1: across +x heading, +1
    const tracks: (Float32Array | null)[] = [null, poses];
    const start = { x: 0, z: 0 },
      target = { x: 5, z: 0 };
    expect(e.update([0, 1], tracks, start, target)).toBe(true);
    expect(e.extents[1]).toEqual({ lo: 1, hi: 1 });
    expect(e.extents[0] ?? null).toBeNull();
    expect(e.update([0, 1], tracks, start, target)).toBe(false);
    tracks[0] = poses;
    expect(e.update([0, 1], tracks, start, target)).toBe(true);
    e.clear();
    expect(e.extents).toEqual([]);
  });

  it('nearestSlot: the nearest drawn point within the radius, vertical distance counted at 0.6', () => {
    const pts: Record<number, { x: number; y: number } | null> = {
      0: { x: 100, y: 100 },
      1: { x: 130, y: 100 },
      2: null,
    };
    const at = (s: number) => pts[s] ?? null;
    expect(nearestSlot([0, 1, 2], at, 110, 100, 36)).toBe(0);
    expect(nearestSlot([0, 1, 2], at, 125, 100, 36)).toBe(1);
    // 50 px above: 30 px counted, inside 36.
    expect(nearestSlot([0], at, 100, 50, 36)).toBe(0);
    expect(nearestSlot([0], at, 140, 100, 36)).toBe(-1);
    expect(nearestSlot([2], at, 0, 0, 1e9)).toBe(-1);
  });
});
