/**
 * Progress on stderr (stdout carries only the result, so `$(npm run headless ...)` stays usable).
 * On a terminal one line is redrawn in place; otherwise (logs, CI, --quiet) one plain line per
 * generation, so a log file is not flooded with carriage returns.
 * Clocks here only feed the display: nothing measured reaches the run.
 */
import type { Progress } from '../core/search/driver.ts';
import type { GenerationRecord } from '../core/search/types.ts';

export interface ProgressSink {
  write(s: string): unknown;
}

export interface ProgressOptions {
  /** Redraw one line in place (a terminal, not --quiet). */
  live: boolean;
  /** The run's maximum generation count. */
  generations: number;
  /** Episodes a bred generation simulates (population minus elites); the first has no elites. */
  perGeneration: number;
  firstGeneration: number;
  population: number;
  /** Best fitness of the generations already in the file (a resumed run), if any. */
  runBest?: number;
  /** Appended to every line, e.g. the machines and workers of a farm. */
  extra?: () => string;
  now?: () => number;
}

const REDRAW_MS = 100;

export class ProgressDisplay {
  private readonly start: number;
  private simulated = 0;
  private lastDraw = -Infinity;
  private current: Progress | null = null;
  private last: GenerationRecord | null = null;
  private runBest = -Infinity;
  private drawn = false;
  private readonly now: () => number;

  constructor(
    private readonly out: ProgressSink,
    private readonly opts: ProgressOptions,
  ) {
    this.now = opts.now ?? (() => performance.now());
    this.start = this.now();
    this.runBest = opts.runBest ?? -Infinity;
  }

  /** From runEvolution's onProgress: one call per finished episode. */
  update(p: Progress): void {
    if (p.candidate !== undefined) this.simulated++;
    this.current = p;
    if (!this.opts.live) return;
    const t = this.now();
    if (t - this.lastDraw < REDRAW_MS && p.done < p.total) return;
    this.lastDraw = t;
    this.draw(this.liveLine());
  }

  /** After a generation is recorded (and written). */
  generation(rec: GenerationRecord): void {
    this.last = rec;
    if (rec.stats.best > this.runBest) this.runBest = rec.stats.best;
    this.current = null;
    if (this.opts.live) this.draw(this.liveLine());
    else this.out.write(this.plainLine(rec) + '\n');
  }

  /** Ends the live line so whatever follows starts on a fresh line. */
  end(): void {
    if (this.drawn) this.out.write('\n');
    this.drawn = false;
  }

  /** Episodes per second since the display started. */
  rate(): number {
    const s = (this.now() - this.start) / 1000;
    return s > 0 ? this.simulated / s : 0;
  }

  private draw(line: string): void {
    // A terminal of unknown size reports 0 columns: do not cut then. A line longer than the
    // terminal would wrap, and \r would only return to its last row.
    const columns = (this.out as { columns?: number }).columns ?? 0;
    const width = columns > 0 ? columns - 1 : Infinity;
    this.out.write(`\r\x1b[2K${line.length > width ? line.slice(0, width) : line}`);
    this.drawn = true;
  }

  private eta(): string {
    const rate = this.rate();
    if (!(rate > 0)) return '--';
    const gen = this.current?.generation ?? (this.last ? this.last.index + 1 : this.opts.firstGeneration);
    const inFlight = this.current ? this.current.total - this.current.done : 0;
    const after = Math.max(0, this.opts.generations - gen - (this.current ? 1 : 0));
    return duration((inFlight + after * this.opts.perGeneration) / rate);
  }

  private liveLine(): string {
    const N = this.opts.generations;
    const parts: string[] = [];
    // Short enough for an 80-column terminal: generation, episodes done, last generation's best/mean.
    if (this.current) parts.push(`gen ${this.current.generation + 1}/${N} ${this.current.done}/${this.current.total}`);
    else if (this.last) parts.push(`gen ${this.last.index + 1}/${N} done`);
    if (this.last) parts.push(`best ${fmt(this.last.stats.best)} mean ${fmt(this.last.stats.mean)}`);
    parts.push(`${this.rate().toFixed(1)} eval/s`, `ETA ${this.eta()}`);
    if (this.opts.extra) parts.push(this.opts.extra());
    return parts.join(' | ');
  }

  private plainLine(rec: GenerationRecord): string {
    const elapsed = duration((this.now() - this.start) / 1000);
    return (
      `generation ${rec.index + 1}/${this.opts.generations}: best ${fmt(rec.stats.best)} mean ${fmt(rec.stats.mean)} run best ${fmt(this.runBest)}` +
      ` | ${rec.evaluated} simulated, ${rec.reused} reused | ${this.rate().toFixed(1)} eval/s | elapsed ${elapsed} | ETA ${this.eta()}` +
      (this.opts.extra ? ` | ${this.opts.extra()}` : '')
    );
  }
}

function fmt(x: number): string {
  return x.toFixed(4);
}

export function duration(seconds: number): string {
  if (!Number.isFinite(seconds)) return '--';
  const s = Math.round(seconds);
  const h = Math.floor(s / 3600),
    m = Math.floor((s % 3600) / 60),
    r = s % 60;
  const two = (n: number) => String(n).padStart(2, '0');
  return h > 0 ? `${h}:${two(m)}:${two(r)}` : `${m}:${two(r)}`;
}
