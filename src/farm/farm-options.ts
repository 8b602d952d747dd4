/** How a FarmEvaluator is set up (the CLI's --farm flags become these). */
import type { RedoneGenerations, RunFile } from '../core/runfile/types.ts';
import { hashString } from '../core/util/hash.ts';
import type { Refusal, VerifyOptions } from './verify.ts';

/** The run's name in job ids: the same for a run and its resumption, different for two runs. */
export function farmRunId(run: Pick<RunFile, 'createdAt' | 'seed' | 'config'>): string {
  return hashString(`${run.createdAt}|${run.seed}|${JSON.stringify(run.config)}`);
}

export interface FarmOptions {
  url: string;
  run: string;
  /** The run's engine build (engine id): workers simulate with it, or refuse. */
  engine: string;
  /** A change worth telling the user (workers joining, Redis lost, no worker, a refusal). */
  onStatus?: (message: string) => void;
  /** Milliseconds between checks of workers and unfinished jobs (default 1000). */
  tickMs?: number;
  /** Reconcile when no result has arrived for this long (default 5000 ms). */
  quietMs?: number;
  /** Least genomes per job (default 1); the chunk is otherwise about a quarter of a worker's share. */
  minChunk?: number;
  /** Re-queues of one chunk after it failed for nobody's fault (a crash), before the run stops (default 3). */
  maxRequeues?: number;
  /** Re-simulates results here: the kept ones and a share of the rest; a worker whose result differs is refused. */
  verify?: VerifyOptions;
  /**
   * Positions (in the call's genomes) of the results of `generation` that would be kept (trust.ts
   * keptResults); re-simulated before the generation is returned. Needs `verify`.
   */
  kept?: (generation: number, fitness: readonly number[]) => number[];
  /** Workers refused and generations redone earlier in this run (the run file's). */
  refused?: readonly Refusal[];
  redone?: readonly RedoneGenerations[];
  /** With refused workers answering, stop when no trusted worker has answered for this long (default 60 s). */
  stallMs?: number;
}
