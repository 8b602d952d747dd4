/**
 * A farm worker: one process per machine, hosting the project's own simulation pool and
 * taking evaluation jobs from the farm's queue. It runs exactly the pool a local run uses, so
 * a genome's result is the same bit for bit wherever it is simulated.
 *
 * Every job is validated before anything is read for it; a malformed job, or one made by
 * another app version, engine build or task schema, fails with a coded message (UnrecoverableError:
 * no retries) and the worker goes on with the next job. Simulation runs in the pool's threads,
 * never on this process's event loop, so BullMQ's lock renewals keep running during long
 * episodes and a live worker's job is never mistaken for a stalled one.
 */
import { hostname } from 'node:os';
import { UnrecoverableError, Worker, type Job } from 'bullmq';
import { Redis } from 'ioredis';
import { genomeLength } from '../core/control/encodings.ts';
import { parseTask } from '../core/task.ts';
import { scenarioTasks } from '../core/scenario/scenarios.ts';
import { APP_NAME, APP_VERSION } from '../core/version.ts';
import { ENGINE_BUILDS, loadEngine } from '../sim/engines.ts';
import { createNodePool } from '../workers/node-pool.ts';
import type { SimPool } from '../workers/pool.ts';
import { parseRedisUrl, probe } from './connection.ts';
import { safeText } from '../core/text.ts';
import { HEARTBEAT_EVERY_MS, HEARTBEAT_TTL_S, type Heartbeat } from './heartbeat.ts';
import {
  chunkHash,
  encodeResult,
  genomesKey,
  heartbeatKey,
  jobFailureText,
  jobId,
  parseJobData,
  parseJobFailure,
  PROTOCOL,
  QUEUE,
  taskHash,
  unpackGenomes,
  type JobFailureCode,
} from './protocol.ts';

/**
 * Lock settings: a job whose worker died (kill -9, power loss) goes back to the queue once its
 * lock expires and the next stalled check runs, ~4-5.5 s (measured: npm run bench farm kill),
 * instead of BullMQ's default ~60 s; with a 5 s lock it took up to 6.6 s on a loaded machine.
 * The lock is renewed every lockDuration / 2 on the event loop, which simulation never blocks
 * (it runs in the pool's threads), so a live worker keeps its jobs however long an episode is.
 */
export const LOCK_DURATION_MS = 4000;
export const STALLED_INTERVAL_MS = 1000;
/** A job may lose its worker this often before BullMQ fails it (the coordinator then re-queues it). */
export const MAX_STALLED = 3;

/** Genomes per pool batch: more than any job holds, so a job is one batch. */
const MAX_BATCH = 1_000_000;
/** The longest timer Node keeps (~24.8 days): in effect, threads are never shut down for idling. */
const KEEP_THREADS_MS = 2 ** 31 - 1;
/**
 * A generation's genomes up to this size are read whole by the first of its jobs that a worker
 * takes, and its later jobs read that copy: one round trip per generation instead of one per
 * job. Larger ones (big torque populations) are read slice by slice, so no worker pulls a
 * whole large generation through the network for a few genomes.
 */
export const GENOMES_CACHE_BYTES = 1 << 20;

export interface FarmWorkerOptions {
  url: string;
  /** Simulation threads (the pool size) and so concurrent jobs. */
  workers: number;
  log?: (line: string) => void;
}

export interface FarmWorker {
  /** host:pid */
  readonly id: string;
  /** Engine builds it simulates (ids). */
  readonly engines: readonly string[];
  /** Finishes running jobs (or abandons them with force), then disconnects. */
  close(force?: boolean): Promise<void>;
}

export async function startFarmWorker(opts: FarmWorkerOptions): Promise<FarmWorker> {
  const log = opts.log ?? (() => {});
  const conn = parseRedisUrl(opts.url);
  await probe(conn);
  const app = `${APP_NAME}@${APP_VERSION}`;
  const id = `${hostname()}:${process.pid}`;
  // One batch per job: the coordinator already cut the generation by the pool's chunking rule,
  // so cutting a job again only adds thread round trips; and threads stay up between runs (a
  // farm worker is there to simulate: restarting an engine would delay the next run's start).
  const pool = createNodePool(opts.workers, { batchSize: MAX_BATCH, idleMs: KEEP_THREADS_MS });
  let redis: Redis | null = null;
  let worker: Worker | null = null;
  try {
    await pool.warmUp();
    // Every installed build: a run is simulated with the build it was made with.
    const engines: string[] = [];
    for (const b of ENGINE_BUILDS) engines.push((await loadEngine(b.package)).id);
    redis = new Redis({ ...conn.options, lazyConnect: true });
    redis.on('error', () => {});
    await redis.connect();
    const beat: Heartbeat = { host: hostname(), pid: process.pid, slots: opts.workers, app, engines };
    const r = redis;
    const sendBeat = () => r.set(heartbeatKey(id), JSON.stringify(beat), 'EX', HEARTBEAT_TTL_S).catch(() => {});
    await sendBeat();
    const beats = setInterval(sendBeat, HEARTBEAT_EVERY_MS);
    const genomes = new GenomesCache(r);
    const process_ = (job: Job) => processJob(job, { pool, app, engines, id, genomes });
    worker = new Worker(QUEUE, process_, {
      connection: conn.bullmq,
      concurrency: opts.workers,
      lockDuration: LOCK_DURATION_MS,
      stalledInterval: STALLED_INTERVAL_MS,
      maxStalledCount: MAX_STALLED,
      name: id,
    });
    worker.on('error', () => {});
    // Job ids and messages quote Redis data: escaped and bounded before they reach the terminal.
    worker.on('failed', (job, err) =>
      log(`job ${safeText(job?.id ?? '?', 120)} failed: ${safeText(parseJobFailure(err.message).message, 600)}`),
    );
    await worker.waitUntilReady();
    log(
      `farm worker ${id}: ${opts.workers} simulation worker${opts.workers === 1 ? '' : 's'} (${app}; ${engines.join(', ')}) on ${conn.display}`,
    );
    const w = worker;
    let closing: Promise<void> | null = null;
    return {
      id,
      engines,
      close: (force = false) =>
        (closing ??= (async () => {
          clearInterval(beats);
          await w.close(force).catch(() => {});
          await r.del(heartbeatKey(id)).catch(() => {});
          r.disconnect();
          await pool.close();
        })()),
    };
  } catch (e) {
    await worker?.close(true).catch(() => {});
    redis?.disconnect();
    await pool.close();
    throw e;
  }
}

/**
 * The genomes of the generation a worker is on, read whole once (GENOMES_CACHE_BYTES at most)
 * and shared by that generation's jobs; one entry, replaced by the next generation's key.
 */
export class GenomesCache {
  private entry: { key: string; bytes: Promise<Buffer> } | null = null;
  constructor(private readonly redis: Redis) {}

  /**
   * Bytes [from, to) of `key`, a generation of `total` bytes; shorter when the key is missing or
   * short (then nothing is kept, so a retry reads Redis again). `fresh` reads Redis even when a
   * copy is kept (a copy that fails the job's hash is never trusted over Redis).
   */
  async slice(key: string, total: number, from: number, to: number, fresh = false): Promise<Buffer> {
    if (total > GENOMES_CACHE_BYTES) return this.redis.getrangeBuffer(key, from, to - 1);
    if (fresh || this.entry?.key !== key) {
      const bytes = this.redis.getBuffer(key).then((b) => b ?? Buffer.alloc(0));
      this.entry = { key, bytes };
      // A failed read is not kept: the job fails with it and its retry reads again.
      bytes.catch(() => this.forget(key, bytes));
    }
    const entry = this.entry!;
    const whole = await entry.bytes;
    const part = whole.subarray(from, to);
    if (part.length !== to - from) this.forget(key, entry.bytes);
    return part;
  }

  private forget(key: string, bytes: Promise<Buffer>): void {
    if (this.entry?.key === key && this.entry.bytes === bytes) this.entry = null;
  }
}

interface Context {
  genomes: GenomesCache;
  pool: SimPool;
  app: string;
  engines: readonly string[];
  id: string;
}

/** A job failed for good (no retries), with its code for the coordinator to read. */
function refusal(code: JobFailureCode, message: string): UnrecoverableError {
  return new UnrecoverableError(jobFailureText(code, message));
}

/** One job: validate, refuse what must not mix, read the slice of genomes, simulate, answer. */
async function processJob(job: Job, ctx: Context) {
  // Another protocol's job is refused by its version first: its fields may mean something else.
  const v = job.data && typeof job.data === 'object' ? (job.data as { v?: unknown }).v : undefined;
  if (typeof v === 'number' && v !== PROTOCOL) {
    throw refusal(
      'refused',
      `refused by ${ctx.id}: job ${safeText(String(job.id), 120)} speaks farm protocol ${v}, this worker protocol ${PROTOCOL} (run the same version of ragdoll-ga on the coordinator and every worker)`,
    );
  }
  let data;
  try {
    data = parseJobData(job.data);
  } catch (e) {
    throw refusal(
      'malformed',
      `malformed job ${job.id} (refused by ${ctx.id}; protocol ${PROTOCOL}): ${(e as Error).message.replace(/\n/g, '; ')}`,
    );
  }
  if (data.app !== ctx.app || !ctx.engines.includes(data.engine)) {
    throw refusal(
      'refused',
      `refused by ${ctx.id}: the job comes from ${data.app} with ${data.engine}, this worker runs ${ctx.app} with ${ctx.engines.join(' or ')}; results of different builds must not mix (run the same version everywhere)`,
    );
  }
  let task;
  try {
    task = parseTask(data.task, 'job.task');
  } catch (e) {
    throw refusal(
      'malformed',
      `malformed job ${job.id} (refused by ${ctx.id}): ${(e as Error).message.replace(/\n/g, '; ')}`,
    );
  }
  if (taskHash(task) !== data.taskHash) {
    throw refusal(
      'refused',
      `refused by ${ctx.id}: this worker reads the job's task with hash ${taskHash(task)}, the coordinator with ${data.taskHash} (a different task schema or defaults)`,
    );
  }
  if (genomeLength(task) !== data.floats)
    throw refusal(
      'malformed',
      `malformed job ${job.id}: ${data.floats} floats per genome, the task needs ${genomeLength(task)}`,
    );
  if (job.id !== jobId(data.run, data.island, data.generation, data.start, data.count, data.scenario))
    throw refusal('malformed', `malformed job ${job.id}: the id does not match its data`);
  const scenarios = task.scenarios?.length ?? 0;
  if (data.scenario !== undefined && data.scenario >= scenarios)
    throw refusal(
      'malformed',
      `malformed job ${job.id}: scenario ${data.scenario} of a task with ${scenarios ? `${scenarios} scenarios (0-${scenarios - 1})` : 'no scenarios'}`,
    );
  // One scenario's episode (the coordinator combines a candidate's scenarios): an ordinary task of its own.
  const episodeTask = data.scenario === undefined ? task : scenarioTasks(task)[data.scenario];

  const bytesPer = data.floats * 4;
  const key = genomesKey(data.run, data.island, data.generation);
  const read = (fresh: boolean) =>
    ctx.genomes.slice(key, data.total * bytesPer, data.start * bytesPer, (data.start + data.count) * bytesPer, fresh);
  let bytes = await read(false);
  // Missing (e.g. Redis restarted): an ordinary error, so the job is retried after the coordinator re-writes the key.
  if (bytes.length !== data.count * bytesPer)
    throw new Error(
      `genomes key ${key} holds ${bytes.length} bytes for this job's ${data.count} genomes (${data.count * bytesPer} needed)`,
    );
  let packed = unpackGenomes(bytes);
  // A kept copy that fails the hash is read again from Redis before the job is refused.
  if (chunkHash(packed) !== data.chunkHash) {
    bytes = await read(true);
    packed = unpackGenomes(bytes);
  }
  if (bytes.length !== data.count * bytesPer || chunkHash(packed) !== data.chunkHash)
    throw refusal(
      'malformed',
      `malformed job ${job.id}: the genomes in ${key} hash to ${chunkHash(packed)}, the job expects ${data.chunkHash}`,
    );
  const genomes = Array.from({ length: data.count }, (_, i) => packed.subarray(i * data.floats, (i + 1) * data.floats));
  const results = await ctx.pool.evaluate(episodeTask, genomes, { engine: data.engine });
  return { v: PROTOCOL, chunkHash: data.chunkHash, worker: ctx.id, results: results.map(encodeResult) };
}
