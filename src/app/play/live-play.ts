/**
 * "Play live" beside the live view: once the generation on screen is complete, the followed or
 * selected candidate's genome (rebuilt from the run's log, as a replay does) can be played
 * (play-view.ts). The evolution goes on underneath; the live scene is not drawn meanwhile.
 */
import { candidateGenome, GenomeCache } from '../../core/runfile/replay.ts';
import type { EvolveController } from '../model/evolve-controller.ts';
import { playEntry } from './play-entry.ts';

export function mountLivePlay(doc: Document, toolbar: HTMLElement, deps: { controller: EvolveController; focusSlot(): number }): void {
  const entry = playEntry(doc, { pause: () => {}, resume: () => {} });
  entry.button.dataset.testid = 'live-play-toggle';
  entry.button.textContent = '▶ Play selected';
  toolbar.append(entry.button);
  const cache = new GenomeCache();
  let key = '';
  const refresh = () => {
    const { controller } = deps;
    const s = controller.shown, run = controller.run, slot = deps.focusSlot();
    const done = !!run && s.kind !== 'none' && s.generation >= 0 && s.generation < run.generations.length;
    if (!run || !done || slot < 0 || slot >= s.candidate.length) {
      if (key !== '') { key = ''; entry.set(null, 'once a generation is done, for its followed or selected candidate'); }
      return;
    }
    const g = s.generation, c = s.candidate[slot];
    const k = `${run.createdAt}:${g}:${c}`;
    if (k === key) return;
    key = k;
    try {
      const { genome } = candidateGenome(run, g, c, { key: run.createdAt, cache });
      entry.set({ task: run.config.task, genome, engine: run.engine, label: `this run · generation ${g}, candidate ${c}` });
    } catch (e) {
      entry.set(null, `the genome could not be rebuilt (${e instanceof Error ? e.message : String(e)})`);
    }
  };
  entry.set(null, 'once a generation is done, for its followed or selected candidate');
  setInterval(refresh, 500);
}
