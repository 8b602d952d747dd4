import { describe, expect, it } from 'vitest';
import { applyMask, chooseCuts, crossover, cutPoints, swapMask } from '../src/core/search/ga/crossover.ts';
import { eliteIndices } from '../src/core/search/ga/elitism.ts';
import { gaussianGene, mutate } from '../src/core/search/ga/mutation.ts';
import {
  checkSelectable,
  cumulativeProbabilities,
  rankSelector,
  rankWeights,
  rouletteSelector,
  searchWheel,
  tournamentSelector,
  makeSelector,
} from '../src/core/search/ga/selection.ts';
import { generationStats } from '../src/core/search/stats.ts';
import { geneSize, getEncoding } from '../src/core/control/encodings.ts';
import { PART_COUNT } from '../src/core/body/model.ts';
import { Rng } from '../src/core/util/rng.ts';

function counts(draw: (r: Rng) => number, n: number, draws: number, seed = 1): number[] {
  const rng = Rng.from(seed, 'test');
  const c = new Array(n).fill(0);
  for (let i = 0; i < draws; i++) c[draw(rng)]++;
  return c;
}

/** Two distinguishable parents: a is all 0.25s, b all -0.5s (both exact in float32). */
function parents(len: number): [Float32Array, Float32Array] {
  return [new Float32Array(len).fill(0.25), new Float32Array(len).fill(-0.5)];
}

describe('selection', () => {
  it('roulette: frequencies proportional to fitness (within 1.5 percentage points over 100k draws)', () => {
    const f = [0.1, 0.4, 0, 0.2, 0.3];
    const c = counts(rouletteSelector(f), f.length, 100_000);
    for (let i = 0; i < f.length; i++) expect(Math.abs(c[i] / 100_000 - f[i])).toBeLessThan(0.015);
    expect(c[2]).toBe(0);
  });

  it('roulette: all-zero fitness is a uniform choice', () => {
    const c = counts(rouletteSelector([0, 0, 0, 0]), 4, 40_000);
    for (const x of c) expect(Math.abs(x / 40_000 - 0.25)).toBeLessThan(0.015);
  });

  it('roulette: the wheel is searched by binary search and never lands on a zero-width interval', () => {
    const cum = cumulativeProbabilities([0, 1, 0, 0, 1, 0]);
    expect(Array.from(cum)).toEqual([0, 0.5, 0.5, 0.5, 1, 1]);
    expect(searchWheel(cum, 0)).toBe(1);
    expect(searchWheel(cum, 0.4999999)).toBe(1);
    expect(searchWheel(cum, 0.5)).toBe(4);
    expect(searchWheel(cum, 0.9999999999)).toBe(4);
    // A sum that rounds below 1 still closes the last interval at exactly 1.
    expect(cumulativeProbabilities([0.1, 0.1, 0.1])[2]).toBe(1);
  });

  it('rejects NaN, infinite and negative fitness before selecting, naming the candidate', () => {
    expect(() => rouletteSelector([0.1, NaN])).toThrow('fitness[1] is NaN');
    expect(() => tournamentSelector([0.1, -0.2], 2)).toThrow('fitness[1] is -0.2 (negative)');
    expect(() => rankSelector([Infinity])).toThrow('fitness[0] is Infinity');
    expect(() => checkSelectable([])).toThrow('at least one candidate');
  });

  it('tournament: size 1 is uniform, size n always picks the best (lowest index on ties)', () => {
    const f = [0.1, 0.9, 0.3, 0.9];
    const u = counts(tournamentSelector(f, 1), 4, 40_000);
    for (const x of u) expect(Math.abs(x / 40_000 - 0.25)).toBeLessThan(0.015);
    // With k = 50 draws the chance of never drawing index 1 or 3 is (1/2)^50.
    const c = counts(tournamentSelector(f, 50), 4, 2_000);
    expect(c[0] + c[2]).toBe(0);
    expect(c[1] + c[3]).toBe(2_000);
  });

  it('tournament size 3 picks the best of 5 with probability 1 - (4/5)^3', () => {
    const c = counts(tournamentSelector([0.1, 0.2, 0.3, 0.4, 0.5], 3), 5, 100_000);
    expect(Math.abs(c[4] / 100_000 - (1 - 0.8 ** 3))).toBeLessThan(0.01);
  });

  it('rank: weights are ranks with ties averaged; frequencies follow them', () => {
    expect(Array.from(rankWeights([5, 1, 3, 3]))).toEqual([4, 1, 2.5, 2.5]);
    expect(Array.from(rankWeights([0, 0, 0]))).toEqual([2, 2, 2]);
    const f = [0.01, 100, 0.5];
    const c = counts(rankSelector(f), 3, 60_000);
    // weights 1, 3, 2 of 6: scale-free, unlike roulette.
    expect(Math.abs(c[0] / 60_000 - 1 / 6)).toBeLessThan(0.015);
    expect(Math.abs(c[1] / 60_000 - 3 / 6)).toBeLessThan(0.015);
    expect(Math.abs(c[2] / 60_000 - 2 / 6)).toBeLessThan(0.015);
  });

  it('the same seed gives the same picks', () => {
    const sel = makeSelector({ kind: 'roulette', tournamentSize: 2 }, [0.3, 0.2, 0.5]);
    const a = Rng.from(9, 'selection:1'),
      b = Rng.from(9, 'selection:1');
    const xs = Array.from({ length: 50 }, () => sel(a));
    expect(Array.from({ length: 50 }, () => sel(b))).toEqual(xs);
  });
});

describe('crossover', () => {
  const gs = 51;

  it('chooseCuts picks k distinct ascending positions in 1..n-1', () => {
    const rng = Rng.from(3, 'test');
    for (const [n, k] of [
      [10, 1],
      [10, 9],
      [600, 300],
      [2, 1],
      [5, 0],
    ]) {
      const cuts = chooseCuts(n, k, rng);
      expect(cuts.length).toBe(k);
      for (let i = 0; i < k; i++) {
        expect(cuts[i]).toBeGreaterThanOrEqual(1);
        expect(cuts[i]).toBeLessThanOrEqual(n - 1);
        if (i) expect(cuts[i]).toBeGreaterThan(cuts[i - 1]);
      }
    }
    expect(() => chooseCuts(3, 3, rng)).toThrow(RangeError);
  });

  it('variable: the number of cuts is random in [1, n-1] and covers the whole range', () => {
    const rng = Rng.from(4, 'test');
    const n = 6;
    const seen = new Set<number>();
    for (let i = 0; i < 500; i++) {
      const k = cutPoints('variable', n, rng).length;
      expect(k).toBeGreaterThanOrEqual(1);
      expect(k).toBeLessThanOrEqual(n - 1);
      seen.add(k);
    }
    expect([...seen].sort()).toEqual([1, 2, 3, 4, 5]);
  });

  it('one-point and two-point make 1 and 2 cuts; a one-gene genome has none', () => {
    const rng = Rng.from(5, 'test');
    expect(cutPoints('one-point', 10, rng).length).toBe(1);
    expect(cutPoints('two-point', 10, rng).length).toBe(2);
    expect(cutPoints('two-point', 2, rng).length).toBe(1);
    expect(cutPoints('variable', 1, rng)).toEqual([]);
  });

  it('a swap mask toggles at each cut', () => {
    const rng = Rng.from(6, 'test');
    for (const kind of ['one-point', 'two-point', 'variable'] as const) {
      for (let t = 0; t < 50; t++) {
        const m = swapMask(kind, 12, rng);
        expect(m[0]).toBe(0);
        let toggles = 0;
        for (let g = 1; g < 12; g++) if (m[g] !== m[g - 1]) toggles++;
        if (kind === 'one-point') expect(toggles).toBe(1);
        if (kind === 'two-point') expect(toggles).toBe(2);
        if (kind === 'variable') expect(toggles).toBeGreaterThanOrEqual(1);
      }
    }
  });

  for (const kind of ['variable', 'one-point', 'two-point', 'uniform'] as const) {
    it(`${kind}: every gene of a child comes whole from one parent, and the children are complementary`, () => {
      const n = 40;
      const [a, b] = parents(n * gs);
      const rng = Rng.from(7, 'crossover:1');
      let mixed = 0;
      for (let t = 0; t < 20; t++) {
        const [c1, c2] = crossover(a, b, { kind, rate: 1 }, gs, rng);
        const bad: number[] = [];
        for (let g = 0; g < n; g++) {
          const v = c1[g * gs];
          if (v !== 0.25 && v !== -0.5) bad.push(g);
          for (let i = g * gs; i < (g + 1) * gs; i++) {
            if (c1[i] !== v || c2[i] !== (v === 0.25 ? -0.5 : 0.25)) {
              bad.push(g);
              break;
            }
          }
        }
        expect(bad).toEqual([]);
        if (c1.includes(0.25) && c1.includes(-0.5)) mixed++;
      }
      expect(mixed).toBe(20);
      expect(a.every((x) => x === 0.25) && b.every((x) => x === -0.5)).toBe(true);
    });
  }

  it('rate 0 gives copies of the parents; rate 0.5 crosses about half the pairs', () => {
    const [a, b] = parents(10 * gs);
    const rng = Rng.from(8, 'test');
    const [c1, c2] = crossover(a, b, { kind: 'variable', rate: 0 }, gs, rng);
    expect(c1).toEqual(a);
    expect(c2).toEqual(b);
    expect(c1).not.toBe(a);
    let crossed = 0;
    for (let t = 0; t < 2000; t++)
      if (crossover(a, b, { kind: 'one-point', rate: 0.5 }, gs, rng)[0].includes(-0.5)) crossed++;
    expect(Math.abs(crossed / 2000 - 0.5)).toBeLessThan(0.05);
  });

  it('applyMask refuses mismatched shapes', () => {
    const [a, b] = parents(4 * gs);
    expect(() => applyMask(a, b, new Uint8Array(3), gs)).toThrow(RangeError);
    expect(() => applyMask(a, b.subarray(1), new Uint8Array(4), gs)).toThrow(RangeError);
  });
});

describe('mutation', () => {
  const enc = getEncoding('torque');
  const gs = geneSize(enc);
  const genes = 200;

  function changedGenes(before: Float32Array, after: Float32Array, size = gs): number[] {
    const out: number[] = [];
    for (let g = 0; g < before.length / size; g++) {
      for (let i = g * size; i < (g + 1) * size; i++)
        if (before[i] !== after[i]) {
          out.push(g);
          break;
        }
    }
    return out;
  }

  it('rate 0 changes nothing; rate 1 changes every gene', () => {
    const g = new Float32Array(genes * gs).fill(2); // 2 is outside [-1, 1]: any redraw shows
    const rng = Rng.from(1, 'mutation:1');
    expect(mutate(g, { kind: 'whole-gene', rate: 0, sigma: 0 }, enc, gs, rng)).toBe(0);
    expect(g.every((x) => x === 2)).toBe(true);
    expect(mutate(g, { kind: 'whole-gene', rate: 1, sigma: 0 }, enc, gs, rng)).toBe(genes);
    expect(g.every((x) => x >= -1 && x < 1)).toBe(true);
  });

  it('whole-gene: a mutated gene is redrawn entirely; the count follows the rate', () => {
    const g = new Float32Array(genes * gs).fill(2);
    const before = g.slice();
    const n = mutate(g, { kind: 'whole-gene', rate: 0.1, sigma: 0 }, enc, gs, Rng.from(2, 'mutation:1'));
    const changed = changedGenes(before, g);
    expect(changed.length).toBe(n);
    expect(n).toBeGreaterThan(5);
    expect(n).toBeLessThan(40);
    for (const c of changed) for (let i = c * gs; i < (c + 1) * gs; i++) expect(g[i]).not.toBe(2);
  });

  it('partial-gene: a mutated gene has exactly one part block redrawn', () => {
    for (const name of ['torque', 'force-torque']) {
      const e = getEncoding(name);
      const size = geneSize(e);
      const g = new Float32Array(genes * size).fill(2);
      const before = g.slice();
      const n = mutate(g, { kind: 'partial-gene', rate: 0.2, sigma: 0 }, e, size, Rng.from(3, 'mutation:1'));
      const changed = changedGenes(before, g, size);
      expect(changed.length).toBe(n);
      const parts = new Set<number>();
      for (const c of changed) {
        const idx: number[] = [];
        for (let i = c * size; i < (c + 1) * size; i++) if (g[i] !== 2) idx.push(i - c * size);
        expect(idx.length).toBe(e.partSize);
        const first = idx[0] - e.headerSize;
        expect(first % e.partSize).toBe(0);
        expect(idx).toEqual(Array.from({ length: e.partSize }, (_, k) => idx[0] + k));
        parts.add(first / e.partSize);
      }
      expect([...parts].every((p) => p >= 0 && p < PART_COUNT)).toBe(true);
      expect(parts.size).toBeGreaterThan(5);
    }
  });

  it('gaussian: perturbs every value of a mutated gene, clamped to [-1, 1], as float32', () => {
    const g = new Float32Array(3 * gs).fill(0.99);
    gaussianGene(Rng.from(4, 'test'), g, 1, gs, 0.5);
    expect(g.subarray(0, gs).every((x) => x === Math.fround(0.99))).toBe(true);
    expect(g.subarray(2 * gs).every((x) => x === Math.fround(0.99))).toBe(true);
    const mid = g.subarray(gs, 2 * gs);
    expect(mid.every((x) => x >= -1 && x <= 1)).toBe(true);
    expect(mid.some((x) => x === 1)).toBe(true);
    expect(mid.some((x) => x < 0.9)).toBe(true);
    // Bit-exact reproduction of the arithmetic: float64 add, clamp, float32 store.
    const again = new Float32Array(3 * gs).fill(0.99);
    const rng = Rng.from(4, 'test');
    const expected = Array.from({ length: gs }, () => {
      const v = Math.fround(0.99) + 0.5 * rng.gaussian();
      return Math.fround(Math.min(1, Math.max(-1, v)));
    });
    gaussianGene(Rng.from(4, 'test'), again, 1, gs, 0.5);
    expect(Array.from(again.subarray(gs, 2 * gs))).toEqual(expected);
  });

  it('same seed, same mutation', () => {
    const a = new Float32Array(genes * gs),
      b = new Float32Array(genes * gs);
    mutate(a, { kind: 'partial-gene', rate: 0.05, sigma: 0 }, enc, gs, Rng.from(5, 'mutation:3'));
    mutate(b, { kind: 'partial-gene', rate: 0.05, sigma: 0 }, enc, gs, Rng.from(5, 'mutation:3'));
    expect(a).toEqual(b);
    expect(a.some((x) => x !== 0)).toBe(true);
  });
});

describe('elitism and stats', () => {
  it('eliteIndices: best first, ties to the lower index', () => {
    expect(eliteIndices([0.5, 0.9, 0.9, 0.1, 0.95], 3)).toEqual([4, 1, 2]);
    expect(eliteIndices([0.2, 0.2, 0.2], 2)).toEqual([0, 1]);
    expect(eliteIndices([0.2], 0)).toEqual([]);
  });

  it('generationStats: best, mean, median, min, population std, bestIndex, bestTerms', () => {
    const f = [0.5, 1, 0, 0.5, 1];
    const s = generationStats(f, (i) => ({ reach: i / 10 }));
    expect(s).toEqual({
      best: 1,
      mean: 0.6,
      median: 0.5,
      min: 0,
      std: Math.sqrt((0.01 + 0.16 + 0.36 + 0.01 + 0.16) / 5),
      bestIndex: 1,
      bestTerms: { reach: 0.1 },
    });
    expect(generationStats([0.25, 0.75], () => ({})).median).toBe(0.5);
    expect(generationStats([0.3], () => ({})).std).toBe(0);
  });
});
