/**
 * Evaluations per second and time left, for the status line. Pure; the caller passes the clock
 * (performance.now in the page), which keeps this testable and off any simulation path.
 */

/**
 * Evaluations per second while the workers are busy: episodes of the last few generations
 * divided by the time from each generation's start to its last result. Time spent replaying a
 * paced generation after its simulations are done is not counted, so the figure is the pool's
 * throughput, comparable between 1x and Max.
 */
export class RateMeter {
  private history: Array<{ count: number; ms: number }> = [];
  private start = NaN;
  private count = 0;
  private lastAt = NaN;
  constructor(private readonly keep = 5) {}

  reset(): void {
    this.history.length = 0;
    this.start = NaN;
    this.count = 0;
    this.lastAt = NaN;
  }

  /** A generation's simulations begin at `nowMs`. */
  startGeneration(nowMs: number): void {
    this.close();
    this.start = nowMs;
  }

  /** One evaluation finished at `nowMs`. */
  tick(nowMs: number): void {
    if (!Number.isFinite(this.start)) this.start = nowMs;
    this.count++;
    this.lastAt = nowMs;
  }

  /** Evaluations per second; 0 before any result. */
  rate(): number {
    let count = 0,
      ms = 0;
    for (const h of this.history) {
      count += h.count;
      ms += h.ms;
    }
    if (this.count > 0) {
      count += this.count;
      ms += this.lastAt - this.start;
    }
    return count > 0 && ms > 0 ? (count * 1000) / ms : 0;
  }

  private close(): void {
    if (this.count > 0) {
      this.history.push({ count: this.count, ms: this.lastAt - this.start });
      if (this.history.length > this.keep) this.history.shift();
    }
    this.count = 0;
    this.start = NaN;
    this.lastAt = NaN;
  }
}

/** Mean wall time of recent generations, to estimate the time left. */
export class GenerationTimer {
  private durations: number[] = [];
  private startedAt = NaN;
  constructor(private readonly keep = 5) {}

  reset(): void {
    this.durations.length = 0;
    this.startedAt = NaN;
  }
  start(nowMs: number): void {
    this.startedAt = nowMs;
  }
  end(nowMs: number): void {
    if (Number.isFinite(this.startedAt)) {
      this.durations.push(nowMs - this.startedAt);
      if (this.durations.length > this.keep) this.durations.shift();
    }
    this.startedAt = nowMs;
  }

  /** Milliseconds for `remaining` more generations, or NaN before the first one finished. */
  eta(remaining: number): number {
    if (this.durations.length === 0) return NaN;
    let s = 0;
    for (const d of this.durations) s += d;
    return (s / this.durations.length) * remaining;
  }
}

export function formatDuration(ms: number): string {
  if (!Number.isFinite(ms) || ms < 0) return '—';
  // Words, not "19:29": a status line's "ETA 19:29" reads as a time of day.
  const s = Math.round(ms / 1000);
  const h = Math.floor(s / 3600),
    m = Math.floor((s % 3600) / 60),
    sec = s % 60;
  if (h > 0) return `${h} h ${String(m).padStart(2, '0')} min`;
  if (m > 0) return `${m} min ${String(sec).padStart(2, '0')} s`;
  return `${sec} s`;
}
