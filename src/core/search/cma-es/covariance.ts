/**
 * The covariance matrix C of CMA-ES's search distribution, in two forms with one interface:
 * full (n×n, factorised as C = B·D²·Bᵀ by Jacobi rotations) for small genomes, and diagonal
 * (sep-CMA-ES, Ros & Hansen 2008: O(n) per sample) for genomes of thousands of genes, where a
 * full matrix would not even fit in memory.
 */
import { symmetricEigen } from './jacobi.ts';

export interface Covariance {
  readonly dim: number;
  /** out = C^½·z: turns a standard normal sample into one of N(0, C). */
  scale(z: Float64Array, out: Float64Array): void;
  /** out = C^−½·y: back to the standard normal (for the step-size path and Mahalanobis lengths). */
  whiten(y: Float64Array, out: Float64Array): void;
  /** C ← a·C + c1·pc·pcᵀ + cmu·Σ w[k]·ys[k]·ys[k]ᵀ. */
  update(a: number, c1: number, pc: Float64Array, cmu: number, ys: readonly Float64Array[], w: readonly number[]): void;
  /** Divides C by k² so that its mean variance (trace / n) is 1, and returns k (see CmaEs.tell). */
  normalise(): number;
}

/**
 * Variances below this share of the largest are raised to it: it bounds the condition number
 * at 1e14 so that C^−½ stays finite, e.g. when every sample of a gene was clamped to the same
 * bound and that direction's variance would otherwise collapse to 0.
 */
const MIN_RELATIVE_VARIANCE = 1e-14;
const MIN_VARIANCE = 1e-300;

function floorVariances(v: Float64Array): void {
  let max = 0;
  for (let i = 0; i < v.length; i++) if (v[i] > max) max = v[i];
  const floor = Math.max(max * MIN_RELATIVE_VARIANCE, MIN_VARIANCE);
  for (let i = 0; i < v.length; i++) if (!(v[i] >= floor)) v[i] = floor;
}

/** sep-CMA-ES: C is diagonal, so C^½ is the vector of standard deviations. */
export class DiagonalCovariance implements Covariance {
  private readonly variance: Float64Array;
  private readonly std: Float64Array;

  constructor(readonly dim: number) {
    this.variance = new Float64Array(dim).fill(1);
    this.std = new Float64Array(dim).fill(1);
  }

  scale(z: Float64Array, out: Float64Array): void {
    for (let i = 0; i < this.dim; i++) out[i] = this.std[i] * z[i];
  }

  whiten(y: Float64Array, out: Float64Array): void {
    for (let i = 0; i < this.dim; i++) out[i] = y[i] / this.std[i];
  }

  update(
    a: number,
    c1: number,
    pc: Float64Array,
    cmu: number,
    ys: readonly Float64Array[],
    w: readonly number[],
  ): void {
    const v = this.variance;
    for (let i = 0; i < this.dim; i++) {
      let rankMu = 0;
      for (let k = 0; k < ys.length; k++) rankMu += w[k] * ys[k][i] * ys[k][i];
      v[i] = a * v[i] + c1 * pc[i] * pc[i] + cmu * rankMu;
    }
    floorVariances(v);
    for (let i = 0; i < this.dim; i++) this.std[i] = Math.sqrt(v[i]);
  }

  normalise(): number {
    let trace = 0;
    for (let i = 0; i < this.dim; i++) trace += this.variance[i];
    const k2 = trace / this.dim,
      k = Math.sqrt(k2);
    for (let i = 0; i < this.dim; i++) {
      this.variance[i] /= k2;
      this.std[i] /= k;
    }
    return k;
  }
}

/**
 * Full C. The factorisation B·D is refreshed every `interval` updates (Hansen's lazy update:
 * C changes by a share c1 + cmu per generation, so an older B·D is a close enough square root),
 * which keeps the O(n³) Jacobi off most generations.
 */
export class FullCovariance implements Covariance {
  private readonly c: Float64Array;
  private b: Float64Array;
  private readonly d: Float64Array;
  private sinceDecomposition = 0;
  private readonly tmp: Float64Array;

  constructor(
    readonly dim: number,
    private readonly interval: number,
  ) {
    if (!(Number.isInteger(interval) && interval >= 1))
      throw new RangeError(`FullCovariance: interval must be an integer >= 1, got ${interval}`);
    this.c = new Float64Array(dim * dim);
    this.b = new Float64Array(dim * dim);
    for (let i = 0; i < dim; i++) this.c[i * dim + i] = this.b[i * dim + i] = 1;
    this.d = new Float64Array(dim).fill(1);
    this.tmp = new Float64Array(dim);
  }

  scale(z: Float64Array, out: Float64Array): void {
    const n = this.dim,
      b = this.b,
      d = this.d;
    for (let i = 0; i < n; i++) {
      let s = 0;
      for (let j = 0; j < n; j++) s += b[i * n + j] * d[j] * z[j];
      out[i] = s;
    }
  }

  /** C^−½ = B·D⁻¹·Bᵀ (symmetric, as in Hansen's reference code). */
  whiten(y: Float64Array, out: Float64Array): void {
    const n = this.dim,
      b = this.b,
      d = this.d,
      t = this.tmp;
    for (let j = 0; j < n; j++) {
      let s = 0;
      for (let i = 0; i < n; i++) s += b[i * n + j] * y[i];
      t[j] = s / d[j];
    }
    for (let i = 0; i < n; i++) {
      let s = 0;
      for (let j = 0; j < n; j++) s += b[i * n + j] * t[j];
      out[i] = s;
    }
  }

  update(
    a: number,
    c1: number,
    pc: Float64Array,
    cmu: number,
    ys: readonly Float64Array[],
    w: readonly number[],
  ): void {
    const n = this.dim,
      c = this.c;
    // Upper triangle, mirrored: C stays exactly symmetric.
    for (let i = 0; i < n; i++) {
      for (let j = i; j < n; j++) {
        let rankMu = 0;
        for (let k = 0; k < ys.length; k++) rankMu += w[k] * ys[k][i] * ys[k][j];
        const v = a * c[i * n + j] + c1 * pc[i] * pc[j] + cmu * rankMu;
        c[i * n + j] = v;
        c[j * n + i] = v;
      }
    }
    if (++this.sinceDecomposition >= this.interval) this.decompose();
  }

  normalise(): number {
    const n = this.dim,
      c = this.c;
    let trace = 0;
    for (let i = 0; i < n; i++) trace += c[i * n + i];
    const k2 = trace / n,
      k = Math.sqrt(k2);
    for (let i = 0; i < n * n; i++) c[i] /= k2;
    for (let i = 0; i < n; i++) this.d[i] /= k;
    return k;
  }

  private decompose(): void {
    const { values, vectors } = symmetricEigen(this.c, this.dim);
    floorVariances(values);
    for (let i = 0; i < this.dim; i++) this.d[i] = Math.sqrt(values[i]);
    this.b = vectors;
    this.sinceDecomposition = 0;
  }
}
