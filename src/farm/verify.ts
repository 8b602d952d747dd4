/**
 * Which of a farm worker's results the coordinator simulates again to check them. The farm's
 * results are a pure function of the genome (determinism), so one re-simulation that differs
 * proves a worker wrong, whatever its reason (a forged answer, a miscompiled build, bad memory).
 *
 * The sample: each result is checked with probability `share`, decided by a hash of a salt,
 * the run, the island, the generation and the genome's position, so the choice is fixed for a
 * given salt and spread evenly over workers; the salt is drawn per coordinator session, so a
 * worker cannot know which of its answers will be checked. Which results are checked never
 * changes a result: the run is the same whatever the salt. In a worker's first
 * YOUNG_GENERATIONS generations of a session (from the run's start or whenever it joins) it also
 * has at least one result of every generation checked, so a worker that lies about everything is
 * caught in the first generation it works on: a kept result or a sampled one counts, and a worker
 * with neither has one of its results, chosen by the same salted hash (youngPick), checked with
 * the kept ones.
 */
import type { RefusedWorker } from '../core/runfile/types.ts';
import type { CandidateResult } from '../core/search/types.ts';
import type { TaskConfig } from '../core/task.ts';
import { hashString } from '../core/util/hash.ts';

/**
 * Default share of results simulated again at random (see DEFAULT in --help): about 1 in 100.
 * Every kept result is checked besides (trust.ts keptResults), which is what the run builds on;
 * the sample is for the forged results that sway selection without being kept.
 */
export const DEFAULT_VERIFY_SHARE = 0.01;
/** With refused workers answering, the run stops when no trusted worker has answered for this long. */
export const DEFAULT_STALL_MS = 60_000;
/** A worker's first generations (in a session) in each of which it has at least one result checked. */
export const YOUNG_GENERATIONS = 3;

export interface VerifyOptions {
  /** 0..1: the share of results simulated again (0: no checks at all). */
  share: number;
  /** Simulates genomes here, as a local run would (the same engine build). */
  simulate(task: TaskConfig, genomes: Float32Array[]): Promise<CandidateResult[]>;
  /** Salt of the sample (default: drawn by the caller per session). */
  salt: string;
  /** Generations of each worker under the young-run rule (default YOUNG_GENERATIONS). */
  young?: number;
}

/** A worker refused for the rest of the run: recorded in the run file (RunFile.refusedWorkers). */
export type Refusal = RefusedWorker;

/**
 * Whether result `index` of (run, island, generation) is re-simulated; for a scenario task, its
 * episode of `scenario` (each of a candidate's episodes is a result of its own, sampled apart;
 * the first scenario's sample is the whole candidate's of a task without scenarios).
 */
export function sampledForCheck(
  v: Pick<VerifyOptions, 'share' | 'salt'>,
  run: string,
  island: number,
  generation: number,
  index: number,
  scenario?: number,
): boolean {
  if (v.share <= 0) return false;
  if (v.share >= 1) return true;
  const h = hashString(`${v.salt}|${run}|${island}|${generation}|${index}${scenario ? `|s${scenario}` : ''}`);
  return parseInt(h.slice(0, 8), 16) / 0x1_0000_0000 < v.share;
}

/** The young-run rule's pick: which of the `count` results `worker` gave (run, island, generation) is checked. */
export function youngPick(
  v: Pick<VerifyOptions, 'salt'>,
  run: string,
  island: number,
  generation: number,
  worker: string,
  count: number,
): number {
  const h = hashString(`${v.salt}|${run}|${island}|${generation}|young|${worker}`);
  return parseInt(h.slice(0, 8), 16) % count;
}
