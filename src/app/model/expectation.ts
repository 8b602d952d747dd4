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
 * In this page: `npx tsx bench/page.ts first-walker` (Evolve at the defaults, 2x, headless Chromium
 * with SwiftShader, 3 tries per seed in turns, at most 180 s each) on the 2-core development
 * machine: per try the seconds from the click to the first completed generation whose best met
 * every walk goal (null: none within 180 s), that generation (1-based) and the machine's 1-minute
 * load average at the try's end. Measured 2026-12-25, 05:35-05:41 UTC, on 356ab73's tree; docs/page.md
 * ("A walker in the first two minutes") has the same table. Only seeds measured here have an entry.
 */
export const PAGE_MEASURED: Record<number, { seconds: (number | null)[]; generation: number[]; load: number[] }> = {
  1: { seconds: [22.3, 24.3, 20.0], generation: [21, 21, 21], load: [3.1, 6.8, 9.4] },
  2: { seconds: [39.6, 72.4, 35.8], generation: [41, 41, 41], load: [5.8, 10.3, 8.1] },
  3: { seconds: [6.9, 10.3, 12.5], generation: [10, 10, 10], load: [5.4, 10.4, 7.6] },
};

/** The middle value of the tries (a try without a walker counts as the slowest). */
function medianSeconds(ts: (number | null)[]): number | null {
  const s = ts.map((t) => t ?? Infinity).sort((a, b) => a - b);
  const m = s[(s.length - 1) >> 1];
  return Number.isFinite(m) ? m : null;
}

const seconds = (t: number | null) => (t === null ? 'none within 180 s' : `${t.toFixed(1)} s`);

/** What the page measured for `seed`, as said under Evolve: every try, its median, its generation and the load. */
export function pageMeasuredText(seed: number): string {
  const m = PAGE_MEASURED[seed];
  if (!m) return '';
  const gens = [...new Set(m.generation)];
  const lo = Math.min(...m.load),
    hi = Math.max(...m.load);
  const med = medianSeconds(m.seconds);
  return (
    ` In this page (Chromium, 2x, ${m.seconds.length} tries on a 2-core machine at load ${lo.toFixed(1)}-${hi.toFixed(1)}): ` +
    `a walker after ${m.seconds.map(seconds).join(', ')} (median ${med === null ? 'none within 180 s' : `${med.toFixed(1)} s`}), ` +
    `generation ${gens.join(' or ')}.`
  );
}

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
  const here = pageMeasuredText(seed!);
  return (
    `What to expect with these settings and seed ${seed}, measured: headless (2 workers), first steps (fitness above 0.3) at generation ${firstSteps[k]} and a walker meeting every goal at generation ${walker[k]}, where the run stops.` +
    here +
    ' "Watch a walker" shows where it leads.'
  );
}
