/**
 * What the fitness chart shows, without a DOM: the generations' best / mean / min as columns
 * (the aligned arrays the chart library draws), the y range, the hover read-out and the text
 * alternative, and which generation a position on the x axis means. The view (src/app/chart.ts)
 * only draws these, so everything here is tested in Node.
 */
import type { GenerationStats } from '../../core/search/types.ts';
import { formatFitness } from './format.ts';

export const SERIES = [
  { key: 'best', label: 'best', color: '#3ddc84' },
  { key: 'mean', label: 'mean', color: '#7aa7ff' },
  { key: 'min', label: 'min', color: '#ff8a65' },
] as const;

/** A "nice" upper bound of the y axis: fitness lives in [0, 1]; zoom in while it is small. */
export function yMax(maxValue: number): number {
  // Quarters of these are round numbers, so the grid lines get short labels.
  for (const m of [0.02, 0.04, 0.08, 0.2, 0.4, 0.6, 0.8, 1]) if (maxValue <= m) return m;
  return Math.ceil(maxValue);
}

/** The y range for the values in view: from 0 (or below, for a negative value) to a nice bound above the largest. */
export function yRange(min: number | null, max: number | null): [number, number] {
  const lo = min !== null && Number.isFinite(min) && min < 0 ? min : 0;
  const hi = max !== null && Number.isFinite(max) ? yMax(max) : 1;
  return [lo, hi > lo ? hi : lo + 1];
}

/** The x range of the whole run: generations 0..n-1 (at least one unit wide, so one point sits at the left). */
export function xRange(points: number): [number, number] {
  return [0, Math.max(1, points - 1)];
}

/** The generations' statistics, in order, as the chart's columns. */
export class FitnessSeries {
  readonly stats: GenerationStats[] = [];
  private readonly x: number[] = [];
  private readonly best: number[] = [];
  private readonly mean: number[] = [];
  private readonly min: number[] = [];

  get length(): number {
    return this.stats.length;
  }

  clear(): void {
    this.stats.length = this.x.length = this.best.length = this.mean.length = this.min.length = 0;
  }

  push(s: GenerationStats): void {
    this.x.push(this.stats.length);
    this.stats.push(s);
    this.best.push(s.best);
    this.mean.push(s.mean);
    this.min.push(s.min);
  }

  /** [generation, best, mean, min]: the same arrays every time (the chart reads them in place). */
  columns(): [number[], number[], number[], number[]] {
    return [this.x, this.best, this.mean, this.min];
  }

  /** The generation nearest to x on the axis (null without generations or outside the run). */
  generationAt(x: number): number | null {
    const n = this.stats.length;
    if (n === 0 || !Number.isFinite(x)) return null;
    const g = Math.round(x);
    return g < 0 || g >= n ? null : g;
  }
}

/** "generation 3 · best 0.4123 · mean 0.2001 · min 0.0000", or what the chart is waiting for. */
export function readout(series: FitnessSeries, generation: number | null): string {
  if (series.length === 0) return 'Fitness per generation appears here once a generation completes.';
  const g = generation ?? series.length - 1;
  const s = series.stats[g];
  if (!s) return '';
  return `generation ${g} · best ${formatFitness(s.best)} · mean ${formatFitness(s.mean)} · min ${formatFitness(s.min)}`;
}

/** The text alternative of the whole chart: how far the run is and where the best stands (for the aria-live region). */
export function summary(series: FitnessSeries): string {
  const n = series.length;
  if (n === 0) return 'No generation completed yet.';
  const last = series.stats[n - 1];
  let best = 0;
  for (let g = 1; g < n; g++) if (series.stats[g].best > series.stats[best].best) best = g;
  return (
    `${n} generation${n === 1 ? '' : 's'}. Latest, generation ${n - 1}: best ${formatFitness(last.best)}, mean ${formatFitness(last.mean)}, min ${formatFitness(last.min)}. ` +
    `Best so far ${formatFitness(series.stats[best].best)}, in generation ${best}.`
  );
}

/** The generation a keyboard step lands on: arrows by one, Home / End to the ends; null: not a step key. */
export function keyStep(key: string, current: number | null, points: number): number | null {
  if (points === 0) return null;
  const last = points - 1;
  const at = current ?? last;
  switch (key) {
    case 'ArrowLeft':
      return Math.max(0, at - 1);
    case 'ArrowRight':
      return Math.min(last, at + 1);
    case 'Home':
      return 0;
    case 'End':
      return last;
    default:
      return null;
  }
}

/**
 * One click opens a generation and a double click resets the zoom, on the same surface: a click
 * waits this long for a second one before it counts (the browser's double-click interval is
 * 500 ms at most; most pairs come within 300 ms).
 */
export const CLICK_WAIT_MS = 300;
