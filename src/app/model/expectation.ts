/**
 * What a first run with the page's default settings usually gives, said before Evolve is pressed
 * so nobody waits for a walk that takes longer than a first visit. The figures are measured, not
 * promised: the defaults are the walk preset as `npm run headless -- --task walk` runs it (32
 * candidates, stopping at the first walker), measured headless with `--seed S --workers 2` for
 * seeds 1, 2 and 3 on the 2-core development machine shared with other work (load average 17-32;
 * the run files are docs/runs/page-defaults/walk-32-seed*.json).
 */
import type { RunConfig } from '../../core/search/config.ts';

/** The population the figures below were measured with (the walk preset's). */
export const MEASURED_POPULATION = 32;

export const DEFAULTS_MEASURED = {
  /** Generation (1-based) at which the run's best first passed 0.3 (its first steps), per seed. */
  firstSteps: [9, 4, 7],
  /** Generation (1-based) whose best met every walk goal (the run stops there), per seed. */
  walker: [21, 41, 10],
  /** Headless wall time to it on 2 workers, seconds, per seed (the machine shared: load 17-32). */
  seconds: [79, 181, 27],
} as const;

/**
 * In this page: `npx tsx bench/page.ts first-walker` (Evolve at the defaults, 2x, Chromium with
 * SwiftShader, 3 tries per seed, at most 180 s each) on the same machine shared with other work:
 * the seconds to the first generation whose best met every walk goal, or null (none within
 * 180 s: the best reached instead). Only seeds measured here have an entry.
 */
export const PAGE_MEASURED: Record<number, { seconds: (number | null)[]; best: number[]; generation: number[] }> = {
  // At 32 candidates (the preset's), 00:25-00:47 UTC, load average 29-45.
  1: { seconds: [83.2, 105.7, 94.7], best: [1, 1, 1], generation: [20, 20, 20] },
  2: { seconds: [null, null, 156.0], best: [0.89, 0.89, 1], generation: [36, 36, 40] },
  3: { seconds: [69.7, 51.0, 38.7], best: [1, 1, 1], generation: [9, 9, 9] },
};

/**
 * The line for the settings in the form: only the defaults (walk, 32 candidates) have measured
 * figures, and what it says is what was measured for the seed shown (seeds 1-3); for another
 * seed it says there are no figures for it, and what seeds 1-3 gave.
 */
export function expectationFor(config: RunConfig | null, seed?: number): string {
  if (
    !config ||
    config.task.preset !== 'walk' ||
    config.ga.population !== MEASURED_POPULATION ||
    config.ga.strategy !== 'ga'
  )
    return '';
  const { firstSteps, walker } = DEFAULTS_MEASURED;
  const k = seed !== undefined && Number.isInteger(seed) && seed >= 1 && seed <= walker.length ? seed - 1 : -1;
  if (k < 0)
    return `What to expect: nothing was measured for seed ${seed ?? '?'}; with these settings seeds 1, 2 and 3 (headless, 2 workers) gave a walker meeting every goal at generation ${walker.join(', ')}, where the run stops. "Watch a walker" shows where it leads.`;
  const page = PAGE_MEASURED[seed!];
  const here = !page
    ? ''
    : ` In this page (Chromium, 2x, 3 tries, the 2-core machine shared with other work): ${page.seconds.map((t, i) => (t === null ? `none within 3 minutes (best ${page.best[i].toFixed(2)})` : `a walker after ${Math.round(t)} s`)).join('; ')}.`;
  return (
    `What to expect with these settings and seed ${seed}, measured: headless (2 workers), first steps (fitness above 0.3) at generation ${firstSteps[k]} and a walker meeting every goal at generation ${walker[k]}, where the run stops.` +
    here +
    ' "Watch a walker" shows where it leads.'
  );
}
