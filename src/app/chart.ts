/**
 * Best / mean / min fitness per generation on a plain <canvas> (thesis figures 23-24). A chart
 * library would be most of the page's weight for three polylines. Redrawn only when a
 * generation completes or the canvas is resized, never per frame.
 *
 * `data-points` on the canvas carries the number of generations drawn (a stable hook for tests).
 */
import type { GenerationStats } from '../core/search/types.ts';

export const SERIES = [
  { key: 'best', label: 'best', color: '#3ddc84' },
  { key: 'mean', label: 'mean', color: '#7aa7ff' },
  { key: 'min', label: 'min', color: '#ff8a65' },
] as const;

/** A "nice" upper bound of the y axis: fitness lives in [0, 1]; zoom in while it is small. */
export function yMax(maxValue: number): number {
  // Quarters of these are round numbers, so the four grid lines get short labels.
  for (const m of [0.02, 0.04, 0.08, 0.2, 0.4, 0.6, 0.8, 1]) if (maxValue <= m) return m;
  return Math.ceil(maxValue);
}

export class FitnessChart {
  private best: number[] = [];
  private mean: number[] = [];
  private min: number[] = [];
  private readonly ctx: CanvasRenderingContext2D;

  constructor(private readonly canvas: HTMLCanvasElement) {
    const ctx = canvas.getContext('2d');
    if (!ctx) throw new Error('2D canvas not available for the fitness chart');
    this.ctx = ctx;
    new ResizeObserver(() => this.draw()).observe(canvas);
    this.draw();
  }

  clear(): void {
    this.best.length = this.mean.length = this.min.length = 0;
    this.draw();
  }

  push(s: GenerationStats): void {
    this.best.push(s.best);
    this.mean.push(s.mean);
    this.min.push(s.min);
    this.draw();
  }

  get points(): number { return this.best.length; }

  draw(): void {
    const { canvas, ctx } = this;
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, canvas.clientWidth), h = Math.max(1, canvas.clientHeight);
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    canvas.dataset.points = String(this.best.length);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, w, h);

    const padL = 36, padR = 8, padT = 18, padB = 20;
    const pw = w - padL - padR, ph = h - padT - padB;
    const n = this.best.length;
    let top = 0;
    for (const v of this.best) if (v > top) top = v;
    const ymax = yMax(top);
    const xOf = (i: number) => padL + (n <= 1 ? 0 : (i / (n - 1)) * pw);
    const yOf = (v: number) => padT + ph - (Math.max(0, Math.min(v, ymax)) / ymax) * ph;

    // Axes and grid.
    ctx.font = '10px system-ui, sans-serif';
    ctx.fillStyle = '#8b95a7';
    ctx.strokeStyle = 'rgba(255,255,255,0.08)';
    ctx.lineWidth = 1;
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (let k = 0; k <= 4; k++) {
      const v = (ymax * k) / 4, y = yOf(v);
      ctx.beginPath(); ctx.moveTo(padL, y); ctx.lineTo(padL + pw, y); ctx.stroke();
      ctx.fillText(v.toFixed(ymax < 0.2 ? 3 : 2), padL - 4, y);
    }
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    // Generation indices as in run files and the runs list (0-based).
    if (n > 0) {
      ctx.textAlign = 'left';
      ctx.fillText('0', xOf(0), padT + ph + 4);
      ctx.textAlign = 'center';
      if (n > 1) ctx.fillText(String(n - 1), xOf(n - 1), padT + ph + 4);
    }
    ctx.fillText('generation', padL + pw / 2, padT + ph + 4);

    // Legend.
    ctx.textAlign = 'left';
    let lx = padL;
    for (const s of SERIES) {
      ctx.fillStyle = s.color;
      ctx.fillRect(lx, 5, 10, 3);
      ctx.fillStyle = '#c9d1dd';
      ctx.fillText(s.label, lx + 13, 1);
      lx += 16 + ctx.measureText(s.label).width + 10;
    }

    if (n === 0) {
      ctx.fillStyle = '#8b95a7';
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText('press Evolve: fitness per generation appears here', padL + pw / 2, padT + ph / 2);
      return;
    }
    const data = { best: this.best, mean: this.mean, min: this.min };
    for (const s of SERIES) {
      const ys = data[s.key];
      ctx.strokeStyle = s.color;
      ctx.fillStyle = s.color;
      ctx.lineWidth = s.key === 'best' ? 2 : 1.5;
      ctx.beginPath();
      for (let i = 0; i < n; i++) {
        const x = xOf(i), y = yOf(ys[i]);
        if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
      }
      ctx.stroke();
      // Dots while there are few generations, so a single point is visible.
      if (n <= 40) for (let i = 0; i < n; i++) { ctx.beginPath(); ctx.arc(xOf(i), yOf(ys[i]), 2, 0, Math.PI * 2); ctx.fill(); }
    }
  }
}
