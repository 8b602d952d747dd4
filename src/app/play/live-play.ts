/**
 * Beside the live view: "Play selected" and the scenarios panel of the followed or selected
 * candidate. Once the generation on screen is complete, the candidate's genome (rebuilt from the
 * run's log, as a replay does) can be played (play-view.ts), on the scenario picked in the panel;
 * the panel lists each scenario's episode, ground, pushes and the candidate's recorded fitness in
 * it (run file v5 scenarioFitness). The evolution goes on underneath; the live scene is not drawn
 * while play mode covers it.
 */
import { candidateGenome, GenomeCache } from '../../core/runfile/replay.ts';
import { resolvePushes } from '../../core/scenario/pushes.ts';
import { scenarioNames, scenarioTasks } from '../../core/scenario/scenarios.ts';
import type { EvolveController } from '../model/evolve-controller.ts';
import { errorText } from '../../core/util/error-text.ts';
import { groundText } from '../scenario/scenario-panel.ts';
import { playEntry } from './play-entry.ts';
import type { PlayView } from './play-view.ts';
import { h } from '../ui/dom.ts';

const WAIT = 'once a generation is done, for its followed or selected candidate';

export function mountLivePlay(
  doc: Document,
  toolbar: HTMLElement,
  deps: { controller: EvolveController; focusSlot(): number; play: PlayView },
): void {
  const entry = playEntry(doc, deps.play, { pause: () => {}, resume: () => {} });
  entry.button.dataset.testid = 'live-play-toggle';
  entry.button.textContent = '▶ Play selected';
  toolbar.append(entry.button);

  const head = h(doc, 'h3');
  const picker = h(doc, 'select', { 'data-testid': 'live-scenario', 'aria-label': 'Scenario to play' });
  const body = h(doc, 'tbody');
  const columns = ['scenario', 'ground', 'pushes', 'fitness'].map((text) => h(doc, 'th', { text }));
  const panel = h(
    doc,
    'div',
    { class: 'live-scenarios', 'data-testid': 'live-scenarios' },
    head,
    h(doc, 'table', {}, h(doc, 'thead', {}, h(doc, 'tr', {}, ...columns)), body),
    h(doc, 'label', {}, 'Play scenario ', picker),
  );
  panel.hidden = true;
  toolbar.parentElement?.append(panel);

  const cache = new GenomeCache();
  let key = '',
    tableKey = '';
  let genome: Float32Array | null = null;
  const offer = () => {
    const run = deps.controller.run;
    if (!run || !genome) return;
    const s = deps.controller.shown,
      slot = deps.focusSlot();
    entry.set({
      task: run.config.task,
      genome,
      engine: run.engine,
      label: `this run · generation ${s.generation}, candidate ${s.candidate[slot]}`,
      scenario: Number(picker.value) || 0,
    });
  };
  picker.addEventListener('change', offer);

  const refresh = () => {
    const { controller } = deps;
    const s = controller.shown,
      run = controller.run,
      slot = deps.focusSlot();
    const done = !!run && s.kind !== 'none' && s.generation >= 0 && s.generation < run.generations.length;
    if (!run || !done || slot < 0 || slot >= s.candidate.length) {
      if (key !== '') {
        key = '';
        genome = null;
        entry.set(null, WAIT);
      }
      panel.hidden = true;
      return;
    }
    const g = s.generation,
      c = s.candidate[slot];
    const task = run.config.task;
    const k = `${run.createdAt}:${g}:${c}`;
    if (k !== key) {
      key = k;
      try {
        genome = candidateGenome(run, g, c, { key: run.createdAt, cache }).genome;
        offer();
      } catch (e) {
        genome = null;
        entry.set(null, `the genome could not be rebuilt (${errorText(e)})`);
      }
    }
    // The panel, for tasks with scenarios; rewritten only when the candidate changes.
    panel.hidden = !task.scenarios;
    if (!task.scenarios || tableKey === k) return;
    tableKey = k;
    const names = scenarioNames(task),
      tasks = scenarioTasks(task),
      rec = run.generations[g].scenarioFitness;
    head.textContent = `Scenarios · candidate ${c} of generation ${g}`;
    body.replaceChildren(
      ...tasks.map((t, i) => {
        const f = rec?.[names[i]]?.[c];
        const cells = [
          names[i],
          groundText(t),
          String(resolvePushes(t.pushes).length),
          f === undefined ? '–' : f.toFixed(4),
        ];
        return h(doc, 'tr', {}, ...cells.map((text) => h(doc, 'td', { text })));
      }),
    );
    const keep = picker.value;
    picker.replaceChildren(...names.map((n, i) => h(doc, 'option', { value: String(i), text: n })));
    picker.value = keep && Number(keep) < names.length ? keep : '0';
    offer();
  };
  entry.set(null, WAIT);
  setInterval(refresh, 500);
}
