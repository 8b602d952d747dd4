/**
 * Best / mean / min fitness per generation (thesis figures 23-24), drawn by uPlot (about 50 kB
 * minified: a canvas chart with hover, drag-to-zoom and a cursor, without a framework). Hover a
 * generation to read its values; drag across generations to zoom in, double-click to see the
 * whole run again; click a generation to open its best candidate's replay (`onPick`). With the
 * keyboard: focus the chart, arrows (Home / End) pick a generation, Enter opens it, Escape
 * resets the zoom. Redrawn only when a generation completes or the chart is resized.
 *
 * The data, ranges and read-outs are model/fitness-series.ts (tested in Node); this is the
 * view. Stable hooks for tests on the container: `data-points` (generations drawn),
 * `data-zoomed`, `data-hover` (the generation the read-out shows, '' for the latest).
 */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { GenerationStats } from '../core/search/types.ts';
import {
  CLICK_WAIT_MS,
  FitnessSeries,
  keyStep,
  readout,
  SERIES,
  summary,
  xRange,
  yRange,
} from './model/fitness-series.ts';

export { SERIES, yMax } from './model/fitness-series.ts';

export interface FitnessChartOptions {
  /** A generation was clicked (or chosen with Enter): open the replay of its best candidate. */
  onPick?(generation: number, bestIndex: number): void;
}

const AXIS = {
  stroke: '#8b95a7',
  grid: { stroke: 'rgba(255,255,255,0.08)', width: 1 },
  ticks: { stroke: 'rgba(255,255,255,0.12)', width: 1, size: 4 },
  font: '10px system-ui, sans-serif',
};

export class FitnessChart {
  private readonly series = new FitnessSeries();
  private readonly plot: uPlot;
  private readonly readoutEl: HTMLElement;
  private readonly live: HTMLElement;
  private zoomed = false;
  /** The generation under the pointer or chosen with the keys (null: none, the read-out shows the latest). */
  private hovered: number | null = null;
  private pendingClick: ReturnType<typeof setTimeout> | null = null;

  constructor(
    private readonly el: HTMLElement,
    private readonly opts: FitnessChartOptions = {},
  ) {
    const doc = el.ownerDocument;
    el.classList.add('fitness-chart');
    el.tabIndex = 0;
    el.setAttribute('role', 'group');
    el.setAttribute('aria-roledescription', 'chart');
    el.setAttribute(
      'aria-label',
      `Best, mean and minimum fitness per generation.${opts.onPick ? ' Arrow keys pick a generation, Enter replays its best candidate,' : ' Arrow keys pick a generation,'} Escape shows the whole run.`,
    );
    el.title = opts.onPick
      ? "Hover for a generation's values, drag to zoom, double-click to see the whole run, click to replay that generation's best"
      : "Hover for a generation's values, drag to zoom, double-click to see the whole run";
    this.readoutEl = doc.createElement('p');
    this.readoutEl.className = 'chart-readout';
    this.readoutEl.dataset.testid = 'chart-readout';
    const legend = doc.createElement('span');
    legend.className = 'chart-legend';
    legend.setAttribute('aria-hidden', 'true');
    for (const s of SERIES) {
      const k = doc.createElement('span');
      k.className = 'chart-key';
      k.style.setProperty('--key', s.color);
      k.textContent = s.label;
      legend.append(k);
    }
    const head = doc.createElement('div');
    head.className = 'chart-head';
    head.append(legend, this.readoutEl);
    const plotEl = doc.createElement('div');
    plotEl.className = 'chart-plot';
    // The text alternative: the latest figures, announced when a generation completes (not on hover).
    this.live = doc.createElement('p');
    this.live.className = 'visually-hidden';
    this.live.setAttribute('aria-live', 'polite');
    this.live.dataset.testid = 'chart-summary';
    el.replaceChildren(head, plotEl, this.live);

    const { width, height } = this.size(head);
    this.plot = new uPlot(
      {
        width,
        height,
        legend: { show: false },
        cursor: { drag: { x: true, y: false, setScale: true }, points: { size: 6 } },
        scales: {
          x: { time: false, range: (_u, lo, hi) => (lo === hi ? [lo, lo + 1] : [lo, hi]) },
          y: { range: (_u, lo, hi) => yRange(lo, hi) },
        },
        axes: [
          {
            ...AXIS,
            label: 'generation',
            labelSize: 14,
            labelFont: AXIS.font,
            size: 22,
            incrs: [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000],
          },
          { ...AXIS, size: 38, values: (_u, ticks) => ticks.map((v) => v.toFixed(2)) },
        ],
        series: [
          { label: 'generation' },
          ...SERIES.map((s) => ({
            label: s.label,
            stroke: s.color,
            width: s.key === 'best' ? 2 : 1.5,
            points: { show: (u: uPlot) => u.data[0].length <= 40, size: 4, fill: s.color },
          })),
        ],
        hooks: {
          setCursor: [(u) => this.setHovered(u.cursor.idx ?? null)],
          setScale: [
            (u, key) => {
              if (key === 'x') this.setZoomed(u);
            },
          ],
        },
      },
      this.series.columns(),
      plotEl,
    );

    this.bindPointer();
    this.bindKeys();
    new ResizeObserver(() => this.resize(head)).observe(el);
    this.render();
  }

  /** Generations drawn. */
  get points(): number {
    return this.series.length;
  }

  clear(): void {
    this.series.clear();
    this.zoomed = false;
    this.hovered = null;
    this.plot.setData(this.series.columns(), true);
    this.render();
  }

  push(s: GenerationStats): void {
    this.series.push(s);
    // A zoomed view stays where the person put it; otherwise the x axis grows with the run.
    this.plot.setData(this.series.columns(), !this.zoomed);
    this.render();
  }

  /** The plot area's size: the container's width, its height less the read-out line. */
  private size(head: HTMLElement): { width: number; height: number } {
    const width = Math.max(120, this.el.clientWidth - 2);
    const height = Math.max(80, (this.el.clientHeight || 170) - head.offsetHeight - 4);
    return { width, height };
  }

  private resize(head: HTMLElement): void {
    if (this.el.clientWidth === 0) return; // hidden: keep the last size
    const s = this.size(head);
    if (s.width !== this.plot.width || s.height !== this.plot.height) this.plot.setSize(s);
  }

  private setHovered(g: number | null): void {
    const gen = g === null ? null : this.series.generationAt(g);
    if (gen === this.hovered) return;
    this.hovered = gen;
    this.render();
  }

  private setZoomed(u: uPlot): void {
    const [lo, hi] = xRange(this.series.length);
    const x = u.scales.x;
    this.zoomed = this.series.length > 1 && x.min != null && x.max != null && (x.min > lo + 1e-9 || x.max < hi - 1e-9);
    this.el.dataset.zoomed = String(this.zoomed);
  }

  /** The whole run again (double-click, Escape). */
  private resetZoom(): void {
    const [lo, hi] = xRange(this.series.length);
    this.plot.setScale('x', { min: lo, max: hi });
  }

  private render(): void {
    this.el.dataset.points = String(this.series.length);
    this.el.dataset.zoomed = String(this.zoomed);
    this.el.dataset.hover = this.hovered === null ? '' : String(this.hovered);
    this.readoutEl.textContent = readout(this.series, this.hovered);
    const text = summary(this.series);
    if (this.live.textContent !== text) this.live.textContent = text;
  }

  private pick(g: number | null): void {
    if (g === null || !this.opts.onPick) return;
    const s = this.series.stats[g];
    if (s) this.opts.onPick(g, s.bestIndex);
  }

  /**
   * uPlot swallows the click that ends a drag (it zoomed); a plain click picks the generation under
   * the pointer once no second click follows, so a double-click only resets the zoom.
   */
  private bindPointer(): void {
    const over = this.plot.over;
    const cancel = () => {
      if (this.pendingClick !== null) clearTimeout(this.pendingClick);
      this.pendingClick = null;
    };
    over.addEventListener('click', (e) => {
      cancel();
      if (e.detail > 1) return;
      const g = this.hovered;
      this.pendingClick = setTimeout(() => {
        this.pendingClick = null;
        this.pick(g);
      }, CLICK_WAIT_MS);
    });
    over.addEventListener('dblclick', () => {
      cancel();
      this.resetZoom();
    });
  }

  private bindKeys(): void {
    this.el.addEventListener('keydown', (e) => {
      if (e.key === 'Enter' || e.key === ' ') {
        if (this.series.length === 0) return;
        e.preventDefault();
        this.pick(this.hovered ?? this.series.length - 1);
        return;
      }
      if (e.key === 'Escape') {
        if (this.zoomed) {
          e.preventDefault();
          this.resetZoom();
        }
        return;
      }
      const g = keyStep(e.key, this.hovered, this.series.length);
      if (g === null) return;
      e.preventDefault();
      // Move uPlot's own cursor there, so the marker and the read-out agree with the pointer's.
      const u = this.plot;
      const left = u.valToPos(g, 'x');
      if (left < 0 || left > u.over.clientWidth) this.resetZoom();
      u.setCursor({ left: u.valToPos(g, 'x'), top: u.valToPos(this.series.stats[g].best, 'y') });
      this.setHovered(g);
    });
    this.el.addEventListener('blur', () => {
      // A keyboard choice ends with the focus; the pointer sets its own on the next move.
      if (!this.el.matches(':hover')) this.setHovered(null);
    });
  }
}
