/**
 * How a generation goes out as jobs: which genomes each job names, its deterministic id, its
 * data, the BullMQ options every job shares, and a chunk's state on the coordinator's side.
 * No Redis here: the coordinator (coordinator.ts) submits what this lays out.
 *
 * A task without scenarios: the genomes still needed, cut into chunks by the pool's chunking
 * rule (contiguous runs of needed genomes, each cut by `chunkSize`). A task with scenarios goes
 * out as (candidate, scenario) units: every candidate's first scenario in such chunks, then one
 * job per later scenario of each candidate past the gate (`episodePlan`, core/scenario/plan.ts), so a few long
 * candidates still spread over every worker.
 */
import { genomeLength } from '../core/control/encodings.ts';
import { scenarioPlan } from '../core/scenario/plan.ts';
import type { TaskConfig } from '../core/task.ts';
import { chunkSize, spans } from '../workers/evaluator.ts';
import { chunkHash, jobId, PROTOCOL, taskHash, unpackGenomes, type JobData } from './protocol.ts';

/** Jobs and genome keys of an abandoned run stay this long (seconds) before Redis drops them. */
export const KEEP_SECONDS = 86_400;

/** The options of every job the coordinator adds. */
export const JOB_OPTIONS = {
  // Transient failures (a genomes key not yet re-written after a Redis restart) retry in the queue.
  attempts: 5,
  backoff: { type: 'fixed', delay: 1000 },
  // Removed by the coordinator once the generation is recorded; the age limit catches abandoned runs.
  removeOnComplete: { age: KEEP_SECONDS },
  removeOnFail: { age: KEEP_SECONDS },
} as const;

/**
 * Where a chunk is: queued (its job waits for an answer, or is being simulated), requeuing (a
 * remove-and-add of its job is under way: an answer read meanwhile is the old one's), or done
 * (its results were taken, from `worker`).
 */
export type ChunkState =
  { readonly kind: 'queued' } | { readonly kind: 'requeuing' } | { readonly kind: 'done'; readonly worker: string };

export interface Chunk {
  readonly id: string;
  readonly data: JobData;
  /** What its genomes simulate: the task, or for a scenario unit that scenario's task. */
  readonly episodeTask: TaskConfig;
  /** Which of a candidate's episodes its results are: the scenario, 0 for a task without scenarios. */
  readonly slot: number;
  state: ChunkState;
  /** Re-queues after failures that were nobody's fault (a crash, a key missing). */
  requeues: number;
  /** Answers of refused workers thrown away (each re-queue of those waits a little longer). */
  thrownAway: number;
}

/**
 * Which episodes make a candidate's result: the whole task (one slot), or the first scenario
 * and, if it passes the gate, every later one.
 */
export interface EpisodePlan {
  readonly tasks: readonly TaskConfig[];
  readonly scenarios: boolean;
  /** Slots simulated after the first, given the first's fitness. */
  later(firstFitness: number): readonly number[];
}

/** The farm's view of core/scenario/plan.ts, the one plan evaluate() and the pool's units follow too. */
export function episodePlan(task: TaskConfig): EpisodePlan {
  const plan = scenarioPlan(task);
  return { tasks: plan.tasks, scenarios: task.scenarios !== undefined, later: (f) => plan.later(f) };
}

/** What every job of one generation shares. */
export interface GenerationLayout {
  run: string;
  island: number;
  generation: number;
  task: TaskConfig;
  plan: EpisodePlan;
  /** The generation's genomes, packed (protocol.ts packGenomes). */
  bytes: Uint8Array;
  /** "name@version" and the engine build: the worker refuses a job of another. */
  app: string;
  engine: string;
}

/** The job of genomes start..start+count-1, of one scenario (`slot` of a scenario task) or the whole task. */
export function chunkOf(
  g: GenerationLayout,
  start: number,
  count: number,
  slot: number,
  hash = taskHash(g.task),
): Chunk {
  const floats = genomeLength(g.task);
  const packed = unpackGenomes(g.bytes.subarray(start * floats * 4, (start + count) * floats * 4));
  const scenario = g.plan.scenarios ? slot : undefined;
  const data: JobData = {
    v: PROTOCOL,
    run: g.run,
    island: g.island,
    generation: g.generation,
    start,
    count,
    floats,
    total: g.bytes.length / (floats * 4),
    ...(scenario === undefined ? {} : { scenario }),
    chunkHash: chunkHash(packed),
    task: g.task,
    taskHash: hash,
    app: g.app,
    engine: g.engine,
  };
  return {
    id: jobId(g.run, g.island, g.generation, start, count, scenario),
    data,
    episodeTask: g.plan.tasks[slot],
    slot,
    state: { kind: 'queued' },
    requeues: 0,
    thrownAway: 0,
  };
}

/**
 * The first jobs of a generation: the genomes in `needed` (ascending), in contiguous runs cut by
 * the pool's chunking rule over `slots` simulation slots, never below `minChunk` genomes. All
 * genomes needed: the same chunks (and ids) as the pool's batches.
 */
export function firstChunks(g: GenerationLayout, needed: readonly number[], slots: number, minChunk: number): Chunk[] {
  const size = chunkSize(needed.length, slots, minChunk);
  const hash = taskHash(g.task);
  const out: Chunk[] = [];
  for (let k = 0; k < needed.length;) {
    let j = k;
    while (j + 1 < needed.length && needed[j + 1] === needed[j] + 1) j++;
    for (const s of spans(j - k + 1, size)) out.push(chunkOf(g, needed[k] + s.start, s.count, 0, hash));
    k = j + 1;
  }
  return out;
}

/** The later-scenario units of candidate `i` (one job each), given its first scenario's fitness. */
export function laterChunks(g: GenerationLayout, i: number, firstFitness: number): Chunk[] {
  return g.plan.later(firstFitness).map((slot) => chunkOf(g, i, 1, slot));
}

/** Chunks as BullMQ's addBulk takes them (the id is the chunk's: an existing job is kept as it is). */
export function bulkJobs(chunks: readonly Chunk[]) {
  return chunks.map((c) => ({ name: 'evaluate', data: c.data, opts: { ...JOB_OPTIONS, jobId: c.id } }));
}
