// A selection follows its candidate: an elite into the slot elitism gives it, a child through its
// first parent when parents are recorded, across skipped generations; a line that ends is let go.
import { describe, expect, it } from 'vitest';
import { Lineage } from '../src/app/model/lineage.ts';

describe('lineage', () => {
  it('follows elites, then first parents, through skipped generations, and lets go when the line ends', () => {
    const l = new Lineage();
    // Generation 1: elites are generation 0's candidates 3 and 0; no parents recorded (an older run).
    l.record(1, 5, [3, 0]);
    expect(l.follow(0, 3, 1)).toBe(0);
    expect(l.follow(0, 0, 1)).toBe(1);
    expect(l.follow(0, 2, 1)).toBe(-1);
    // Generation 2 with parents: slot 0 is the elite from 1 (candidate 1), slot 3 a child of 0 and 4.
    l.record(2, 5, [1], [[1], [0, 2], [4, 4], [0, 4], [2, 1]]);
    // Candidate 3 of generation 0 → slot 0 of 1 → first child of 0 in 2 (slot 1).
    expect(l.follow(0, 3, 2)).toBe(1);
    expect(l.follow(1, 1, 2)).toBe(0);
    expect(l.follow(1, 4, 2)).toBe(2);
    expect(l.follow(1, 3, 2)).toBe(-1);
    // Same generation: itself; backwards or an unknown generation: none.
    expect(l.follow(2, 4, 2)).toBe(4);
    expect(l.follow(2, 1, 1)).toBe(-1);
    expect(l.follow(2, 1, 3)).toBe(-1);
  });
});
