/**
 * A run's life, the same in the CLI and the page: where it is kept while it evolves (a RunSink,
 * given to the driver), and whether a stored run may be continued here (prepareResume, checked
 * before a worker starts or anything is written).
 */
import type { GenerationRecord } from '../search/types.ts';
import { GenerationMismatchError } from '../search/search.ts';
import { createStrategy, resumeStrategy } from '../search/strategies.ts';
import { mergeBest } from './best.ts';
import type { BestGenome, RunFile } from './types.ts';

/** Where a run is kept while it evolves: the CLI's run file, the page's IndexedDB store. */
export interface RunSink {
  /** The run starts or resumes, before its first new generation; rejecting stops it there (nothing evolved, no end). */
  begin(run: RunFile): Promise<void> | void;
  /** A generation was recorded in `run`; awaited before the run goes on. */
  generation(record: GenerationRecord, run: RunFile): Promise<void> | void;
  /** The run ended (complete, stopped or failed; `run.status` / `run.stopReason` say how); awaited before the driver settles. */
  end(run: RunFile): Promise<void> | void;
}

/**
 * Why a stored run cannot be continued: 'generations' (the requested count), 'complete', 'engine', 'stopped' (its
 * stop criterion), 'mismatch' (its log does not rebuild), 'forged' (a result it breeds from does not reproduce).
 */
export type ResumeProblem = 'generations' | 'complete' | 'engine' | 'stopped' | 'mismatch' | 'forged';

export class ResumeError extends Error {
  override name = 'ResumeError';
  constructor(
    message: string,
    readonly problem: ResumeProblem,
  ) {
    super(message);
  }
}

export interface ResumeOptions {
  /** Continue up to this many generations in all (extending the run's own limit); null/absent: its own. */
  generations?: number | null;
}

/**
 * The checks that need no engine: more generations to go (after `options.generations`, which
 * may extend the run). Returns the run to continue; the input is not modified.
 */
export function checkContinuable(stored: RunFile, options: ResumeOptions = {}): RunFile {
  const done = stored.generations.length;
  const run: RunFile = { ...stored, config: { ...stored.config, ga: { ...stored.config.ga } } };
  const extend = options.generations ?? null;
  if (extend !== null) {
    if (extend < done) throw new ResumeError(`the run already has ${done} generations`, 'generations');
    if (run.status === 'complete' && run.stopReason !== 'generations') {
      throw new ResumeError(
        `the run is complete (stopped by ${run.stopReason}); more generations would stop again at once`,
        'complete',
      );
    }
    run.config.ga.generations = extend;
  }
  if (done >= run.config.ga.generations || (run.status === 'complete' && extend === null)) {
    throw new ResumeError(
      `the run is already complete (${done} of ${run.config.ga.generations} generations${run.stopReason ? `, stop: ${run.stopReason}` : ''})`,
      'complete',
    );
  }
  return run;
}

/**
 * Checks that `stored` can be continued by `engine` (the build that will simulate it):
 * checkContinuable, the same engine build (results would otherwise mix two engines), and every
 * recorded generation rebuilt from the log and hash-checked with its stop criterion not met.
 * Returns the run to continue, with `options.generations` applied; the input is not modified.
 */
export function prepareResume(stored: RunFile, engine: string, options: ResumeOptions = {}): RunFile {
  const run = checkContinuable(stored, options);
  if (run.engine !== engine) {
    throw new ResumeError(
      `the run was made with ${run.engine}, this build has ${engine}; its results could not be continued bit for bit`,
      'engine',
    );
  }
  let reason: string | null;
  try {
    reason = resumeStrategy(run.config, run.seed, run.generations).stopReason();
  } catch (e) {
    if (e instanceof GenerationMismatchError)
      throw new ResumeError(`generations[${e.generation}]: ${e.message}`, 'mismatch');
    throw e;
  }
  if (reason && reason !== 'generations')
    throw new ResumeError(`the run already met its stop criterion (${reason})`, 'stopped');
  return run;
}

/**
 * Cuts `run` back to its first `generations` generations in place (a farm redo: the later ones
 * used a refused worker's results): the best list is rebuilt from what is left (the log rebuilt,
 * no physics), and the run is running again.
 */
export function truncateRun(run: RunFile, generations: number): void {
  const kept = run.generations.slice(0, generations);
  const s = createStrategy(run.config, run.seed);
  let best: BestGenome[] = [];
  for (const rec of kept) {
    best = mergeBest(
      best,
      rec,
      s.ask().map((c) => c.genome),
    );
    s.advance(rec);
  }
  run.generations = kept;
  run.best = best;
  run.status = 'running';
  run.stopReason = null;
}
