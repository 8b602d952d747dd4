/**
 * FarmEvaluator: the GA driver's evaluator, backed by BullMQ on Redis instead of local threads.
 * It plugs in where the local pool does (same evaluate/warmUp/cancel/close), so the GA, the
 * strategy and the run file do not change; results are exactly the local pool's because every
 * farm worker runs that same pool.
 *
 * One generation: its genomes go into one binary key, then one job per chunk with a
 * deterministic id. Results arrive as job return values through one QueueEvents listener.
 * Events can be missed (a reconnect, a job finished before this process started), so a
 * periodic reconciliation asks Redis for the state of every unfinished job: it takes finished
 * results, re-queues jobs that failed for transient reasons, and re-adds jobs (and the genomes
 * key) that are gone, e.g. after Redis restarted without persistence. Each chunk is taken
 * once, whichever path delivers it first, so nothing is lost or counted twice.
 */
import { Queue, QueueEvents, type Job } from 'bullmq';
import { Redis } from 'ioredis';
import { genomeLength } from '../core/control/encodings.ts';
import { AbortError, type EvaluateContext, type EvaluateFn } from '../core/search/driver.ts';
import type { CandidateResult } from '../core/search/types.ts';
import { hashString } from '../core/util/hash.ts';
import type { RunFile } from '../core/runfile/types.ts';
import type { TaskConfig } from '../core/task.ts';
import { APP_NAME, APP_VERSION } from '../core/version.ts';
import { parseRedisUrl, probe, type FarmConnection } from './connection.ts';
import { chunkHash, genomesKey, HEARTBEAT_MATCH, jobId, packGenomes, parseJobResult, PROTOCOL, QUEUE, taskHash, unpackGenomes, type JobData } from './protocol.ts';
import { HeartbeatSchema, type Heartbeat } from './heartbeat.ts';

/** The run's name in job ids: the same for a run and its resumption, different for two runs. */
export function farmRunId(run: Pick<RunFile, 'createdAt' | 'seed' | 'config'>): string {
  return hashString(`${run.createdAt}|${run.seed}|${JSON.stringify(run.config)}`);
}

/** A farm problem the user must act on (a worker refusing jobs, a job failing for good). */
export class FarmError extends Error {
  override name = 'FarmError';
}

interface FarmStatus {
  machines: number;
  workers: number;
  /** Workers whose app or engine differs from this coordinator's (they refuse its jobs). */
  incompatible: string[];
}

export interface FarmOptions {
  url: string;
  run: string;
  /** The run's engine build (engine id): workers simulate with it, or refuse. */
  engine: string;
  /** A change worth telling the user (workers joining, Redis lost, no worker). */
  onStatus?: (message: string) => void;
  /** Milliseconds between checks of workers and unfinished jobs (default 1000). */
  tickMs?: number;
  /** Reconcile when no result has arrived for this long (default 5000 ms). */
  quietMs?: number;
  /** Least genomes per job (default 1); the chunk is otherwise about a quarter of a worker's share. */
  minChunk?: number;
  /** Re-queues of one chunk after it failed for transient reasons, before the run stops (default 3). */
  maxRequeues?: number;
}

interface Chunk {
  id: string;
  data: JobData;
  done: boolean;
  requeues: number;
}

interface Generation {
  key: string;
  bytes: Buffer;
  chunks: Chunk[];
  results: CandidateResult[];
  remaining: number;
  onResult?: (i: number, r: CandidateResult) => void;
  resolve(r: CandidateResult[]): void;
  reject(e: unknown): void;
  finished: boolean;
}

const JOB_OPTIONS = {
  // Transient failures (a genomes key not yet re-written after a Redis restart) retry in the queue.
  attempts: 5,
  backoff: { type: 'fixed', delay: 1000 },
  // Removed by the coordinator once the generation is recorded; the age limit catches abandoned runs.
  removeOnComplete: { age: 86_400 },
  removeOnFail: { age: 86_400 },
} as const;

export class FarmEvaluator {
  readonly display: string;
  private readonly conn: FarmConnection;
  private readonly queue: Queue;
  private readonly events: QueueEvents;
  private readonly redis: Redis;
  private readonly app = `${APP_NAME}@${APP_VERSION}`;
  private readonly byJob = new Map<string, { gen: Generation; chunk: Chunk }>();
  private readonly inFlight = new Set<Generation>();
  /** Job ids of the last finished generation per island, removed when the next one starts. */
  private readonly lastJobs = new Map<number, { key: string; ids: string[] }>();
  private timer: ReturnType<typeof setInterval> | null = null;
  private ticking = false;
  private closed = false;
  private lastProgress = 0;
  private needReconcile = false;
  private redisLost = false;
  private noWorkerSaid = false;
  private status: FarmStatus = { machines: 0, workers: 0, incompatible: [] };
  private statusText = '';

  private constructor(private readonly opts: FarmOptions) {
    this.conn = parseRedisUrl(opts.url);
    this.display = this.conn.display;
    this.queue = new Queue(QUEUE, { connection: this.conn.bullmq });
    this.events = new QueueEvents(QUEUE, { connection: this.conn.bullmq });
    this.redis = new Redis({ ...this.conn.options, lazyConnect: true });
    // Connection errors are reported once by the status line, not as unhandled 'error' events.
    this.queue.on('error', () => {});
    this.events.on('error', () => {});
    this.redis.on('error', () => {});
    this.redis.on('close', () => {
      if (this.redisLost || this.closed) return;
      this.redisLost = true;
      this.say(`Redis at ${this.display} lost: waiting for it (unfinished jobs are re-added when it is back)`);
    });
    this.redis.on('ready', () => {
      if (!this.redisLost) return;
      this.redisLost = false;
      this.needReconcile = true;
      this.say(`Redis at ${this.display} is back: checking unfinished jobs`);
    });
    this.events.on('completed', ({ jobId: id, returnvalue }) => this.onCompleted(id, returnvalue));
    this.events.on('failed', ({ jobId: id }) => { void this.onFailed(id); });
  }

  /** Connects to Redis (failing with a clear message if it cannot) and starts watching the farm. */
  static async connect(opts: FarmOptions): Promise<FarmEvaluator> {
    await probe(parseRedisUrl(opts.url));
    const farm = new FarmEvaluator(opts);
    try {
      await farm.redis.connect();
      await Promise.all([farm.queue.waitUntilReady(), farm.events.waitUntilReady()]);
    } catch (e) {
      await farm.close();
      throw new FarmError(`cannot use Redis at ${farm.display}: ${(e as Error).message}`);
    }
    farm.timer = setInterval(() => { void farm.tick(); }, opts.tickMs ?? 1000);
    return farm;
  }

  /** Simulation slots of the compatible workers seen (the chunk size follows it). */
  get size(): number {
    return this.status.workers;
  }

  /** "2 machines, 4 workers": for the progress line. */
  describe(): string {
    const { machines, workers } = this.status;
    return `farm: ${machines} machine${machines === 1 ? '' : 's'}, ${workers} worker${workers === 1 ? '' : 's'}`;
  }

  /** Takes a first look at the workers, so the user hears at once if there are none. */
  async warmUp(): Promise<string[]> {
    await this.scanWorkers();
    return [];
  }

  evaluate: EvaluateFn = async (task, genomes, onResult, ctx) => {
    if (genomes.length === 0) return [];
    const { generation, island } = ctx ?? { generation: 0, island: 0 };
    await this.dropFinished(island);
    const gen = this.prepare(task, genomes, generation, island, onResult);
    const done = new Promise<CandidateResult[]>((resolve, reject) => {
      gen.resolve = resolve;
      gen.reject = reject;
    });
    this.inFlight.add(gen);
    for (const c of gen.chunks) this.byJob.set(c.id, { gen, chunk: c });
    this.lastProgress = Date.now();
    try {
      await this.submit(gen);
    } catch {
      // Redis is away: the reconciliation re-adds everything once it is back.
      this.needReconcile = true;
    }
    try {
      const results = await done;
      // Name the workers that did this generation now, not at the next tick: a quick generation
      // can end before the tick that would have seen them join.
      await this.scanWorkers().catch(() => {});
      return results;
    } finally {
      this.inFlight.delete(gen);
      for (const c of gen.chunks) this.byJob.delete(c.id);
      this.lastJobs.set(island, { key: gen.key, ids: gen.chunks.map((c) => c.id) });
    }
  };

  /** Rejects unfinished evaluations with an AbortError; their jobs stay queued (a resume reuses them). */
  cancel(): void {
    for (const gen of [...this.inFlight]) this.finish(gen, new AbortError('simulation cancelled'));
  }

  async close(): Promise<void> {
    this.closed = true;
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    this.cancel();
    for (const island of [...this.lastJobs.keys()]) await this.dropFinished(island).catch(() => {});
    await Promise.allSettled([this.events.close(), this.queue.close()]);
    this.redis.disconnect();
  }

  private prepare(task: TaskConfig, genomes: Float32Array[], generation: number, island: number, onResult: Generation['onResult']): Generation {
    const floats = genomeLength(task);
    const n = genomes.length;
    const bytes = Buffer.from(packGenomes(genomes, floats).buffer);
    // Same rule as the pool's batches: about four chunks per simulation slot; never below minChunk.
    const size = Math.max(this.opts.minChunk ?? 1, Math.ceil(n / (Math.max(1, this.status.workers) * 4)));
    const hash = taskHash(task);
    const key = genomesKey(this.opts.run, island, generation);
    const chunks: Chunk[] = [];
    for (let start = 0; start < n; start += size) {
      const count = Math.min(size, n - start);
      const packed = unpackGenomes(bytes.subarray(start * floats * 4, (start + count) * floats * 4));
      const data: JobData = {
        v: PROTOCOL, run: this.opts.run, island, generation, start, count, floats, total: n,
        chunkHash: chunkHash(packed), task, taskHash: hash, app: this.app, engine: this.opts.engine,
      };
      chunks.push({ id: jobId(this.opts.run, island, generation, start, count), data, done: false, requeues: 0 });
    }
    return { key, bytes, chunks, results: new Array(n), remaining: n, onResult, resolve: () => {}, reject: () => {}, finished: false };
  }

  /** Genomes first, then the jobs (an existing id is kept as it is: that is how a resume reuses them). */
  private async submit(gen: Generation): Promise<void> {
    await this.redis.set(gen.key, gen.bytes, 'EX', 86_400);
    await this.queue.addBulk(gen.chunks.map((c) => ({ name: 'evaluate', data: c.data, opts: { ...JOB_OPTIONS, jobId: c.id } })));
    // Jobs that already existed (finished before a coordinator restart) send no new event.
    await this.reconcile(gen);
  }

  private onCompleted(id: string, value: unknown): void {
    const entry = this.byJob.get(id);
    if (!entry || entry.chunk.done || entry.gen.finished) return;
    this.accept(entry.gen, entry.chunk, value);
  }

  private async onFailed(id: string): Promise<void> {
    const entry = this.byJob.get(id);
    if (!entry || entry.chunk.done || entry.gen.finished) return;
    try {
      const job = await this.queue.getJob(id);
      if (job && (await job.getState()) === 'failed') await this.handleFailed(entry.gen, entry.chunk, job);
    } catch {
      this.needReconcile = true;
    }
  }

  private accept(gen: Generation, chunk: Chunk, value: unknown): void {
    let results: CandidateResult[];
    try {
      results = parseJobResult(value, chunk.data, `job ${chunk.id}`).results;
    } catch (e) {
      this.finish(gen, new FarmError((e as Error).message));
      return;
    }
    chunk.done = true;
    this.lastProgress = Date.now();
    try {
      results.forEach((r, k) => {
        const i = chunk.data.start + k;
        gen.results[i] = r;
        gen.onResult?.(i, r);
      });
    } catch (e) {
      this.finish(gen, e);
      return;
    }
    gen.remaining -= results.length;
    if (gen.remaining === 0) this.finish(gen, null);
  }

  /**
   * A job in the failed set. Refusals and malformed jobs (a worker of another version) stop
   * the run: results must never mix. Anything else (a worker that died too often, a key that
   * was missing) is put back in the queue a few times.
   */
  private async handleFailed(gen: Generation, chunk: Chunk, job: Job): Promise<void> {
    const reason = job.failedReason ?? 'unknown reason';
    if (/^(refused|malformed)\b/.test(reason) || chunk.requeues >= (this.opts.maxRequeues ?? 3)) {
      this.finish(gen, new FarmError(`job ${chunk.id} failed: ${reason}`));
      return;
    }
    chunk.requeues++;
    this.say(`job ${chunk.id} failed (${reason}): queued again (${chunk.requeues})`);
    await job.retry('failed');
  }

  private finish(gen: Generation, err: unknown): void {
    if (gen.finished) return;
    gen.finished = true;
    if (err === null) gen.resolve(gen.results);
    else gen.reject(err);
  }

  /** Asks Redis about every unfinished job of `gen` and acts on what it finds. */
  private async reconcile(gen: Generation): Promise<void> {
    if (gen.finished) return;
    if (!(await this.redis.exists(gen.key))) await this.redis.set(gen.key, gen.bytes, 'EX', 86_400);
    const pending = gen.chunks.filter((c) => !c.done);
    const missing: Chunk[] = [];
    for (let i = 0; i < pending.length; i += 256) {
      await Promise.all(pending.slice(i, i + 256).map(async (c) => {
        const job = await this.queue.getJob(c.id);
        if (!job) { missing.push(c); return; }
        const state = await job.getState();
        if (c.done || gen.finished) return;
        if (state === 'completed') this.accept(gen, c, job.returnvalue);
        else if (state === 'failed') await this.handleFailed(gen, c, job);
      }));
    }
    if (missing.length && !gen.finished) {
      await this.queue.addBulk(missing.map((c) => ({ name: 'evaluate', data: c.data, opts: { ...JOB_OPTIONS, jobId: c.id } })));
    }
  }

  /** Removes the genomes and jobs of the island's previous generation (recorded by now). */
  private async dropFinished(island: number): Promise<void> {
    const last = this.lastJobs.get(island);
    if (!last) return;
    this.lastJobs.delete(island);
    try {
      await this.redis.del(last.key);
      await Promise.all(last.ids.map((id) => this.queue.remove(id)));
    } catch {
      // Left to the age limit of the jobs and the key.
    }
  }

  private async scanWorkers(): Promise<void> {
    const beats: Heartbeat[] = [];
    let cursor = '0';
    do {
      const [next, keys] = await this.redis.scan(cursor, 'MATCH', HEARTBEAT_MATCH, 'COUNT', 1000);
      cursor = next;
      if (keys.length) {
        for (const text of await this.redis.mget(...keys)) {
          if (text === null) continue;
          try {
            const b = HeartbeatSchema.safeParse(JSON.parse(text));
            if (b.success) beats.push(b.data);
          } catch { /* not JSON: not a worker of ours */ }
        }
      }
    } while (cursor !== '0');
    const ok = beats.filter((b) => b.app === this.app && b.engines.includes(this.opts.engine));
    const status: FarmStatus = {
      machines: new Set(ok.map((b) => b.host)).size,
      workers: ok.reduce((n, b) => n + b.slots, 0),
      incompatible: beats.filter((b) => !ok.includes(b)).map((b) => `${b.host}:${b.pid} (${b.app}, ${b.engines.join(' or ')})`).sort(),
    };
    this.status = status;
    const text = this.describe() + (status.incompatible.length ? `; incompatible workers (they refuse this run's jobs): ${status.incompatible.join(', ')}` : '');
    if (text !== this.statusText) {
      this.statusText = text;
      if (status.workers > 0 || status.incompatible.length) this.say(text);
    }
    if (status.workers === 0 && !this.noWorkerSaid) {
      this.noWorkerSaid = true;
      this.say(`no farm worker is connected to ${this.display}; jobs wait in the queue until one starts: npm run farm-worker -- ${this.display}`);
    }
    if (status.workers > 0) this.noWorkerSaid = false;
  }

  private async tick(): Promise<void> {
    if (this.ticking) return;
    this.ticking = true;
    try {
      await this.scanWorkers();
      const quiet = Date.now() - this.lastProgress >= (this.opts.quietMs ?? 5000);
      if (this.inFlight.size && (this.needReconcile || quiet)) {
        this.needReconcile = false;
        for (const gen of [...this.inFlight]) await this.reconcile(gen);
        this.lastProgress = Date.now();
      }
    } catch {
      // Redis is unreachable: the 'close' handler has said so; try again next tick.
      this.needReconcile = true;
    } finally {
      this.ticking = false;
    }
  }

  private say(message: string): void {
    this.opts.onStatus?.(message);
  }
}
