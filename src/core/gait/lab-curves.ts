/** The gait lab's cycle curves: a series resampled over a cycle, their mean and SD against the norms, and the statistics on them. */
import { CYCLE_POINTS, type GaitCurveName, type GaitLabCurve } from './lab-schema.ts';
import type { Side } from './lab-series.ts';
import { NORM_CURVES, NORMS } from './norms.ts';

/** One foot's heel strike to its next, as frames. */
export interface Cycle {
  side: Side;
  from: number;
  to: number;
}

/** A series' value at fractional frame x (linear between frames). */
function at(a: Float64Array, x: number): number {
  const i = Math.floor(x),
    t = x - i;
  return i + 1 < a.length ? a[i] + t * (a[i + 1] - a[i]) : a[Math.min(i, a.length - 1)];
}

/** The cycle's CYCLE_POINTS samples of a series. */
export function resample(a: Float64Array, c: Cycle): number[] {
  const out: number[] = [];
  for (let i = 0; i < CYCLE_POINTS; i++) out.push(at(a, c.from + ((c.to - c.from) * i) / (CYCLE_POINTS - 1)));
  return out;
}

function meanSd(rows: number[][]): { mean: number[]; sd: number[] } {
  const mean: number[] = [],
    sd: number[] = [];
  for (let i = 0; i < CYCLE_POINTS; i++) {
    let s = 0;
    for (const r of rows) s += r[i];
    const m = rows.length > 0 ? s / rows.length : 0;
    let v = 0;
    for (const r of rows) v += (r[i] - m) * (r[i] - m);
    mean.push(m);
    sd.push(rows.length > 1 ? Math.sqrt(v / (rows.length - 1)) : 0);
  }
  return { mean, sd };
}

/** RMS of a - b over the cycle's points. */
export function rmsBetween(a: readonly number[], b: readonly number[]): number {
  let s = 0;
  for (let i = 0; i < a.length; i++) s += (a[i] - b[i]) * (a[i] - b[i]);
  return a.length > 0 ? Math.sqrt(s / a.length) : 0;
}

/** Pearson correlation of two curves; null when either is flat. */
export function correlation(a: readonly number[], b: readonly number[]): number | null {
  const n = a.length;
  let ma = 0,
    mb = 0;
  for (let i = 0; i < n; i++) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  let sab = 0,
    saa = 0,
    sbb = 0;
  for (let i = 0; i < n; i++) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 1e-12 && sbb > 1e-12 ? sab / Math.sqrt(saa * sbb) : null;
}

export function curveOf(name: GaitCurveName, rows: number[][]): GaitLabCurve {
  const { mean, sd } = meanSd(rows);
  let min = Infinity,
    max = -Infinity;
  for (const v of mean) {
    min = Math.min(min, v);
    max = Math.max(max, v);
  }
  if (mean.length === 0 || rows.length === 0) min = max = 0;
  const norm = NORM_CURVES[name],
    band = NORMS[name].sd;
  let inside = 0;
  for (let i = 0; i < CYCLE_POINTS; i++) if (Math.abs(mean[i] - norm[i]) <= band) inside++;
  return {
    name,
    mean,
    sd,
    min,
    max,
    range: max - min,
    rmsFromNorm: rows.length > 0 ? rmsBetween(mean, norm) : null,
    withinBand: rows.length > 0 ? inside / CYCLE_POINTS : null,
  };
}

/** The q-quantile (0-1) of values, by sorting a copy (nearest rank). */
export function quantile(values: number[], q: number): number {
  if (values.length === 0) return 0;
  const s = [...values].sort((x, y) => x - y);
  return s[Math.min(s.length - 1, Math.max(0, Math.ceil(q * s.length) - 1))];
}
