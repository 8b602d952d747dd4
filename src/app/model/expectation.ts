/**
 * What a first run with the page's default settings usually gives, said before Evolve is pressed
 * so nobody waits for a walk that takes longer than a first visit. The figures are measured, not
 * promised: `npm run headless -- --task walk --population 16 --generations 30 --seed S --workers 2`
 * for seeds 1, 2 and 3 on the 2-core development machine (loaded, load average about 20), commit a2630c8.
 */
import type { RunConfig } from '../../core/search/config.ts';

export const DEFAULTS_MEASURED = {
  /** Generation (1-based) at which the run's best first passed 0.3 (its first steps), per seed. */
  firstSteps: [17, 8, 10],
  /** Best fitness at the end, per seed (1: walks by every target; seed 3 stopped there, at generation 27). */
  best: [0.55, 0.37, 1],
  /** Headless wall time of the run on 2 workers, seconds, per seed. */
  seconds: [129, 183, 148],
} as const;

/**
 * In this page: `npx tsx bench/page.ts first-walker` (Evolve at the defaults, 2x, Chromium with
 * SwiftShader, 3 tries per seed, at most 180 s each) at 879821a on the same machine shared with
 * other work (load average 36-45): the seconds to the first generation whose best met every walk
 * goal, or null (none within 180 s: the best reached instead).
 */
export const PAGE_MEASURED: Record<number, { seconds: (number | null)[]; best: number[]; generation: number[] }> = {
  1: { seconds: [null, null, null], best: [0.65, 0.9, 0.65], generation: [79, 83, 65] },
  2: { seconds: [null, null, null], best: [0.67, 0.48, 0.54], generation: [99, 62, 76] },
  3: { seconds: [65.8, 90.6, 65.0], best: [1, 1, 1], generation: [26, 26, 26] },
};

/** The line for the settings in the form: only the defaults (walk, 16 candidates) have measured figures, said for the seed shown. */
export function expectationFor(config: RunConfig | null, seed?: number): string {
  if (!config || config.task.preset !== 'walk' || config.ga.population !== 16 || config.ga.strategy !== 'ga') return '';
  const page = seed !== undefined ? PAGE_MEASURED[seed] : undefined;
  const here = !page
    ? ''
    : page.seconds.every((t) => t !== null)
      ? ` With seed ${seed}, measured in this page (3 tries, a shared 2-core machine): a walker after ${page.seconds.map((t) => Math.round(t!)).join(', ')} s.`
      : ` With seed ${seed}, measured in this page (3 tries, a shared 2-core machine): no walker within 3 minutes (best ${page.best.map((b) => b.toFixed(2)).join(', ')}).`;
  return (
    'What to expect, measured with these settings (3 seeds, headless, 2-core machine): first steps (fitness above 0.3) after 8-17 generations; ' +
    'one seed in three walked at generation 27 (about 2.5 minutes headless), the other two reached 0.37 and 0.55 by generation 30.' +
    here +
    ' "Watch a walker" shows where it leads.'
  );
}
