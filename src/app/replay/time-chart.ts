/**
 * Curves over an episode's time with a cursor at the moment on screen. The curves are drawn once
 * per replay into an offscreen canvas; each frame only copies it and draws the cursor.
 */

export interface Curve {
  label: string;
  color: string;
  values: ArrayLike<number>;
  /** 'unit': plotted on the left [0, 1] axis; 'metres': scaled to the right axis. */
  axis: 'unit' | 'metres';
}

const PAD_L = 30,
  PAD_R = 34,
  PAD_T = 18,
  PAD_B = 18;

export class TimeChart {
  private readonly ctx: CanvasRenderingContext2D;
  private readonly base: HTMLCanvasElement;
  private duration = 1;
  private cursor = -1;

  constructor(private readonly canvas: HTMLCanvasElement) {
    const ctx = canvas.getContext('2d');
    if (!ctx) throw new Error('2D canvas not available for the replay chart');
    this.ctx = ctx;
    this.base = canvas.ownerDocument.createElement('canvas');
  }

  /** Draws `curves` sampled at `time` (seconds). */
  setData(time: ArrayLike<number>, curves: Curve[]): void {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, this.canvas.clientWidth),
      h = Math.max(1, this.canvas.clientHeight);
    for (const c of [this.canvas, this.base]) {
      c.width = Math.round(w * dpr);
      c.height = Math.round(h * dpr);
    }
    const ctx = this.base.getContext('2d')!;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, w, h);
    const n = time.length;
    this.duration = n > 1 ? time[n - 1] : 1;
    const pw = w - PAD_L - PAD_R,
      ph = h - PAD_T - PAD_B;
    let mMax = 0;
    for (const c of curves)
      if (c.axis === 'metres') for (let i = 0; i < c.values.length; i++) mMax = Math.max(mMax, c.values[i]);
    mMax = mMax > 0 ? Math.ceil(mMax) : 1;
    const x = (t: number) => PAD_L + (t / this.duration) * pw;
    const y = (v: number, axis: Curve['axis']) =>
      PAD_T + ph - Math.max(0, Math.min(1, axis === 'unit' ? v : v / mMax)) * ph;

    ctx.font = '10px system-ui, sans-serif';
    ctx.strokeStyle = 'rgba(255,255,255,0.08)';
    ctx.fillStyle = '#8b95a7';
    ctx.lineWidth = 1;
    ctx.textBaseline = 'middle';
    for (let k = 0; k <= 4; k++) {
      const yy = PAD_T + ph - (k / 4) * ph;
      ctx.beginPath();
      ctx.moveTo(PAD_L, yy);
      ctx.lineTo(PAD_L + pw, yy);
      ctx.stroke();
      ctx.textAlign = 'right';
      ctx.fillText((k / 4).toFixed(2), PAD_L - 3, yy);
      ctx.textAlign = 'left';
      ctx.fillText(`${((mMax * k) / 4).toFixed(1)}m`, PAD_L + pw + 3, yy);
    }
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    ctx.fillText(`${this.duration.toFixed(1)} s`, PAD_L + pw - 10, PAD_T + ph + 4);
    ctx.fillText('0 s', PAD_L + 6, PAD_T + ph + 4);

    ctx.textAlign = 'left';
    let lx = PAD_L;
    for (const c of curves) {
      ctx.fillStyle = c.color;
      ctx.fillRect(lx, 5, 10, 3);
      ctx.fillStyle = '#c9d1dd';
      ctx.fillText(c.label, lx + 13, 1);
      lx += 24 + ctx.measureText(c.label).width;
      ctx.strokeStyle = c.color;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      const m = Math.min(n, c.values.length);
      for (let i = 0; i < m; i++) {
        const px = x(time[i]),
          py = y(c.values[i], c.axis);
        if (i === 0) ctx.moveTo(px, py);
        else ctx.lineTo(px, py);
      }
      ctx.stroke();
    }
    this.cursor = -1;
    this.draw(0);
  }

  /** Copies the curves and draws the cursor at `t` seconds (skipped if it has not moved). */
  draw(t: number): void {
    const { canvas, ctx } = this;
    const w = canvas.width,
      h = canvas.height;
    const dpr = window.devicePixelRatio || 1;
    const px = Math.round((PAD_L + (Math.min(t, this.duration) / this.duration) * (w / dpr - PAD_L - PAD_R)) * dpr);
    if (px === this.cursor) return;
    this.cursor = px;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, w, h);
    ctx.drawImage(this.base, 0, 0);
    ctx.strokeStyle = 'rgba(255,255,255,0.7)';
    ctx.lineWidth = dpr;
    ctx.beginPath();
    ctx.moveTo(px + 0.5, PAD_T * dpr);
    ctx.lineTo(px + 0.5, h - PAD_B * dpr);
    ctx.stroke();
  }
}
