/**
 * The Gait panel: the gait lab (core/gait/lab.ts) of a replayed or watched candidate. Per joint,
 * the walker's mean curve over the gait cycle (heel strike to heel strike, 0-100 %) drawn by
 * uPlot over the human normative band (mean ± 1 SD, core/gait/norms.ts) and its mean as a dashed
 * line; beside them the figures (speed, cadence, step length, shares, clearance, trunk,
 * shoulder, cost of transport) against human ones. One column of charts on a phone.
 */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import './gait.css';
import { labRows } from '../../core/gait/format.ts';
import { labOfRecording, type LabRecording } from '../../core/gait/judged.ts';
import { CYCLE_POINTS, type GaitCurveName, type GaitLab } from '../../core/gait/lab-schema.ts';
import { NORM_CURVES, NORMS, NORMS_SOURCE } from '../../core/gait/norms.ts';
import type { TaskConfig } from '../../core/task.ts';

/** The charts, in order, with their titles. */
const CHARTS: readonly { name: GaitCurveName; title: string }[] = [
  { name: 'hip', title: 'Hip flexion' },
  { name: 'knee', title: 'Knee flexion' },
  { name: 'ankle', title: 'Ankle dorsiflexion' },
  { name: 'trunkLean', title: 'Trunk lean' },
  { name: 'shoulder', title: 'Shoulder flexion' },
];

const X = Array.from({ length: CYCLE_POINTS }, (_, i) => (100 * i) / (CYCLE_POINTS - 1));
const WALKER = '#3ddc84';
const HUMAN = '#8b95a7';

function el<K extends keyof HTMLElementTagNameMap>(
  doc: Document,
  tag: K,
  props: Record<string, string> = {},
  ...children: (Node | string)[]
): HTMLElementTagNameMap[K] {
  const e = doc.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
}

export class GaitPanel {
  readonly el: HTMLElement;
  private readonly charts: HTMLElement;
  private readonly figures: HTMLTableSectionElement;
  private readonly note: HTMLElement;
  private plots: uPlot[] = [];
  private lab: GaitLab | null = null;
  private readonly resize: ResizeObserver | null;

  constructor(private readonly doc: Document) {
    this.charts = el(doc, 'div', { class: 'gait-charts' });
    this.figures = el(doc, 'tbody');
    this.note = el(doc, 'p', { class: 'gait-note' });
    this.el = el(
      doc,
      'section',
      { class: 'gait-panel', 'data-testid': 'gait-panel', 'aria-label': 'Gait lab' },
      el(doc, 'h3', { text: 'Gait' }),
      el(
        doc,
        'p',
        { class: 'gait-legend' },
        el(doc, 'span', { class: 'gait-key gait-key-walker', text: 'this walker' }),
        ' ',
        el(doc, 'span', { class: 'gait-key gait-key-human', text: 'human mean ± 1 SD' }),
        ' · over the gait cycle, heel strike to heel strike (%)',
      ),
      el(
        doc,
        'div',
        { class: 'gait-body' },
        this.charts,
        el(
          doc,
          'table',
          { class: 'gait-figures', 'data-testid': 'gait-figures' },
          el(
            doc,
            'thead',
            {},
            el(
              doc,
              'tr',
              {},
              el(doc, 'th', { text: '' }),
              el(doc, 'th', { text: 'walker' }),
              el(doc, 'th', { text: 'human' }),
            ),
          ),
          this.figures,
        ),
      ),
      this.note,
    );
    this.el.hidden = true;
    // Charts follow the panel's width (a phone's column, a desktop side panel).
    this.resize = typeof ResizeObserver === 'undefined' ? null : new ResizeObserver(() => this.fit());
    this.resize?.observe(this.charts);
  }

  /** The figures shown (null: none). */
  get shown(): GaitLab | null {
    return this.lab;
  }

  clear(): void {
    for (const p of this.plots) p.destroy();
    this.plots = [];
    this.charts.replaceChildren();
    this.figures.replaceChildren();
    this.note.textContent = '';
    this.lab = null;
    this.el.hidden = true;
  }

  /** Shows the gait lab of a recording made on `task`. */
  show(task: TaskConfig, rec: LabRecording): void {
    this.clear();
    const lab = labOfRecording(task, rec);
    this.lab = lab;
    this.el.hidden = false;
    const doc = this.doc;
    this.figures.replaceChildren(
      ...labRows(lab).map((r) =>
        el(
          doc,
          'tr',
          {},
          el(doc, 'th', { text: r.label }),
          el(doc, 'td', { text: r.value }),
          el(doc, 'td', { text: r.human }),
        ),
      ),
    );
    this.note.textContent =
      lab.steadyCycles === 0
        ? 'No gait cycle found: the walker takes no two touchdowns of one foot.'
        : `${lab.steadyCycles} steady cycles (${lab.window.from.toFixed(1)}-${lab.window.to.toFixed(1)} s${lab.window.fell ? ', up to the fall' : ''}). Human curves: ${NORMS_SOURCE}.`;
    if (lab.steadyCycles === 0) return;
    const width = this.chartWidth();
    for (const c of CHARTS) {
      const curve = lab.curves.find((k) => k.name === c.name)!;
      const norm = NORM_CURVES[c.name],
        sd = NORMS[c.name].sd;
      const box = el(doc, 'figure', { class: 'gait-chart', 'data-testid': `gait-chart-${c.name}` });
      const rms = curve.rmsFromNorm === null ? '' : ` · RMS ${curve.rmsFromNorm.toFixed(1)}°`;
      box.append(el(doc, 'figcaption', { text: `${c.title} (°)${rms}` }));
      this.charts.append(box);
      const data: uPlot.AlignedData = [X, norm.map((m) => m + sd), norm.map((m) => m - sd), [...norm], curve.mean];
      this.plots.push(
        new uPlot(
          {
            width,
            height: 140,
            legend: { show: false },
            cursor: { show: false },
            scales: { x: { time: false, range: [0, 100] } },
            axes: [
              {
                stroke: HUMAN,
                grid: { stroke: 'rgba(255,255,255,0.06)' },
                size: 28,
                values: (_u, v) => v.map((x) => `${x}`),
              },
              { stroke: HUMAN, grid: { stroke: 'rgba(255,255,255,0.06)' }, size: 36 },
            ],
            series: [
              {},
              { label: 'human +1 SD', stroke: 'transparent', points: { show: false } },
              { label: 'human -1 SD', stroke: 'transparent', points: { show: false } },
              { label: 'human mean', stroke: HUMAN, width: 1, dash: [4, 4], points: { show: false } },
              { label: 'walker', stroke: WALKER, width: 2, points: { show: false } },
            ],
            bands: [{ series: [1, 2], fill: 'rgba(139,149,167,0.25)' }],
          },
          data,
          box,
        ),
      );
    }
  }

  private chartWidth(): number {
    const w = this.charts.clientWidth;
    // Two columns where there is room for them, one on a phone.
    const cols = w >= 520 ? 2 : 1;
    return Math.max(200, Math.floor((w > 0 ? w : 320) / cols) - 12);
  }

  private fit(): void {
    if (this.plots.length === 0) return;
    const width = this.chartWidth();
    for (const p of this.plots) if (p.width !== width) p.setSize({ width, height: 140 });
  }
}
