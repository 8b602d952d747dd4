/**
 * The coordinator's side of Redis: its connections (the BullMQ queue, one QueueEvents listener,
 * a plain client for genome keys and heartbeats) and the jobs' lifecycle there: submit a
 * generation (genomes key and jobs in one round trip), add and re-queue jobs, reconcile a
 * generation (ask for the state of every unfinished job), drop a recorded generation's jobs and
 * key, and close within a deadline when Redis is gone. What a delivered result means is the
 * coordinator's.
 */
import { Queue, QueueEvents, type Job } from 'bullmq';
import { Redis } from 'ioredis';
import type { FarmConnection } from './connection.ts';
import { QUEUE } from './protocol.ts';
import { bulkJobs, JOB_OPTIONS, KEEP_SECONDS, type Chunk } from './job-layout.ts';
import type { FarmGeneration } from './farm-generation.ts';

/** Cleanups give up after this long when Redis does not answer (Ctrl-C with Redis down must not hang). */
const CLOSE_DEADLINE_MS = 1000;

function within<T>(p: Promise<T>, ms: number): Promise<T | undefined> {
  return Promise.race([p, new Promise<undefined>((resolve) => setTimeout(() => resolve(undefined), ms).unref())]);
}

export interface QueueHandlers {
  completed(id: string, value: unknown): void;
  failed(id: string): void;
  /** Redis went away (once), or is back. */
  lost(): void;
  back(): void;
}

export class FarmQueue {
  readonly queue: Queue;
  readonly redis: Redis;
  private readonly events: QueueEvents;
  /** Job ids of the last finished generation per island, removed when the next one starts. */
  private readonly lastJobs = new Map<number, { key: string; ids: string[] }>();
  /** Islands whose first generation of this session was submitted (later ones cannot have older jobs). */
  private readonly submitted = new Set<number>();
  private readonly submittedKeys = new Set<string>();
  /** Clean-ups and re-queues still running (close waits for them, within a deadline). */
  private readonly background = new Set<Promise<unknown>>();
  lostRedis = false;
  private closed = false;

  constructor(conn: FarmConnection, on: QueueHandlers) {
    this.queue = new Queue(QUEUE, { connection: conn.bullmq });
    this.events = new QueueEvents(QUEUE, { connection: conn.bullmq });
    this.redis = new Redis({ ...conn.options, lazyConnect: true });
    // Connection errors are reported once by the status line, not as unhandled 'error' events.
    this.queue.on('error', () => {});
    this.events.on('error', () => {});
    this.redis.on('error', () => {});
    this.redis.on('close', () => {
      if (this.lostRedis || this.closed) return;
      this.lostRedis = true;
      on.lost();
    });
    this.redis.on('ready', () => {
      if (!this.lostRedis) return;
      this.lostRedis = false;
      on.back();
    });
    this.events.on('completed', ({ jobId: id, returnvalue }) => on.completed(id, returnvalue));
    this.events.on('failed', ({ jobId: id }) => on.failed(id));
  }

  async connect(): Promise<void> {
    await this.redis.connect();
    await Promise.all([this.queue.waitUntilReady(), this.events.waitUntilReady()]);
  }

  track(p: Promise<unknown>): void {
    this.background.add(p);
    void p.finally(() => this.background.delete(p));
  }

  /**
   * Genomes first, then the jobs (an existing id is kept as it is: that is how a resume reuses
   * them), in one round trip: both go out on the queue's own connection, which Redis serves in
   * order, so the genomes key exists before any job that names it. True when the generation must
   * be reconciled at once (it may find jobs of an earlier session).
   */
  async submit(gen: FarmGeneration): Promise<boolean> {
    // BullMQ's client for this queue: ioredis behind a proxy that passes SET's arguments through.
    const client = (await this.queue.getBackend().client) as unknown as Redis;
    const written = client.set(gen.key, Buffer.from(gen.layout.bytes), 'EX', KEEP_SECONDS);
    const added = this.queue.addBulk(bulkJobs(gen.chunks));
    await Promise.all([written, added]);
    // Jobs that already existed (finished before a coordinator restart) send no new event. Only
    // the first generation an island submits in this session can find such jobs: an earlier
    // session submitted a generation only after recording the one before. Later generations are
    // watched by the events (and the reconciliation after a reconnect or a quiet spell).
    const routine = this.submitted.has(gen.island) && !this.submittedKeys.has(gen.key);
    this.submittedKeys.add(gen.key);
    gen.resumable = !routine;
    return !routine;
  }

  /** The island's first generation of this session was reconciled. */
  submittedFirst(island: number): void {
    this.submitted.add(island);
  }

  async add(chunks: readonly Chunk[]): Promise<void> {
    await this.queue.addBulk(bulkJobs(chunks));
  }

  /**
   * Removes the job's answer and adds the job again (same id, same data), for another worker.
   * A job a refused worker keeps answering waits a little longer each time (up to 1 s), so an
   * instant refuser cannot keep the coordinator, Redis and itself busy in a loop while the
   * trusted workers finish what they simulate and come for it.
   */
  requeue(gen: FarmGeneration, chunk: Chunk, onError: () => void): void {
    if (chunk.state.kind === 'requeuing') return;
    chunk.state = { kind: 'requeuing' };
    const delay = Math.min(1000, 100 * chunk.thrownAway);
    this.track(
      (async () => {
        try {
          await this.queue.remove(chunk.id);
          if (!gen.collector.done)
            await this.queue.add('evaluate', chunk.data, {
              ...JOB_OPTIONS,
              jobId: chunk.id,
              ...(delay ? { delay } : {}),
            });
        } catch {
          // The reconciliation re-adds a job that is gone.
          onError();
        } finally {
          if (chunk.state.kind === 'requeuing') chunk.state = { kind: 'queued' };
        }
      })(),
    );
  }

  /**
   * Asks Redis about every unfinished job of `gen` (or of `only`): a finished one is handed to
   * `done` (completed or failed, with its job), a missing one is added again, and so is the
   * genomes key if it is gone (Redis restarted without persistence).
   */
  async reconcile(
    gen: FarmGeneration,
    only: readonly Chunk[],
    done: (c: Chunk, state: 'completed' | 'failed', job: Job) => Promise<void> | void,
  ): Promise<void> {
    if (gen.collector.done) return;
    if (!(await this.redis.exists(gen.key)))
      await this.redis.set(gen.key, Buffer.from(gen.layout.bytes), 'EX', KEEP_SECONDS);
    const pending = only.filter((c) => c.state.kind === 'queued');
    const missing: Chunk[] = [];
    for (let i = 0; i < pending.length; i += 256) {
      await Promise.all(
        pending.slice(i, i + 256).map(async (c) => {
          // The state first, then the job: a job completes between two reads, never goes back,
          // so a job read after 'completed' holds its return value.
          const state = await this.queue.getJobState(c.id);
          if (c.state.kind !== 'queued') return;
          if (state === 'unknown') {
            missing.push(c);
            return;
          }
          if (state !== 'completed' && state !== 'failed') return;
          const job = await this.queue.getJob(c.id);
          if (c.state.kind !== 'queued' || gen.collector.done) return;
          // Removed since (by a resume that dropped it, or the age limit): add it again.
          if (!job) missing.push(c);
          else await done(c, state, job);
        }),
      );
    }
    const gone = missing.filter((c) => c.state.kind === 'queued');
    if (gone.length && !gen.collector.done) await this.add(gone);
  }

  /** A generation returned (or given up): its jobs and key go when the island's next one starts. */
  finished(gen: FarmGeneration): void {
    this.lastJobs.set(gen.island, { key: gen.key, ids: gen.chunks.map((c) => c.id) });
  }

  /** Removes the genomes and jobs of the island's previous generation (recorded by now), unless that is `current` again. */
  async dropFinished(island: number, current?: string): Promise<void> {
    const last = this.lastJobs.get(island);
    if (!last) return;
    this.lastJobs.delete(island);
    if (last.key === current) return;
    try {
      await this.redis.del(last.key);
      await Promise.all(last.ids.map((id) => this.queue.remove(id)));
    } catch {
      // Left to the age limit of the jobs and the key.
    }
  }

  /** Clean-ups within a deadline (none when Redis is away: every command would wait for it), then the connections are cut. */
  async close(): Promise<void> {
    this.closed = true;
    const cleanup = (async () => {
      await Promise.allSettled([...this.background]);
      for (const island of [...this.lastJobs.keys()]) await this.dropFinished(island).catch(() => {});
      await Promise.allSettled([this.events.close(), this.queue.close()]);
    })();
    await within(cleanup, this.lostRedis ? 0 : CLOSE_DEADLINE_MS);
    await Promise.allSettled([this.events.disconnect(), this.queue.disconnect()]);
    this.redis.disconnect();
  }
}
