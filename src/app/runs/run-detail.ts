/**
 * One opened run: its settings, a best / mean / min fitness chart over its generations, and a
 * table of generations whose rows open the replay at that generation's best candidate.
 */
import { FitnessChart } from '../chart.ts';
import type { RunFile } from '../../core/runfile/index.ts';
import { formatFitness } from '../model/format.ts';

export interface RunDetail {
  readonly el: HTMLElement;
  readonly runId: string | null;
  readonly generations: number;
  show(id: string, name: string, run: RunFile): void;
  hide(): void;
}

export function createRunDetail(
  doc: Document,
  onReplay: (id: string, generation: number, candidate: number) => void,
): RunDetail {
  const el = doc.createElement('section');
  el.className = 'run-detail';
  el.dataset.testid = 'run-detail';
  el.hidden = true;
  const title = doc.createElement('h3');
  const close = doc.createElement('button');
  close.type = 'button';
  close.className = 'run-detail-close';
  close.textContent = 'Close';
  const facts = doc.createElement('dl');
  facts.className = 'run-facts';
  const canvas = doc.createElement('div');
  canvas.className = 'run-chart';
  canvas.dataset.testid = 'run-chart';
  const tableWrap = doc.createElement('div');
  tableWrap.className = 'run-generations';
  const table = doc.createElement('table');
  tableWrap.append(table);
  const head = doc.createElement('div');
  head.className = 'run-detail-head';
  head.append(title, close);
  el.append(head, facts, canvas, tableWrap);

  let chart: FitnessChart | null = null;
  let runId: string | null = null;
  let generations = 0;
  close.addEventListener('click', () => detail.hide());

  const fact = (k: string, v: string) => {
    const dt = doc.createElement('dt');
    dt.textContent = k;
    const dd = doc.createElement('dd');
    dd.textContent = v;
    facts.append(dt, dd);
  };

  const detail: RunDetail = {
    el,
    get runId() {
      return runId;
    },
    get generations() {
      return generations;
    },
    show(id, name, run) {
      runId = id;
      generations = run.generations.length;
      el.hidden = false;
      title.textContent = name;
      facts.replaceChildren();
      const t = run.config.task,
        ga = run.config.ga;
      fact('created', new Date(run.createdAt).toLocaleString());
      fact('task', `${t.preset}, ${t.episodeSeconds} s at ${t.stepHz} Hz`);
      fact('encoding', t.encoding.name);
      // Stored by a version from before CMA-ES: those runs are GA runs.
      fact('strategy', ga.strategy ?? 'ga');
      fact('population', String(ga.population));
      fact('generations', `${run.generations.length} of ${ga.generations}`);
      fact('seed', String(run.seed));
      fact('status', run.stopReason ? `${run.status} (${run.stopReason})` : run.status);
      fact('recorded with', `${run.app.name} ${run.app.version}, ${run.engine}`);

      // The chart measures its canvas: it must be visible (not hidden) when created.
      chart ??= new FitnessChart(canvas, {
        onPick: (g, best) => {
          if (runId !== null) onReplay(runId, g, best);
        },
      });
      chart.clear();
      for (const g of run.generations) chart.push(g.stats);

      table.replaceChildren();
      const hr = table.createTHead().insertRow();
      for (const h of ['gen', 'best', 'mean', 'min', 'sims', '']) {
        const th = doc.createElement('th');
        th.textContent = h;
        hr.append(th);
      }
      const body = table.createTBody();
      for (const g of run.generations) {
        const tr = body.insertRow();
        tr.dataset.generation = String(g.index);
        for (const v of [
          String(g.index),
          formatFitness(g.stats.best),
          formatFitness(g.stats.mean),
          formatFitness(g.stats.min),
          String(g.evaluated),
        ]) {
          tr.insertCell().textContent = v;
        }
        tr.cells[4].title = `${g.evaluated} episodes simulated, ${g.reused} elite results reused`;
        const b = doc.createElement('button');
        b.type = 'button';
        b.textContent = `Replay #${g.stats.bestIndex}`;
        b.title = `Replay candidate ${g.stats.bestIndex}, the best of generation ${g.index}`;
        b.addEventListener('click', () => onReplay(id, g.index, g.stats.bestIndex));
        tr.insertCell().append(b);
      }
      if (run.generations.length === 0) {
        const td = body.insertRow().insertCell();
        td.colSpan = 6;
        td.textContent = 'No completed generation yet.';
      }
    },
    hide() {
      runId = null;
      el.hidden = true;
      el.dispatchEvent(new Event('run-detail-hidden', { bubbles: true }));
    },
  };
  return detail;
}
