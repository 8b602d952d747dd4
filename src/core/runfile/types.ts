/**
 * Run file format: a run stored as an event log. Config + seed + every candidate's recorded
 * result are enough to rebuild any generation's genomes (the GA is deterministic); the best
 * genomes are also kept verbatim so a champion replays even if the operators change later.
 */
import type { RunConfig } from '../search/settings.ts';
import type { GenerationRecord } from '../search/types.ts';

export type { RunConfig } from '../search/settings.ts';
export type { GenerationRecord, GenerationStats } from '../search/types.ts';

export const RUN_FORMAT = 'ragdoll-ga-run';
/**
 * Version 2 added config.ga.strategy and config.ga.cmaes (CMA-ES beside the GA), version 3
 * config.ga.islands (the island model). Older files still read: their configs get the defaults
 * (a GA run on one population), and they are upgraded in memory.
 * Version 4 added each generation's best candidate's gait report (GenerationRecord.bestGait);
 * older files have none.
 * Version 5 added the task's pushes, ground, scenarios, waypoints and encoding.targetSpeed (all
 * optional: absent is the task as before), the best candidate's gait quality figures
 * (bestQuality) and, for tasks with scenarios, each candidate's fitness per scenario
 * (scenarioFitness) and the best's outcome in each (bestScenarios); older files have none and
 * replay unchanged.
 * Version 6 added what a farm run's trust record needs: every refused worker with the kind of
 * refusal (`kind`: a result that differed from its re-simulation, a malformed result, another
 * version or protocol, a coded refusal; island and index only for a differing result), the
 * generations redone after a worker was caught (`redone`), and each generation's optional
 * `parents` (per candidate, the indices of its parents in the previous generation). Older files
 * have none of them; their refusals (all of a differing result) read as `kind: 'differs'`
 * (migrate.ts).
 */
export const RUN_VERSION = 6;

/** How many of the run's best genomes are kept verbatim. */
export const BEST_KEEP = 3;

export interface BestGenome {
  generation: number;
  candidate: number;
  fitness: number;
  /** base64 of the genome's float32 values, little-endian. */
  genome: string;
}

export type RunStatus = 'running' | 'complete' | 'stopped';

export interface RunFile {
  format: 'ragdoll-ga-run';
  version: typeof RUN_VERSION;
  app: { name: string; version: string };
  engine: string;
  createdAt: string;
  config: RunConfig;
  seed: number;
  /** running: may continue; complete: a stop criterion was met; stopped: interrupted (resumable). */
  status: RunStatus;
  /** 'generations' | 'target' | 'stagnation' when complete, 'aborted' when stopped, else null. */
  stopReason: string | null;
  generations: GenerationRecord[];
  /** Top few distinct genomes of the whole run, best first, verbatim. */
  best: BestGenome[];
  /**
   * Farm workers refused during the run (none of their results is in the file: what they gave
   * was discarded and simulated again by others). Optional: absent in files without a refusal,
   * and in every file written before the field existed.
   */
  refusedWorkers?: RefusedWorker[];
  /**
   * Generations discarded and simulated again because a refused worker's results had been used
   * in them (v6). Absent when none was redone.
   */
  redone?: RedoneGenerations[];
}

/** Why a farm worker was refused for the rest of a run. */
export const REFUSAL_KINDS = ['differs', 'malformed', 'incompatible', 'refused'] as const;
/**
 * differs: a result differed from its re-simulation; malformed: a result the protocol's checks
 * refuse; incompatible: another protocol, app version, engine build or task schema (from its
 * heartbeat or its answer); refused: the worker refused a job with a coded reason.
 */
export type RefusalKind = (typeof REFUSAL_KINDS)[number];

export interface RefusedWorker {
  /** As the worker named itself (host:pid). */
  worker: string;
  kind: RefusalKind;
  /** The generation being evaluated when it was refused. */
  generation: number;
  /** differs: the island and the genome's position among the generation's simulated genomes. */
  island?: number;
  index?: number;
  reason: string;
}

/** Generations `from` through `through` were discarded and simulated again after `worker` was refused. */
export interface RedoneGenerations {
  worker: string;
  from: number;
  through: number;
}

/** A run file (or a value claiming to be one) is unusable; the message names the field path and problem. */
export class RunFileError extends Error {
  override name = 'RunFileError';
  /** One entry per problem, each "path: message" (without the source prefix). */
  readonly problems: string[];
  constructor(problems: string | string[], source?: string) {
    const list = Array.isArray(problems) ? problems : [problems];
    super(list.map((p) => (source ? `${source}: ${p}` : p)).join('\n'));
    this.problems = list;
  }
}
