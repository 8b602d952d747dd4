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

/** The line for the settings in the form: only the defaults (walk, 16 candidates) have measured figures. */
export function expectationFor(config: RunConfig | null): string {
  if (!config || config.task.preset !== 'walk' || config.ga.population !== 16 || config.ga.strategy !== 'ga') return '';
  return (
    'What to expect, measured with these settings (3 seeds, headless, 2-core machine): first steps (fitness above 0.3) after 8-17 generations; ' +
    'one seed in three walked at generation 27 (about 2.5 minutes headless), the other two reached 0.37 and 0.55 by generation 30. ' +
    'The view does not hold the search up: it replays the newest generations while the next ones are evaluated. "Watch a walker" shows where it leads.'
  );
}
