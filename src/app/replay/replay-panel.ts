/**
 * The replay's overlay, as DOM only: title and close button, the stage with its transport
 * (play / pause, restart, scrubber, time, speed, camera, Play live), and the side (pickers,
 * verdict badge, recorded against re-simulated fitness and hash, the scenario panel, the terms,
 * the gait report, the chart over time, notes). What the controls do is the view's (replay-view.ts).
 */
import type { RunFile } from '../../core/runfile/index.ts';
import { h } from '../ui/dom.ts';

export const SPEEDS = [0.25, 0.5, 1, 2, 4, 8];

export type BadgeState = 'pending' | 'reproduced' | 'diverged' | 'error';

export class ReplayPanel {
  readonly el: HTMLElement;
  readonly title: HTMLElement;
  readonly closeBtn: HTMLButtonElement;
  readonly genSelect: HTMLSelectElement;
  readonly candSelect: HTMLSelectElement;
  readonly prevBtn: HTMLButtonElement;
  readonly nextBtn: HTMLButtonElement;
  readonly playBtn: HTMLButtonElement;
  readonly restartBtn: HTMLButtonElement;
  readonly scrub: HTMLInputElement;
  readonly timeOut: HTMLElement;
  readonly speedSelect: HTMLSelectElement;
  readonly followBtn: HTMLButtonElement;
  readonly canvas: HTMLCanvasElement;
  readonly recordedOut: HTMLOutputElement;
  readonly replayedOut: HTMLOutputElement;
  readonly recordedHash: HTMLElement;
  readonly replayedHash: HTMLElement;
  readonly badge: HTMLElement;
  readonly termsBody: HTMLTableSectionElement;
  readonly gaitBody: HTMLTableSectionElement;
  readonly gaitTable: HTMLTableElement;
  readonly gaitHead: HTMLElement;
  readonly notes: HTMLElement;
  readonly chartCanvas: HTMLCanvasElement;
  readonly glLost: HTMLElement;
  readonly stageWrap: HTMLElement;
  /** A row under the title for the page's own tools (share, export). */
  readonly tools: HTMLElement;

  /** `extra`: the scenario panel's section (after the results) and Play live's button (in the transport). */
  constructor(
    private readonly doc: Document,
    extra: { scenarios: HTMLElement; playButton: HTMLElement | null },
  ) {
    this.title = this.make('h2', { class: 'replay-title' });
    this.closeBtn = this.make('button', {
      type: 'button',
      class: 'replay-close',
      title: 'Leave replay mode (Esc)',
      text: 'Close replay',
    });
    this.genSelect = this.make('select', { 'data-testid': 'replay-generation', 'aria-label': 'Generation' });
    this.candSelect = this.make('select', { 'data-testid': 'replay-candidate', 'aria-label': 'Candidate' });
    this.prevBtn = this.make('button', { type: 'button', title: 'Previous candidate (←)', text: '◀ prev' });
    this.nextBtn = this.make('button', { type: 'button', title: 'Next candidate (→)', text: 'next ▶' });
    this.playBtn = this.make('button', {
      type: 'button',
      class: 'replay-play',
      title: 'Play / pause (space)',
      text: 'Pause',
    });
    this.restartBtn = this.make('button', { type: 'button', title: 'Play from the start', text: 'Restart' });
    this.scrub = this.make('input', {
      type: 'range',
      min: '0',
      max: '0',
      step: '1',
      value: '0',
      class: 'replay-scrub',
      'aria-label': 'Timeline',
      'data-testid': 'replay-scrubber',
    });
    this.timeOut = this.make('span', { class: 'replay-time', text: '0.00 s' });
    this.speedSelect = this.make('select', { 'aria-label': 'Playback speed', title: 'Playback speed' });
    this.followBtn = this.make('button', {
      type: 'button',
      title: 'Toggle the follow camera (drag to orbit, wheel to zoom either way)',
      text: 'Camera: follow',
    });
    /** The replay's own canvas: the page's stands in for it while lent (lend-canvas.ts). */
    this.canvas = this.make('canvas', { class: 'replay-canvas' });
    this.recordedOut = this.make('output', { 'data-testid': 'recorded-fitness', class: 'replay-number' });
    this.replayedOut = this.make('output', { 'data-testid': 'replayed-fitness', class: 'replay-number' });
    this.recordedHash = this.make('code', { 'data-testid': 'recorded-hash' });
    this.replayedHash = this.make('code', { 'data-testid': 'replayed-hash' });
    this.badge = this.make('div', {
      'data-testid': 'replay-badge',
      class: 'replay-badge',
      'data-state': 'idle',
      role: 'status',
    });
    this.termsBody = this.make('tbody');
    this.gaitBody = this.make('tbody');
    this.gaitTable = this.make('table', { class: 'replay-terms', 'data-testid': 'replay-gait' }, this.gaitBody);
    this.gaitHead = this.make('h3', {
      text: 'Walking, strictly judged (re-simulated)',
      title: 'The gait report: through the episode and one extra second after it',
    });
    this.notes = this.make('p', { class: 'replay-notes' });
    this.chartCanvas = this.make('canvas', { class: 'replay-chart', 'data-testid': 'replay-chart' });
    /** Shown while the 3D view's WebGL context is lost (the numbers go on; three rebuilds its state when it is back). */
    this.glLost = this.make('p', {
      class: 'replay-gl-lost',
      'data-testid': 'replay-gl-lost',
      role: 'status',
      text: 'The 3D view lost its WebGL context (the browser took it back); it returns when the browser restores it. The numbers below are unaffected.',
    });
    for (const s of SPEEDS) this.speedSelect.append(this.make('option', { value: String(s), text: `${s}x` }));
    this.speedSelect.value = '1';
    const th = (text?: string) => this.make('th', text === undefined ? {} : { text });
    const row = (label: string, a: Node, b: Node) =>
      this.make('tr', {}, th(label), this.make('td', {}, a), this.make('td', {}, b));
    const head = (...cols: (string | undefined)[]) => this.make('thead', {}, this.make('tr', {}, ...cols.map(th)));
    const results = this.make(
      'table',
      { class: 'replay-results' },
      head(undefined, 'recorded', 're-simulated'),
      this.make(
        'tbody',
        {},
        row('fitness', this.recordedOut, this.replayedOut),
        row('trajectory hash', this.recordedHash, this.replayedHash),
      ),
    );
    const termsTable = this.make(
      'table',
      { class: 'replay-terms' },
      head('term', 'recorded', 're-simulated'),
      this.termsBody,
    );
    const side = this.make(
      'div',
      { class: 'replay-side' },
      this.make(
        'div',
        { class: 'replay-pickers' },
        this.make('label', {}, 'Generation ', this.genSelect),
        this.make('label', {}, 'Candidate ', this.candSelect),
        this.make('div', { class: 'replay-step' }, this.prevBtn, this.nextBtn),
      ),
      this.badge,
      results,
      extra.scenarios,
      this.make('h3', { text: 'Fitness terms (final)' }),
      termsTable,
      this.gaitHead,
      this.gaitTable,
      this.make('h3', { text: 'Over time' }),
      this.chartCanvas,
      this.notes,
    );
    const transport = this.make(
      'div',
      { class: 'replay-transport' },
      this.playBtn,
      this.restartBtn,
      this.scrub,
      this.timeOut,
      this.speedSelect,
      this.followBtn,
      ...(extra.playButton ? [extra.playButton] : []),
    );
    this.stageWrap = this.make('div', { class: 'replay-stage' }, this.glLost, this.canvas, transport);
    this.glLost.hidden = true;
    this.tools = this.make('div', { class: 'replay-tools' });
    this.el = this.make(
      'div',
      { class: 'replay-overlay', 'data-testid': 'replay-view', role: 'dialog', 'aria-label': 'Replay' },
      this.make('div', { class: 'replay-head' }, this.title, this.tools, this.closeBtn),
      this.make('div', { class: 'replay-body' }, this.stageWrap, side),
    );
    this.el.hidden = true;
    doc.body.append(this.el);
  }

  private make<K extends keyof HTMLElementTagNameMap>(
    tag: K,
    props?: Record<string, string>,
    ...children: (Node | string)[]
  ): HTMLElementTagNameMap[K] {
    return h(this.doc, tag, props, ...children);
  }

  /** The generation picker: every generation with its best. */
  fillGenerations(run: RunFile): void {
    this.genSelect.replaceChildren(
      ...run.generations.map((g) =>
        this.make('option', { value: String(g.index), text: `${g.index} · best ${g.stats.best.toFixed(4)}` }),
      ),
    );
  }

  /** The candidate picker of generation g: fitness, elites and the best marked. */
  fillCandidates(run: RunFile, g: number): void {
    const rec = run.generations[g];
    this.candSelect.replaceChildren(
      ...rec.fitness.map((f, i) =>
        this.make('option', {
          value: String(i),
          text: `${i} · ${f.toFixed(4)}${rec.elite[i] ? ' · elite' : ''}${i === rec.stats.bestIndex ? ' · ★ best' : ''}`,
        }),
      ),
    );
  }

  setBadge(state: BadgeState, text: string): void {
    this.badge.dataset.state = state;
    this.badge.textContent = text;
  }

  /** Without a 3D view nothing can play: no transport but Play live (which simulates without a view). */
  showNoWebgl(why: string): void {
    this.canvas.hidden = true;
    for (const c of [this.playBtn, this.restartBtn, this.scrub, this.timeOut, this.speedSelect, this.followBtn])
      c.hidden = true;
    this.stageWrap.prepend(
      this.make('p', {
        class: 'replay-no-webgl',
        'data-testid': 'replay-no-webgl',
        text: `The 3D view is off because WebGL could not start (${why}): there is no motion to play here; the replay's numbers, verdict and chart still work.`,
      }),
    );
  }
}
