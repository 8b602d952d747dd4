/**
 * CMA-ES, the (μ/μ_w, λ) evolution strategy with covariance matrix adaptation, following
 * Hansen's tutorial (arXiv:1604.00772, 2016) with its default parameters: positive
 * log-weights, cumulative step-size adaptation, rank-one and rank-μ updates, hσ stall.
 * Pure and deterministic: ask() draws from the Rng it is given, tell() takes the evaluated
 * points and their ranking. Everything is + − × ÷ and sqrt, with ln and exp from exact-math,
 * so the same inputs give the same bits in every JS engine.
 *
 * tell() takes the points that were actually evaluated, not the ones ask() drew: a caller may
 * repair them (clamp into a box) or substitute others. Their steps are re-derived from the mean
 * and, as Hansen recommends for injected solutions (Hansen 2011, "Injecting external solutions
 * into CMA-ES"), each step's Mahalanobis length is capped at √n + 2n/(n+2), so a repaired point
 * cannot blow up the step size.
 */
import { exp, ln } from '../../util/exact-math.ts';
import type { Rng } from '../../util/rng.ts';
import { DiagonalCovariance, FullCovariance, type Covariance } from './covariance.ts';

export type CovarianceKind = 'full' | 'diagonal';

export interface CmaEsOptions {
  /** Dimension n >= 1. */
  dim: number;
  /** Population λ >= 2 (μ = ⌊λ/2⌋ parents). */
  lambda: number;
  /** Initial step size σ0 > 0. */
  sigma: number;
  /** Initial mean (n values). */
  mean: ArrayLike<number>;
  covariance: CovarianceKind;
}

/** Bounds on σ: the update never reaches 0 or Infinity however many generations it runs. */
const SIGMA_MIN = 1e-20;
const SIGMA_MAX = 1e6;

/** Recombination weights ln((λ+1)/2) − ln(i), i = 1..μ, normalised to sum 1. */
export function recombinationWeights(lambda: number): number[] {
  const mu = Math.floor(lambda / 2);
  const top = ln((lambda + 1) / 2);
  const raw = Array.from({ length: mu }, (_, i) => top - ln(i + 1));
  let sum = 0;
  for (const w of raw) sum += w;
  return raw.map((w) => w / sum);
}

export class CmaEs {
  readonly dim: number;
  readonly lambda: number;
  readonly mu: number;
  readonly weights: readonly number[];
  readonly mueff: number;
  readonly cs: number;
  readonly damps: number;
  readonly cc: number;
  readonly c1: number;
  readonly cmu: number;
  /** E‖N(0, I)‖ ≈ √n·(1 − 1/(4n) + 1/(21n²)). */
  readonly chiN: number;
  readonly kind: CovarianceKind;
  readonly mean: Float64Array;
  sigma: number;
  private readonly ps: Float64Array;
  private readonly pc: Float64Array;
  private readonly cov: Covariance;
  /** (1 − cs)^(2g) after g updates, for hσ's bias correction. */
  private psDecay = 1;
  private readonly maxStepLength: number;

  constructor(o: CmaEsOptions) {
    const n = o.dim;
    if (!(Number.isInteger(n) && n >= 1)) throw new RangeError(`CMA-ES: dim must be an integer >= 1, got ${n}`);
    if (!(Number.isInteger(o.lambda) && o.lambda >= 2))
      throw new RangeError(`CMA-ES: lambda must be an integer >= 2, got ${o.lambda}`);
    if (!(o.sigma > 0 && Number.isFinite(o.sigma)))
      throw new RangeError(`CMA-ES: sigma must be a finite number > 0, got ${o.sigma}`);
    if (o.mean.length !== n) throw new RangeError(`CMA-ES: mean has ${o.mean.length} values, dim is ${n}`);
    this.dim = n;
    this.lambda = o.lambda;
    this.weights = recombinationWeights(o.lambda);
    this.mu = this.weights.length;
    let sq = 0;
    for (const w of this.weights) sq += w * w;
    const mueff = (this.mueff = 1 / sq);
    this.cc = (4 + mueff / n) / (n + 4 + (2 * mueff) / n);
    this.cs = (mueff + 2) / (n + mueff + 5);
    let c1 = 2 / ((n + 1.3) * (n + 1.3) + mueff);
    let cmu = Math.min(1 - c1, (2 * (mueff - 2 + 1 / mueff)) / ((n + 2) * (n + 2) + mueff));
    if (o.covariance === 'diagonal') {
      // sep-CMA-ES learns n variances instead of n² entries, so it can learn (n+2)/3 times faster.
      c1 = Math.min(1, (c1 * (n + 2)) / 3);
      cmu = Math.min(1 - c1, (cmu * (n + 2)) / 3);
    }
    this.c1 = c1;
    this.cmu = cmu;
    this.damps = 1 + 2 * Math.max(0, Math.sqrt((mueff - 1) / (n + 1)) - 1) + this.cs;
    this.chiN = Math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n));
    this.maxStepLength = Math.sqrt(n) + (2 * n) / (n + 2);
    this.kind = o.covariance;
    this.cov =
      o.covariance === 'full'
        ? new FullCovariance(n, Math.max(1, Math.floor(1 / ((c1 + cmu) * n * 10))))
        : new DiagonalCovariance(n);
    this.mean = Float64Array.from(o.mean);
    if (!this.mean.every(Number.isFinite)) throw new RangeError('CMA-ES: the mean must be finite');
    this.sigma = o.sigma;
    this.ps = new Float64Array(n);
    this.pc = new Float64Array(n);
  }

  /**
   * λ points m + σ·C^½·z. z's coordinates are Rng.gaussian() (Irwin–Hall: mean 0, variance 1,
   * tails cut at ±6), drawn point by point, coordinate by coordinate.
   */
  ask(rng: Rng): Float64Array[] {
    const n = this.dim,
      z = new Float64Array(n);
    const out: Float64Array[] = [];
    for (let k = 0; k < this.lambda; k++) {
      for (let i = 0; i < n; i++) z[i] = rng.gaussian();
      const x = new Float64Array(n);
      this.cov.scale(z, x);
      for (let i = 0; i < n; i++) x[i] = this.mean[i] + this.sigma * x[i];
      out.push(x);
    }
    return out;
  }

  /**
   * Updates the distribution from λ evaluated points (any order) and `ranking`: their indices,
   * best first (at least μ of them; only the μ best are used).
   */
  tell(points: readonly ArrayLike<number>[], ranking: readonly number[]): void {
    const n = this.dim,
      mu = this.mu,
      w = this.weights;
    if (points.length !== this.lambda)
      throw new RangeError(`CMA-ES: expected ${this.lambda} points, got ${points.length}`);
    if (ranking.length < mu)
      throw new RangeError(`CMA-ES: the ranking needs at least ${mu} indices, got ${ranking.length}`);
    const ys: Float64Array[] = [];
    const yw = new Float64Array(n),
      zw = new Float64Array(n),
      z = new Float64Array(n);
    for (let k = 0; k < mu; k++) {
      const x = points[ranking[k]];
      if (!x || x.length !== n) throw new RangeError(`CMA-ES: point ${ranking[k]} must have ${n} values`);
      const y = new Float64Array(n);
      for (let i = 0; i < n; i++) y[i] = (x[i] - this.mean[i]) / this.sigma;
      this.cov.whiten(y, z);
      let len = 0;
      for (let i = 0; i < n; i++) len += z[i] * z[i];
      len = Math.sqrt(len);
      const f = len > this.maxStepLength ? this.maxStepLength / len : 1;
      for (let i = 0; i < n; i++) {
        y[i] *= f;
        yw[i] += w[k] * y[i];
        zw[i] += w[k] * f * z[i];
      }
      ys.push(y);
    }
    for (let i = 0; i < n; i++) this.mean[i] += this.sigma * yw[i];

    const cs = this.cs,
      cc = this.cc;
    const psGain = Math.sqrt(cs * (2 - cs) * this.mueff);
    let psNorm = 0;
    for (let i = 0; i < n; i++) {
      this.ps[i] = (1 - cs) * this.ps[i] + psGain * zw[i];
      psNorm += this.ps[i] * this.ps[i];
    }
    psNorm = Math.sqrt(psNorm);
    this.psDecay *= (1 - cs) * (1 - cs);
    // hσ stalls the rank-one path while the step size is still growing fast (first generations).
    const hsig = psNorm / Math.sqrt(1 - this.psDecay) / this.chiN < 1.4 + 2 / (n + 1) ? 1 : 0;
    const pcGain = hsig * Math.sqrt(cc * (2 - cc) * this.mueff);
    for (let i = 0; i < n; i++) this.pc[i] = (1 - cc) * this.pc[i] + pcGain * yw[i];
    const a = 1 - this.c1 - this.cmu + (1 - hsig) * this.c1 * cc * (2 - cc);
    this.cov.update(a, this.c1, this.pc, this.cmu, ys, w);
    // σ²·C is the distribution; how the scale is split between them is free. Keeping C's mean
    // variance at 1 (pycma's CMA_const_trace) stops C from shrinking while σ grows without
    // bound, which happens in narrow valleys. The steps' whitened lengths are unchanged by it.
    const k = this.cov.normalise();
    for (let i = 0; i < n; i++) this.pc[i] /= k;

    // At most ×e per generation: one wild generation cannot throw σ off by orders of magnitude.
    const s = this.sigma * k * exp(Math.min(1, (cs / this.damps) * (psNorm / this.chiN - 1)));
    this.sigma = Math.min(SIGMA_MAX, Math.max(SIGMA_MIN, s));
  }
}
