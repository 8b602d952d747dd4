import { describe, expect, it } from 'vitest';
import { CmaEs, recombinationWeights } from '../src/core/search/cma-es/cma-es.ts';
import { symmetricEigen } from '../src/core/search/cma-es/jacobi.ts';
import { exp, ln, LN2 } from '../src/core/util/exact-math.ts';
import { Rng } from '../src/core/util/rng.ts';
import { ellipsoid, minimise, rosenbrock, sphere } from './fixtures/cma-problems.ts';

// How many generations each problem takes in 10-50 dimensions is a table in
// `npm run bench cma-es` (bench/cma-es.ts); here only that each covariance kind converges.

describe('exact ln and exp (+ − × ÷ only)', () => {
  it('agree with Math.log / Math.exp to a few ulps over the whole range', () => {
    for (const x of [1e-300, 1e-10, 0.001, 0.3, 0.5, 0.9999, 1, 1.5, 2, 3, 7.5, 10, 12345.678, 1e10, 1e300]) {
      expect(Math.abs(ln(x) - Math.log(x))).toBeLessThanOrEqual(4e-16 * Math.max(1, Math.abs(Math.log(x))));
    }
    for (const x of [-700, -50, -1, -0.5, -0.1, 0, 0.1, 0.3466, 0.5, 1, 2.5, 10, 100, 700]) {
      expect(Math.abs(exp(x) - Math.exp(x))).toBeLessThanOrEqual(1e-15 * Math.exp(x));
    }
    expect(ln(1)).toBe(0);
    expect(exp(0)).toBe(1);
    expect(LN2).toBe(0.6931471805599453);
  });

  it('refuse arguments outside their domain', () => {
    for (const x of [0, -1, NaN, Infinity]) expect(() => ln(x)).toThrow(/ln: expected a finite number > 0/);
    for (const x of [701, -701, NaN]) expect(() => exp(x)).toThrow(/exp: expected a number in \[-700, 700\]/);
  });

  it('give the recombination weights: decreasing, positive, summing to 1', () => {
    const w = recombinationWeights(10);
    expect(w.length).toBe(5);
    for (let i = 1; i < w.length; i++) expect(w[i]).toBeLessThan(w[i - 1]);
    expect(w[w.length - 1]).toBeGreaterThan(0);
    expect(Math.abs(w.reduce((a, b) => a + b, 0) - 1)).toBeLessThan(1e-15);
    // ln(5.5) − ln(i), normalised: the ratio of the first two is fixed by the formula.
    expect(Math.abs(w[0] / w[1] - Math.log(5.5) / (Math.log(5.5) - Math.log(2)))).toBeLessThan(1e-14);
  });
});

describe('Jacobi eigen-decomposition', () => {
  it('decomposes random symmetric matrices: A·v = λ·v, orthonormal vectors', () => {
    for (const n of [1, 2, 5, 17, 40]) {
      const r = Rng.from(n, 'matrix');
      const a = new Float64Array(n * n);
      for (let i = 0; i < n; i++) for (let j = i; j < n; j++) a[i * n + j] = a[j * n + i] = r.gaussian();
      const { values, vectors: v } = symmetricEigen(a, n);
      for (let i = 0; i < n; i++) {
        for (let j = 0; j < n; j++) {
          let av = 0,
            vv = 0;
          for (let k = 0; k < n; k++) {
            av += a[i * n + k] * v[k * n + j];
            vv += v[k * n + i] * v[k * n + j];
          }
          expect(Math.abs(av - values[j] * v[i * n + j])).toBeLessThan(1e-12 * n);
          expect(Math.abs(vv - (i === j ? 1 : 0))).toBeLessThan(1e-13 * n);
        }
      }
    }
  });

  it('finds the eigenvalues of a known matrix and leaves a diagonal one exactly as it is', () => {
    const { values } = symmetricEigen(Float64Array.from([2, 1, 1, 2]), 2);
    expect([...values].sort()).toEqual([1, 3]);
    const d = symmetricEigen(Float64Array.from([4, 0, 0, 0, 9, 0, 0, 0, 1]), 3);
    expect([...d.values]).toEqual([4, 9, 1]);
    expect([...d.vectors]).toEqual([1, 0, 0, 0, 1, 0, 0, 0, 1]);
    expect(() => symmetricEigen(new Float64Array(5), 2)).toThrow('expected 4 entries for 2×2, got 5');
  });
});

describe('CMA-ES converges (deterministic: fixed seeds, counted generations)', () => {
  for (const covariance of ['full', 'diagonal'] as const) {
    it(`sphere, 10 dimensions, ${covariance} covariance: f < 1e-10 and the step size shrinks`, () => {
      const r = minimise(sphere, 10, covariance, 250);
      expect(r.best).toBeLessThan(1e-10);
      expect(r.sigma).toBeLessThan(1e-3);
    });
  }

  it('an ellipsoid of condition 1e6 in 30 dimensions: the diagonal covariance learns the scales (f < 1e-10 within 800 generations)', () => {
    expect(minimise(ellipsoid, 30, 'diagonal', 800).best).toBeLessThan(1e-10);
  });

  it('is a pure function of its inputs: the same run twice is bit-identical', () => {
    const a = minimise(rosenbrock, 10, 'full', 100, 0),
      b = minimise(rosenbrock, 10, 'full', 100, 0);
    expect(a.trace).toEqual(b.trace);
    expect(a.trace.length).toBe(100);
  });

  it('refuses bad options and inputs with a message naming them', () => {
    const o = { dim: 3, lambda: 6, sigma: 0.3, mean: [0, 0, 0], covariance: 'full' as const };
    expect(() => new CmaEs({ ...o, dim: 0 })).toThrow('dim must be an integer >= 1, got 0');
    expect(() => new CmaEs({ ...o, lambda: 1 })).toThrow('lambda must be an integer >= 2, got 1');
    expect(() => new CmaEs({ ...o, sigma: 0 })).toThrow('sigma must be a finite number > 0, got 0');
    expect(() => new CmaEs({ ...o, mean: [0, 0] })).toThrow('mean has 2 values, dim is 3');
    const es = new CmaEs(o);
    const pts = es.ask(Rng.from(1, 'x'));
    expect(() => es.tell(pts.slice(1), [0, 1, 2])).toThrow('expected 6 points, got 5');
    expect(() => es.tell(pts, [0, 1])).toThrow('the ranking needs at least 3 indices, got 2');
  });
});
