// The fitness chart's model (src/app/model/fitness-series.ts): columns, ranges, which generation
// an x position means, the hover read-out, the text alternative and the keyboard steps.
import { describe, expect, it } from 'vitest';
import type { GenerationStats } from '../src/core/search/types.ts';
import { FitnessSeries, keyStep, readout, summary, xRange, yMax, yRange } from '../src/app/model/fitness-series.ts';

const stats = (best: number, mean: number, min: number, bestIndex = 0): GenerationStats => ({
  best,
  mean,
  min,
  median: mean,
  std: 0,
  bestIndex,
  bestTerms: {},
});

describe('FitnessSeries', () => {
  it('keeps one column per series, generation numbers from 0, in place', () => {
    const s = new FitnessSeries();
    const cols = s.columns();
    s.push(stats(0.5, 0.25, 0.125));
    s.push(stats(0.75, 0.5, 0.0625));
    s.columns().forEach((c, i) => expect(c).toBe(cols[i]));
    expect(cols).toEqual([
      [0, 1],
      [0.5, 0.75],
      [0.25, 0.5],
      [0.125, 0.0625],
    ]);
    s.clear();
    expect(s.length).toBe(0);
    expect(cols).toEqual([[], [], [], []]);
  });

  it('maps an x position to the nearest generation, none outside the run', () => {
    const s = new FitnessSeries();
    expect(s.generationAt(0)).toBeNull();
    for (let i = 0; i < 4; i++) s.push(stats(i / 10, 0, 0));
    expect(s.generationAt(1.4)).toBe(1);
    expect(s.generationAt(1.6)).toBe(2);
    expect(s.generationAt(3.49)).toBe(3);
    expect(s.generationAt(3.6)).toBeNull();
    expect(s.generationAt(-0.6)).toBeNull();
    expect(s.generationAt(Number.NaN)).toBeNull();
  });
});

describe('ranges', () => {
  it('y from 0 to a round bound above the largest value, below 0 only for a negative value', () => {
    expect(yMax(0.013)).toBe(0.02);
    expect(yMax(0.5)).toBe(0.6);
    expect(yMax(1)).toBe(1);
    expect(yMax(1.3)).toBe(2);
    expect(yRange(0.01, 0.3)).toEqual([0, 0.4]);
    expect(yRange(-0.25, 0.3)).toEqual([-0.25, 0.4]);
    expect(yRange(null, null)).toEqual([0, 1]);
  });
  it('x over the whole run, at least one generation wide', () => {
    expect(xRange(0)).toEqual([0, 1]);
    expect(xRange(1)).toEqual([0, 1]);
    expect(xRange(7)).toEqual([0, 6]);
  });
});

describe('read-out and text alternative', () => {
  const s = new FitnessSeries();
  it('says what it waits for before the first generation', () => {
    expect(readout(s, null)).toContain('once a generation completes');
    expect(summary(s)).toBe('No generation completed yet.');
  });
  it('shows the hovered generation, or the latest', () => {
    s.push(stats(0.1234567, 0.05, 0, 3));
    s.push(stats(0.3, 0.2, 0.01, 1));
    s.push(stats(0.25, 0.21, 0.02, 5));
    expect(readout(s, 0)).toBe('generation 0 · best 0.1235 · mean 0.0500 · min 0.0000');
    expect(readout(s, null)).toBe('generation 2 · best 0.2500 · mean 0.2100 · min 0.0200');
    expect(readout(s, 9)).toBe('');
  });
  it('summarises the latest generation and where the best stands', () => {
    expect(summary(s)).toBe(
      '3 generations. Latest, generation 2: best 0.2500, mean 0.2100, min 0.0200. Best so far 0.3000, in generation 1.',
    );
  });
});

describe('keyboard steps', () => {
  it('arrows move by one within the run, Home and End jump, other keys are not steps', () => {
    expect(keyStep('ArrowLeft', null, 5)).toBe(3);
    expect(keyStep('ArrowRight', null, 5)).toBe(4);
    expect(keyStep('ArrowLeft', 0, 5)).toBe(0);
    expect(keyStep('ArrowRight', 2, 5)).toBe(3);
    expect(keyStep('Home', 3, 5)).toBe(0);
    expect(keyStep('End', 0, 5)).toBe(4);
    expect(keyStep('a', 0, 5)).toBeNull();
    expect(keyStep('ArrowLeft', null, 0)).toBeNull();
  });
});
