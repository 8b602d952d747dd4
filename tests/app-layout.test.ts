/**
 * The live view's layouts (src/app/model/layout.ts) and its "new best" rule
 * (src/app/model/record-cue.ts): pure arithmetic, checked on exact values.
 */
import { describe, expect, it } from 'vitest';
import {
  GRID_ACROSS,
  GRID_ALONG,
  LANE_SPACING,
  gridColumns,
  heading,
  layoutOffsets,
  layoutRadius,
  visibleSlots,
} from '../src/app/model/layout.ts';
import { newBestOf } from '../src/app/model/record-cue.ts';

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
