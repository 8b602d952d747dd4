/**
 * The run's read-outs (status.ts): the status line, the completed-generations counter, Best
 * fitness and its terms, from the controller's run and the page state (model/page-state.ts).
 * The controller is passed to each call rather than kept: the page builds these read-outs
 * before the controller whose events update them (mount-page.ts).
 */
import type { GaitReport } from '../core/fitness/gait-report.ts';
import type { TermValues } from '../core/fitness/terms.ts';
import type { RunFile } from '../core/runfile/types.ts';
import type { EvolveController, RunState } from './model/evolve-controller.ts';
import type { PageStore } from './model/page-state.ts';
import { GenerationTimer, RateMeter } from './model/rate.ts';
import type { NewBestCue } from './new-best.ts';
import type { StatusView } from './status.ts';

/** What the read-outs read of the controller. */
export type RunView = Pick<EvolveController, 'state' | 'speed' | 'run' | 'busy' | 'shown'>;

const STATE_LABEL: Record<RunState, string> = {
  idle: 'idle',
  starting: 'starting workers…',
  running: 'running',
  paused: 'paused',
  stopping: 'stopping…',
};

function runBest(run: RunFile | null): { best: number | null; terms: TermValues | null; gait: GaitReport | null } {
  let best: number | null = null,
    terms: TermValues | null = null,
    gait: GaitReport | null = null;
  for (const r of run?.generations ?? [])
    if (best === null || r.stats.best > best) {
      best = r.stats.best;
      terms = r.stats.bestTerms;
      gait = r.bestGait ?? null;
    }
  return { best, terms, gait };
}

export class RunReadouts {
  /** Evaluations per second, and the generation timer for the line's time left. */
  readonly rate = new RateMeter();
  readonly genTimer = new GenerationTimer();

  constructor(
    private readonly status: StatusView,
    private readonly page: PageStore,
    private readonly newBest: NewBestCue,
  ) {}

  /** The counter, Best fitness and its terms from what the run kept. */
  showTotals(run: RunFile | null): void {
    const completed = run?.generations.length ?? 0;
    this.status.setCompleted(completed, run?.config.ga.generations ?? 0);
    const { best, terms, gait } = runBest(run);
    this.page.update({ completedBest: best });
    this.status.setBest(best);
    this.status.setBestTerms(terms, gait);
  }

  refreshLine(c: RunView): void {
    const run = c.run;
    const { population, doneInGen, lastOutcome } = this.page.state;
    const total = run?.config.ga.generations ?? 0;
    // The counter's figure, not run.generations: the run holds a generation while it is being saved, before the counter counts it.
    const completed = this.status.completed;
    const now = performance.now();
    const active = c.state === 'running' || c.state === 'paused';
    let state = c.state === 'idle' && lastOutcome ? lastOutcome : STATE_LABEL[c.state];
    if (c.state === 'paused' && c.speed === 'max') state = 'paused (takes effect after this generation at Max)';
    this.status.setLine({
      state,
      active,
      completed,
      total: active || completed > 0 ? total : 0,
      done: active ? doneInGen : 0,
      population: population || run?.config.ga.population || 0,
      rate: this.rate.rate(),
      etaMs: active ? this.genTimer.eta(total - completed) : NaN,
    });
  }

  /**
   * Best fitness with the results of the generation under way (the candidate box over the view shows
   * them as they arrive): the counter is never below a "final" on screen. A stopped run drops them.
   */
  showBestSoFar(c: RunView): void {
    const s = c.shown;
    let best = this.page.state.completedBest;
    if (c.busy && s.kind === 'generation')
      for (const f of s.fitness)
        if (typeof f === 'number' && Number.isFinite(f) && (best === null || f > best)) best = f;
    this.status.setBest(best);
  }

  /** A run starts or resumes: the last one's outcome, cue, messages and timing go. */
  beginRun(): void {
    this.page.update({ lastOutcome: null, doneInGen: 0 });
    this.newBest.clear();
    this.status.clearMessages();
    this.rate.reset();
    this.genTimer.reset();
  }
}
