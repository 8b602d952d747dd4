/**
 * The text over the scene: what is shown (generation, speed, episode time) and the panel of the
 * followed or selected ragdoll with its fitness terms "so far" (recomputed from the recording at
 * the frame on screen) next to the final values the simulation returned.
 */
import type { TermValues } from '../core/fitness/terms.ts';
import type { GaitReport } from '../core/fitness/gait-report.ts';
import type { EvolveController } from './model/evolve-controller.ts';
import { LiveTerms } from './model/live-terms.ts';
import type { LiveView } from './live-view.ts';
import { fmtFitness } from './status.ts';
import { gaitRows } from './model/format.ts';

export class InfoOverlay {
  private readonly live = new LiveTerms();
  private readonly liveOut: TermValues = {};
  /** The followed ragdoll's panel as last written. */
  private selectedHtml = '';

  /** `expectation`: a line about what the settings in the form usually give ('' for none). */
  constructor(
    private readonly sceneInfo: HTMLElement,
    private readonly selectedInfo: HTMLElement,
    private readonly controller: EvolveController,
    private readonly expectation: () => string = () => '',
  ) {}

  update(view: LiveView | null): void {
    const s = this.controller.shown;
    const pb = this.controller.playback;
    if (s.kind === 'none') {
      const line = this.expectation();
      // Without a 3D view (no WebGL) there is nothing to orbit or click.
      const hint = view ? ' Drag to orbit, scroll to zoom, click a ragdoll to select it.' : '';
      const text = `Press Evolve to start.${hint}${line ? `\n${line}` : ''}`;
      if (this.sceneInfo.textContent !== text) this.sceneInfo.textContent = text;
    } else {
      const t = s.task ? `t = ${pb.time.toFixed(1)} s / ${s.task.episodeSeconds} s` : '';
      const speed = this.controller.speed === 'max' ? 'Max' : `${this.controller.speed}x`;
      const text =
        s.kind === 'generation'
          ? `Generation ${s.generation} · ${s.candidate.length} ragdolls · ${speed} · ${pb.running ? t : 'simulating…'}`
          : `Best of generation ${s.generation} (fitness ${fmtFitness(s.fitness[0])}) on a loop · ${speed} · ${t}`;
      // Written only when it changed: each write is a repaint (0.1-0.3 s to composite on a software rasteriser).
      if (this.sceneInfo.textContent !== text) this.sceneInfo.textContent = text;
    }
    const slot = view?.focusSlot ?? -1;
    if (!view || slot < 0 || !s.task || s.kind === 'none') {
      this.selectedInfo.hidden = true;
      return;
    }
    this.selectedInfo.hidden = false;
    const poses = pb.tracks[slot];
    const final = s.terms[slot];
    const out = this.liveOut;
    const liveFitness = poses ? this.live.compute(poses, pb.frame, s.task, out) : null;
    const who =
      view.selected >= 0
        ? 'Selected: candidate'
        : // The generation on screen, named: the view may play one older than the counters' (it never paces the search).
          `Best of generation ${s.generation}: candidate`;
    const tags = [s.elite[slot] ? 'elite' : '', view.selected >= 0 && slot === s.bestSlot ? 'best' : '']
      .filter(Boolean)
      .join(', ');
    // Term names come from the config schema's fixed set, so they are safe to put in markup.
    const rows = s.task.fitness.terms
      .map(
        (t) =>
          `<tr><td>${t.term}</td><td>${poses ? fmtFitness(out[t.term]) : '—'}</td><td>${fmtFitness(final?.[t.term])}</td></tr>`,
      )
      .join('');
    const html =
      `<h3>${who} ${s.candidate[slot]}${tags ? ` (${tags})` : ''}</h3>` +
      `<table><thead><tr><th>term</th><th>so far</th><th>final</th></tr></thead><tbody>${rows}` +
      `<tr><td><b>fitness</b></td><td>${fmtFitness(liveFitness)}</td><td><b>${fmtFitness(s.fitness[slot])}</b></td></tr></tbody></table>` +
      gaitTable(s.gait[slot]) +
      `<p class="note">"so far": the terms if the episode ended now (foot contact estimated from height). ${view.selected >= 0 ? 'Click empty ground to follow the best again.' : 'Click a ragdoll to select it.'}</p>`;
    // Compared with what this wrote last (the browser's innerHTML serialises differently).
    if (html !== this.selectedHtml) {
      this.selectedHtml = html;
      this.selectedInfo.innerHTML = html;
    }
  }
}

/** The final gait report of the candidate (labels and values are the page's own text). */
function gaitTable(g: GaitReport | null | undefined): string {
  if (!g) return '';
  const rows = gaitRows(g)
    .map(([label, value, title]) => `<tr title="${title}"><td>${label}</td><td colspan="2">${value}</td></tr>`)
    .join('');
  return `<table class="gait" data-testid="selected-gait"><tbody>${rows}</tbody></table>`;
}
