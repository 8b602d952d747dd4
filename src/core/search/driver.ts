/**
 * The evolution loop shared by the CLI and the browser, for every search strategy (the GA,
 * CMA-ES): ask, simulate the non-elites, tell, record, repeat. The caller supplies the evaluator
 * (a worker pool, or evaluate() in-process) and a RunSink that keeps the run (the CLI's file, the
 * page's store); the loop itself is pure and deterministic given the evaluator's results.
 */
import type { TaskConfig } from '../task.ts';
import { mergeBest } from '../runfile/best.ts';
import type { RunFile } from '../runfile/types.ts';
import type { RunSink } from '../runfile/lifecycle.ts';
import type { SearchStrategy } from './search.ts';
import { createStrategy, resumeStrategy } from './strategies.ts';
import type { Candidate, CandidateResult, GenerationRecord } from './types.ts';

/** Which generation (and island) a call evaluates: lets a remote evaluator name its jobs deterministically. */
export interface EvaluateContext {
  generation: number;
  island: number;
  /**
   * Every candidate's parents in the previous generation (candidate order, elites included), when
   * the strategy breeds with parents: what the page's selection follows before the record is in.
   */
  parents?: number[][];
}

export type EvaluateFn = (
  task: TaskConfig,
  genomes: Float32Array[],
  onResult?: (i: number, r: CandidateResult) => void,
  ctx?: EvaluateContext,
) => Promise<CandidateResult[]>;

/** The part of AbortSignal the loop uses (the pure core has no DOM types). */
export interface AbortSignalLike {
  readonly aborted: boolean;
  readonly reason?: unknown;
  addEventListener(type: 'abort', listener: () => void, options?: { once?: boolean }): void;
  removeEventListener(type: 'abort', listener: () => void): void;
}

/** Rejection of an aborted run (name 'AbortError', as DOM and Node use). */
export class AbortError extends Error {
  override name = 'AbortError';
  constructor(message = 'the run was aborted') {
    super(message);
  }
}

export interface Progress {
  /** Generation being simulated. */
  generation: number;
  /** Episodes of this generation simulated so far (reused elites are not counted). */
  done: number;
  /** Episodes this generation needs (population minus reused elites). */
  total: number;
  /** Candidate index and result of the episode that just finished (absent on the first call of a generation). */
  candidate?: number;
  result?: CandidateResult;
}

export interface RunEvolutionOptions {
  /** New or partially complete; continues after its last generation. Updated in place. */
  run: RunFile;
  /** Called with the non-elite genomes only (copies: the evaluator may transfer or keep them). */
  evaluate: EvaluateFn;
  /** Keeps the run: begun before the first new generation, told of each one, ended however the run ends. */
  sink?: RunSink;
  /** After each generation is recorded in `run` (and given to the sink); awaited before the next one starts. */
  onGeneration?: (record: GenerationRecord, run: RunFile, candidates: Candidate[]) => void | Promise<void>;
  onProgress?: (p: Progress) => void;
  /** Abort between or within generations: rejects with an AbortError; the run keeps completed generations. */
  signal?: AbortSignalLike;
}

function abortError(signal: AbortSignalLike): AbortError {
  const r = signal.reason;
  return new AbortError(r instanceof Error && r.message ? r.message : 'the run was aborted');
}

/** `p`, or an AbortError as soon as the signal fires (the evaluator is left to the caller to cancel). */
function raceAbort<T>(p: Promise<T>, signal?: AbortSignalLike): Promise<T> {
  if (!signal) return p;
  return new Promise<T>((resolve, reject) => {
    const onAbort = () => reject(abortError(signal));
    if (signal.aborted) {
      onAbort();
      p.catch(() => {});
      return;
    }
    signal.addEventListener('abort', onAbort, { once: true });
    p.then(
      (v) => {
        signal.removeEventListener('abort', onAbort);
        resolve(v);
      },
      (e) => {
        signal.removeEventListener('abort', onAbort);
        reject(e);
      },
    );
  });
}

/**
 * Runs (or continues) a run until a stop criterion is met. Results for elites come from their
 * known values; everything else is simulated by `evaluate`. A generation is recorded only once
 * all its results are in, so an abort or an evaluator failure never leaves half a generation in
 * the run. On abort the run is marked 'stopped' (resumable) before the promise rejects.
 */
export async function runEvolution(opts: RunEvolutionOptions): Promise<RunFile> {
  const { run, signal, sink } = opts;
  const strategy = run.generations.length
    ? resumeStrategy(run.config, run.seed, run.generations)
    : createStrategy(run.config, run.seed);
  run.stopReason = strategy.stopReason();
  run.status = run.stopReason ? 'complete' : 'running';
  await sink?.begin(run);
  try {
    while (!strategy.stopReason()) {
      if (signal?.aborted) throw abortError(signal);
      await step(strategy, opts);
    }
  } catch (e) {
    const aborted = e instanceof Error && e.name === 'AbortError';
    // 'stopped' = interrupted but resumable: every recorded generation is complete.
    run.status = 'stopped';
    run.stopReason = aborted ? 'aborted' : 'error';
    throw e;
  } finally {
    await sink?.end(run);
  }
  return run;
}

/** One generation: simulate, tell, record, report. */
async function step(strategy: SearchStrategy, opts: RunEvolutionOptions): Promise<void> {
  const { run, evaluate, onGeneration, onProgress, signal, sink } = opts;
  const generation = strategy.generation;
  const candidates = strategy.ask();
  const todo: number[] = [];
  candidates.forEach((c, i) => {
    if (c.known === null) todo.push(i);
  });
  const total = todo.length;
  let done = 0;
  onProgress?.({ generation, done, total });
  const onResult = (j: number, r: CandidateResult) => {
    if (!(j >= 0 && j < total)) return;
    done++;
    onProgress?.({ generation, done, total, candidate: todo[j], result: r });
  };
  const genomes = todo.map((i) => candidates[i].genome.slice());
  const simulated = await raceAbort(
    Promise.resolve().then(() =>
      evaluate(strategy.config.task, genomes, onResult, {
        generation,
        island: 0,
        ...(candidates.every((c) => c.parents) && generation > 0
          ? { parents: candidates.map((c) => c.parents!.slice()) }
          : {}),
      }),
    ),
    signal,
  );
  if (!Array.isArray(simulated) || simulated.length !== total) {
    throw new Error(
      `generation ${generation}: the evaluator returned ${Array.isArray(simulated) ? simulated.length : typeof simulated} results for ${total} genomes`,
    );
  }
  if (signal?.aborted) throw abortError(signal);
  if (done < total) onProgress?.({ generation, done: total, total });

  const results: CandidateResult[] = candidates.map((c) => c.known as CandidateResult);
  todo.forEach((ci, j) => {
    results[ci] = simulated[j];
  });
  const record = strategy.tell(results);
  run.generations.push(record);
  run.best = mergeBest(
    run.best,
    record,
    candidates.map((c) => c.genome),
  );
  run.stopReason = strategy.stopReason();
  run.status = run.stopReason ? 'complete' : 'running';
  await sink?.generation(record, run);
  await onGeneration?.(record, run, candidates);
}
