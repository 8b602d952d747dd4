/**
 * Compare generations: "Race" in the replay's tools row replays the best candidate of each chosen
 * generation side by side, one lane each (lanes that never overlap: model/layout.ts), from the
 * same start on one clock, so how far the run came shows at a glance. Each best is re-simulated
 * in a worker like any replay (and checked against its record: the legend says whether all were
 * reproduced bit for bit). Picking a candidate, "End race" or closing the replay ends it.
 */
import * as THREE from 'three';
import { GenomeCache, replayCandidate } from '../../core/runfile/replay.ts';
import type { RunFile } from '../../core/runfile/index.ts';
import { errorText } from '../../core/util/error-text.ts';
import type { Evaluator } from '../../workers/evaluator.ts';
import { playedPoses } from '../model/replay-poses.ts';
import { poolSimulator } from '../model/simulators.ts';
import { h, toolButton } from '../ui/dom.ts';
import type { ReplayScene } from './replay-scene.ts';

/** Most lanes in a race: more would be too small to tell apart. */
export const MAX_RACE_LANES = 6;

/** Lane colours, in the order of the generations raced (oldest first). */
const RACE_COLORS = ['#8fa3bf', '#6fdc7a', '#4fc3f7', '#c792ea', '#ff8a65', '#ffc83d'];

/** What the race needs of the replay (structural: replay-view.ts imports this module). */
export interface RaceHost {
  readonly el: HTMLElement;
  readonly tools: HTMLElement;
  readonly scene: ReplayScene | null;
  /** The run on screen (null: none). */
  run(): { id: string; run: RunFile } | null;
  /** Back to the candidate the replay had selected. */
  reselect(): void;
}

/**
 * The generations a race shows when none are typed: the first, the last and up to two evenly
 * between, ascending, without repeats.
 */
export function defaultRaceGenerations(count: number): number[] {
  if (count <= 0) return [];
  const picks = [0, Math.round((count - 1) / 3), Math.round((2 * (count - 1)) / 3), count - 1];
  return [...new Set(picks)];
}

/**
 * Generations typed as "0, 10, 20" (or "last"; spaces or commas between), checked against the run:
 * ascending without repeats, or the reason they cannot be raced.
 */
export function parseRaceGenerations(text: string, count: number): number[] | string {
  const words = text
    .split(/[\s,;]+/)
    .map((w) => w.trim())
    .filter(Boolean);
  if (words.length === 0) return defaultRaceGenerations(count);
  const out: number[] = [];
  for (const w of words) {
    const g = w.toLowerCase() === 'last' ? count - 1 : Number(w);
    if (!Number.isInteger(g) || g < 0 || g >= count)
      return `"${w}" is not a generation of this run (0 to ${count - 1}, or "last")`;
    if (!out.includes(g)) out.push(g);
  }
  if (out.length < 2) return 'a race needs at least two generations';
  if (out.length > MAX_RACE_LANES) return `at most ${MAX_RACE_LANES} generations race at once`;
  return out.sort((a, b) => a - b);
}

export function mountRace(host: RaceHost, pool: Evaluator): void {
  const doc = host.el.ownerDocument;
  const cache = new GenomeCache();
  const input = h(doc, 'input', {
    type: 'text',
    class: 'race-generations',
    'data-testid': 'race-generations',
    placeholder: 'e.g. 0, 10, last',
    'aria-label': 'Generations to race',
    title: `Generations whose bests race side by side (2 to ${MAX_RACE_LANES}; empty: the first, the last and two between)`,
  });
  const start = toolButton(
    doc,
    'Race',
    'Replay the best of each chosen generation side by side, one lane each, on one clock: how far the run came',
    'race',
  );
  const end = toolButton(doc, 'End race', 'Back to the selected candidate', 'race-end');
  end.hidden = true;
  const legend = h(doc, 'p', { class: 'race-legend', 'data-testid': 'race-legend', role: 'status' });
  legend.hidden = true;
  host.tools.append(input, start, end);
  host.tools.after(legend);

  let ctl: AbortController | null = null;
  const stop = () => {
    ctl?.abort();
    ctl = null;
    end.hidden = true;
    legend.hidden = true;
    legend.replaceChildren();
    delete legend.dataset.state;
  };
  host.el.addEventListener('replay-select', stop);
  host.el.addEventListener('replay-close', stop);
  end.addEventListener('click', () => {
    stop();
    host.reselect();
  });
  const say = (text: string, state: string) => {
    legend.hidden = false;
    legend.textContent = text;
    legend.dataset.state = state;
  };

  start.addEventListener('click', () => void race());
  input.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') void race();
  });

  async function race(): Promise<void> {
    const shown = host.run();
    const scene = host.scene;
    if (!shown || !scene) return;
    const { run } = shown;
    const gens = parseRaceGenerations(input.value, run.generations.length);
    if (typeof gens === 'string') {
      say(`No race: ${gens}.`, 'error');
      return;
    }
    ctl?.abort();
    const mine = (ctl = new AbortController());
    end.hidden = false;
    say(`Re-simulating the bests of generations ${gens.join(', ')} …`, 'pending');
    try {
      const sim = poolSimulator(pool, mine.signal);
      const tracks: Float32Array[] = [];
      let last = 0,
        reproduced = 0;
      for (const g of gens) {
        const c = run.generations[g].stats.bestIndex;
        const o = await replayCandidate(run, g, c, sim, { key: shown.id, cache, signal: mine.signal });
        if (mine.signal.aborted) return;
        const played = playedPoses(o.result);
        tracks.push(played.poses);
        last = Math.max(last, played.lastFrame);
        if (o.verdict.reproduced) reproduced++;
      }
      if (mine.signal.aborted || host.scene !== scene) return;
      const colors = gens.map((_, i) => new THREE.Color(RACE_COLORS[i % RACE_COLORS.length]));
      scene.race(run.config.task, tracks, last, colors);
      legend.replaceChildren(
        h(doc, 'span', { text: 'Race: ' }),
        ...gens.map((g, i) =>
          h(
            doc,
            'span',
            { class: 'race-lane', 'data-generation': String(g) },
            h(doc, 'span', { class: 'race-swatch', style: `background:${RACE_COLORS[i % RACE_COLORS.length]}` }),
            `generation ${g} (${run.generations[g].stats.best.toFixed(4)})`,
          ),
        ),
        h(doc, 'span', {
          text:
            reproduced === gens.length
              ? ` · each reproduced bit-for-bit`
              : ` · ${gens.length - reproduced} of ${gens.length} diverged from the record`,
        }),
      );
      legend.hidden = false;
      legend.dataset.state = reproduced === gens.length ? 'reproduced' : 'diverged';
    } catch (e) {
      if (mine.signal.aborted) return;
      say(`No race: ${errorText(e)}.`, 'error');
    }
  }
}
