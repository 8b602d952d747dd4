/**
 * The progress read-outs: completed generations and best fitness (stable test hooks
 * `data-testid="generation"` / `"best-fitness"`), the status line (generation i/N, candidates
 * done, evaluations per second, ETA), the best candidate's terms and the message area.
 */
import type { TermValues } from '../core/fitness/terms.ts';
import { TERM_DESCRIPTIONS, type TermName } from '../core/fitness/terms.ts';
import { dismissButton } from './dismiss.ts';
import { formatDuration } from './model/rate.ts';
import { gaitRows } from './model/format.ts';
import type { GaitReport } from '../core/fitness/gait-report.ts';

function el<T extends HTMLElement>(id: string): T {
  const e = document.getElementById(id);
  if (!e) throw new Error(`page element #${id} is missing`);
  return e as T;
}

export function fmtFitness(x: number | null | undefined): string {
  return x === null || x === undefined || !Number.isFinite(x) ? '—' : x.toFixed(4);
}

export class StatusView {
  private readonly generation = el('generation');
  private readonly generationTotal = el('generation-total');
  private readonly best = el('best-fitness');
  private readonly line = el('status-line');
  private readonly terms = el('best-terms');
  private readonly messages = el('messages');

  private completedShown = 0;

  /** The completed generations the counter shows: the status line reads this one, so the two never differ. */
  get completed(): number {
    return this.completedShown;
  }

  setCompleted(completed: number, total: number): void {
    this.completedShown = completed;
    this.generation.textContent = String(completed);
    this.generationTotal.textContent = total > 0 ? `/ ${total}` : '';
  }

  setBest(best: number | null): void {
    this.best.textContent = fmtFitness(best);
  }

  /**
   * "running · generation 3/20 · 7/12 candidates · 14.2 eval/s · ETA 42 s": generations
   * completed of the run's total, and candidates with a result in the generation under way.
   */
  setLine(s: {
    state: string;
    active: boolean;
    completed: number;
    total: number;
    done: number;
    population: number;
    rate: number;
    etaMs: number;
  }): void {
    const parts: string[] = [s.state];
    if (s.total > 0) {
      parts.push(`generation ${s.completed}/${s.total}`);
      if (s.active) parts.push(`${s.done}/${s.population} candidates`);
      parts.push(`${s.rate.toFixed(1)} eval/s`);
      if (s.active) parts.push(`ETA ${formatDuration(s.etaMs)}`);
    }
    const text = parts.join(' · ');
    if (this.line.textContent !== text) this.line.textContent = text;
  }

  /** The run's best candidate: its fitness terms and, when the evaluator gave one, its gait report. */
  setBestTerms(terms: TermValues | null, gait: GaitReport | null = null): void {
    this.terms.replaceChildren();
    // The heading and list only mean something once a generation has completed.
    if (this.terms.parentElement) this.terms.parentElement.hidden = !terms;
    if (!terms) return;
    const row = (label: string, value: string, title: string) => {
      const dt = document.createElement('dt');
      dt.textContent = label;
      dt.title = title;
      const dd = document.createElement('dd');
      dd.textContent = value;
      this.terms.append(dt, dd);
    };
    for (const [name, value] of Object.entries(terms))
      row(name, fmtFitness(value), TERM_DESCRIPTIONS[name as TermName] ?? '');
    if (gait) for (const [label, value, title] of gaitRows(gait)) row(label, value, title);
  }

  message(level: 'info' | 'warning' | 'error', text: string): void {
    const p = document.createElement('p');
    p.className = `message message-${level}`;
    p.textContent = text;
    p.append(dismissButton(document, 'message-close', () => p.remove()));
    this.messages.append(p);
    while (this.messages.children.length > 4) this.messages.firstElementChild?.remove();
  }

  clearMessages(): void {
    this.messages.replaceChildren();
  }
}
