/**
 * FarmEvaluator: the evaluator contract (workers/evaluator.ts) backed by BullMQ on Redis instead
 * of local threads. It plugs in where the local pool does, so the GA, the strategy and the run
 * file do not change; results are exactly the local pool's because every farm worker runs that
 * same pool. It shares the pool's chunking rule and result collector.
 *
 * One generation: its genomes go into one binary key, then one job per chunk with a
 * deterministic id. Results arrive as job return values through one QueueEvents listener.
 * Events can be missed (a reconnect, a job finished before this process started), so a
 * periodic reconciliation asks Redis for the state of every unfinished job: it takes finished
 * results, re-queues jobs that failed for transient reasons, and re-adds jobs (and the genomes
 * key) that are gone, e.g. after Redis restarted without persistence. Each chunk is taken
 * once, whichever path delivers it first, so nothing is lost or counted twice. A task with
 * scenarios goes out as (candidate, scenario) units (takeEpisodes): every candidate's first
 * scenario in chunks, then one job per later scenario of each candidate past the gate, combined
 * as evaluate() combines them (combineScenarios), so few long candidates still spread over
 * every worker.
 *
 * Workers are not trusted blindly: every result is bounded by the protocol's schema, and a
 * share of them (verify.ts) is simulated again here; determinism makes any difference a wrong
 * result. A worker caught is refused by name for the rest of the run, and every result it gave
 * to a generation not yet recorded is discarded and simulated again by the others, so the run
 * is the one a local run makes.
 */
import { Queue, QueueEvents, type Job } from 'bullmq';
import { Redis } from 'ioredis';
import { episodeSteps, genomeLength } from '../core/control/encodings.ts';
import {
  AbortError,
  abortReason,
  checkGenomes,
  chunkSize,
  Collector,
  spans,
  type EvaluateOptions,
  type Evaluator,
} from '../workers/evaluator.ts';
import type { EvalRecording, EvalResult } from '../sim/evaluate.ts';
import { combineScenarios } from '../sim/result.ts';
import { passesGate, scenarioTasks } from '../core/scenario/scenarios.ts';
import type { CandidateResult } from '../core/search/types.ts';
import { hashString } from '../core/util/hash.ts';
import type { RunFile } from '../core/runfile/types.ts';
import type { TaskConfig } from '../core/task.ts';
import { APP_NAME, APP_VERSION } from '../core/version.ts';
import { parseRedisUrl, probe, type FarmConnection } from './connection.ts';
import {
  chunkHash,
  genomesKey,
  HEARTBEAT_MATCH,
  jobId,
  packGenomes,
  parseJobFailure,
  parseJobResult,
  PROTOCOL,
  QUEUE,
  resultDifferences,
  taskHash,
  unpackGenomes,
  type JobData,
} from './protocol.ts';
import { HeartbeatSchema, type Heartbeat } from './heartbeat.ts';
import { termNames } from '../core/search/record.ts';
import { safeText } from '../core/text.ts';
import { sampledForCheck, YOUNG_GENERATIONS, type Refusal, type VerifyOptions } from './verify.ts';

export type { Refusal, VerifyOptions } from './verify.ts';

/** The run's name in job ids: the same for a run and its resumption, different for two runs. */
export function farmRunId(run: Pick<RunFile, 'createdAt' | 'seed' | 'config'>): string {
  return hashString(`${run.createdAt}|${run.seed}|${JSON.stringify(run.config)}`);
}

/**
 * What went wrong, for code to act on (the message is for people):
 * - redis: Redis cannot be used (unreachable, wrong password, TLS);
 * - refused / malformed: a worker refused a job (another build or version) or found it malformed;
 * - job-failed: a job failed on the workers more often than it is re-queued;
 * - bad-result: a result fails the protocol's checks;
 * - refused-answers: only refused workers answer a job;
 * - verify: a result cannot be re-simulated here to check it;
 * - unsupported: a call asks for what the farm does not do (recordings, another engine build).
 */
export type FarmErrorCode =
  'redis' | 'refused' | 'malformed' | 'job-failed' | 'bad-result' | 'refused-answers' | 'verify' | 'unsupported';

/** A farm problem the user must act on (a worker refusing jobs, a job failing for good). */
export class FarmError extends Error {
  override name = 'FarmError';
  constructor(
    readonly code: FarmErrorCode,
    message: string,
  ) {
    super(message);
  }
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
  /** Re-simulate a share of the workers' results here and refuse a worker whose results differ. */
  verify?: VerifyOptions;
  /** Workers refused earlier in this run (a resumed run's file lists them): their results are never taken. */
  refused?: readonly Refusal[];
}

/** A refused worker's answer to one chunk is discarded and the job re-queued this often before the run stops. */
const MAX_DISCARDS = 50;

interface Chunk {
  id: string;
  data: JobData;
  /** What its jobs simulate: the task, or for a scenario job that scenario's task (result bounds, re-simulation). */
  episodeTask: TaskConfig;
  done: boolean;
  requeues: number;
  /** Who delivered the results taken (null until then, and again once they are discarded). */
  worker: string | null;
  /** Answers of refused workers thrown away. */
  discards: number;
  /** A remove-and-add of the job is under way (its old answer must not be taken meanwhile). */
  requeuing: boolean;
}

interface Generation {
  generation: number;
  island: number;
  task: TaskConfig;
  key: string;
  bytes: Buffer;
  chunks: Chunk[];
  /** The call's results; it waits for outstanding re-simulations (holds) too. */
  collector: Collector<CandidateResult>;
  /** Workers with at least one result of this generation checked (the young-run rule). */
  checked: Set<string>;
  /** A scenario task's episodes, per candidate and scenario (null: a task without scenarios). */
  units: Units | null;
  /** Submitted as a session's first generation of its island: jobs added later are reconciled too (they may exist already). */
  resumable: boolean;
}

/**
 * A scenario task's generation as (candidate, scenario) units: every candidate's first
 * scenario in chunks by the chunking rule, then, for each candidate that passes the gate, one
 * job per later scenario, added as its first-scenario result comes in; a candidate's result is
 * combined (combineScenarios, as evaluate() does) once its last episode is in.
 */
interface Units {
  tasks: TaskConfig[];
  /** episodes[i][s]: candidate i's episode of scenario s, once taken. */
  episodes: (EvalResult | undefined)[][];
  /** Unit jobs already made, by id (a re-taken first scenario does not make them twice). */
  made: Set<string>;
}

const JOB_OPTIONS = {
  // Transient failures (a genomes key not yet re-written after a Redis restart) retry in the queue.
  attempts: 5,
  backoff: { type: 'fixed', delay: 1000 },
  // Removed by the coordinator once the generation is recorded; the age limit catches abandoned runs.
  removeOnComplete: { age: 86_400 },
  removeOnFail: { age: 86_400 },
} as const;

export class FarmEvaluator implements Evaluator {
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
  /** Refused workers by name, with the first reason (recorded in the run file). */
  private readonly refusedBy = new Map<string, Refusal>();
  /** Re-simulations done, for the summary. */
  private checks = 0;
  /** host:pid of the workers the last heartbeat scan counted. */
  private counted = new Set<string>();
  /** Islands whose first generation of this session was submitted (later ones cannot have older jobs). */
  private readonly submitted = new Set<number>();
  private readonly submittedKeys = new Set<string>();
  /** Clean-ups still running (close waits for them). */
  private readonly background = new Set<Promise<void>>();

  private constructor(private readonly opts: FarmOptions) {
    for (const r of opts.refused ?? []) this.refusedBy.set(r.worker, r);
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
    this.events.on('failed', ({ jobId: id }) => {
      void this.onFailed(id);
    });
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
      throw new FarmError('redis', `cannot use Redis at ${farm.display}: ${(e as Error).message}`);
    }
    farm.timer = setInterval(() => {
      void farm.tick();
    }, opts.tickMs ?? 1000);
    return farm;
  }

  /** Simulation slots of the compatible workers seen (the chunk size follows it). */
  get size(): number {
    return this.status.workers;
  }

  /** "2 machines, 4 workers": for the progress line. */
  describe(): string {
    const { machines, workers } = this.status;
    const refused = this.refusedBy.size;
    return `farm: ${machines} machine${machines === 1 ? '' : 's'}, ${workers} worker${workers === 1 ? '' : 's'}${refused ? `, ${refused} refused` : ''}`;
  }

  /** Workers refused in this run (earlier sessions included), in the order they were caught. */
  refusals(): Refusal[] {
    return [...this.refusedBy.values()];
  }

  /** Results re-simulated here so far. */
  get verified(): number {
    return this.checks;
  }

  /** Takes a first look at the workers, so the user hears at once if there are none. */
  async warmUp(): Promise<string[]> {
    await this.scanWorkers();
    return [];
  }

  /**
   * One generation (opts.at names it; default generation 0 of island 0). An aborted call stops
   * waiting; its jobs stay queued (a resume reuses them). The farm records no poses and runs the
   * run's engine build only; priority does not apply (one run's generations go one at a time).
   */
  evaluate(
    task: TaskConfig,
    genomes: Float32Array[],
    opts: EvaluateOptions<EvalRecording> & { record: true },
  ): Promise<EvalRecording[]>;
  evaluate(task: TaskConfig, genomes: Float32Array[], opts?: EvaluateOptions): Promise<EvalResult[]>;
  async evaluate(
    task: TaskConfig,
    genomes: Float32Array[],
    opts: EvaluateOptions<never> = {},
  ): Promise<CandidateResult[]> {
    if (this.closed) throw new Error('the farm evaluator is closed');
    if (opts.record) throw new FarmError('unsupported', 'the farm does not record poses: record on a local pool');
    if (opts.engine !== undefined && opts.engine !== this.opts.engine)
      throw new FarmError('unsupported', `this farm evaluator runs ${this.opts.engine}, not ${opts.engine}`);
    checkGenomes(task, genomes);
    if (opts.signal?.aborted) throw abortReason(opts.signal);
    if (genomes.length === 0) return [];
    const { generation, island } = opts.at ?? { generation: 0, island: 0 };
    // A generation's onResult takes EvalResult: what the workers' results are.
    const gen = this.prepare(task, genomes, generation, island, {
      signal: opts.signal,
      onResult: opts.onResult as EvaluateOptions<CandidateResult>['onResult'],
    });
    const done = gen.collector.promise;
    // Observed at once: a bad result can fail the call while its jobs are still being submitted
    // (a job that already existed), before `await done` below; unobserved, that rejection would
    // end the process with a stack trace instead of the farm's one-line error.
    done.catch(() => {});
    this.inFlight.add(gen);
    for (const c of gen.chunks) this.byJob.set(c.id, { gen, chunk: c });
    this.lastProgress = Date.now();
    try {
      await this.submit(gen);
    } catch {
      // Redis is away: the reconciliation re-adds everything once it is back.
      this.needReconcile = true;
    }
    // The previous generation's jobs and genomes go while this one's are simulated, not before
    // they are queued: the removal costs round trips that would delay every generation's start.
    this.track(this.dropFinished(island, gen.key));
    try {
      const results = await done;
      // Name the workers that did this generation now, not at the next tick, when one of them
      // is not counted yet (a quick generation can end before the tick that would have seen it
      // join); a generation done by counted workers returns at once.
      if (gen.chunks.some((c) => c.worker !== null && !this.counted.has(c.worker)))
        await this.scanWorkers().catch(() => {});
      return results;
    } finally {
      this.inFlight.delete(gen);
      for (const c of gen.chunks) this.byJob.delete(c.id);
      this.lastJobs.set(island, { key: gen.key, ids: gen.chunks.map((c) => c.id) });
    }
  }

  /** Rejects unfinished evaluations with an AbortError (their jobs stay queued: a resume reuses them) and disconnects. */
  async close(): Promise<void> {
    this.closed = true;
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    for (const gen of [...this.inFlight]) gen.collector.fail(new AbortError('the farm evaluator is closed'));
    await Promise.allSettled([...this.background]);
    for (const island of [...this.lastJobs.keys()]) await this.dropFinished(island).catch(() => {});
    await Promise.allSettled([this.events.close(), this.queue.close()]);
    this.redis.disconnect();
  }

  private prepare(
    task: TaskConfig,
    genomes: Float32Array[],
    generation: number,
    island: number,
    opts: Pick<EvaluateOptions<CandidateResult>, 'onResult' | 'signal'>,
  ): Generation {
    const floats = genomeLength(task);
    const n = genomes.length;
    const bytes = Buffer.from(packGenomes(genomes, floats).buffer);
    const hash = taskHash(task);
    const key = genomesKey(this.opts.run, island, generation);
    const units: Units | null = task.scenarios
      ? {
          tasks: scenarioTasks(task),
          episodes: genomes.map(() => new Array<EvalResult | undefined>(task.scenarios!.length).fill(undefined)),
          made: new Set(),
        }
      : null;
    const gen: Generation = {
      generation,
      island,
      task,
      key,
      bytes,
      chunks: [],
      collector: new Collector<CandidateResult>(n, opts),
      checked: new Set(),
      units,
      resumable: false,
    };
    // The pool's chunking rule over the farm's simulation slots; never below minChunk. A scenario
    // task's chunks are of its first scenario: the later ones follow per candidate (addUnits).
    for (const { start, count } of spans(n, chunkSize(n, this.status.workers, this.opts.minChunk ?? 1))) {
      gen.chunks.push(this.chunk(gen, start, count, units ? 0 : undefined, hash));
    }
    return gen;
  }

  /** The job of genomes start..start+count-1 of `gen` (of one scenario, or the whole task). */
  private chunk(
    gen: Generation,
    start: number,
    count: number,
    scenario: number | undefined,
    hash = taskHash(gen.task),
  ): Chunk {
    const floats = genomeLength(gen.task);
    const packed = unpackGenomes(gen.bytes.subarray(start * floats * 4, (start + count) * floats * 4));
    const data: JobData = {
      v: PROTOCOL,
      run: this.opts.run,
      island: gen.island,
      generation: gen.generation,
      start,
      count,
      floats,
      total: gen.bytes.length / (floats * 4),
      ...(scenario === undefined ? {} : { scenario }),
      chunkHash: chunkHash(packed),
      task: gen.task,
      taskHash: hash,
      app: this.app,
      engine: this.opts.engine,
    };
    const episodeTask = scenario === undefined ? gen.task : gen.units!.tasks[scenario];
    return {
      id: jobId(this.opts.run, gen.island, gen.generation, start, count, scenario),
      data,
      episodeTask,
      done: false,
      requeues: 0,
      worker: null,
      discards: 0,
      requeuing: false,
    };
  }

  /**
   * Genomes first, then the jobs (an existing id is kept as it is: that is how a resume reuses
   * them), in one round trip: both go out on the queue's own connection, which Redis serves in
   * order, so the genomes key exists before any job that names it, without waiting for the SET's
   * reply before sending the jobs.
   */
  private async submit(gen: Generation): Promise<void> {
    // BullMQ's client for this queue: ioredis behind a proxy that passes SET's arguments through.
    const client = (await this.queue.getBackend().client) as unknown as Redis;
    const written = client.set(gen.key, gen.bytes, 'EX', 86_400);
    const added = this.queue.addBulk(
      gen.chunks.map((c) => ({ name: 'evaluate', data: c.data, opts: { ...JOB_OPTIONS, jobId: c.id } })),
    );
    await Promise.all([written, added]);
    // Jobs that already existed (finished before a coordinator restart) send no new event. Only
    // the first generation an island submits in this session can find such jobs: an earlier
    // session submitted a generation only after recording the one before, and the resumed run
    // starts at the first unrecorded one. Later generations are watched by the events (and the
    // reconciliation after a reconnect or a quiet spell) without asking Redis for every job.
    // (A generation submitted again in this session, after an aborted call, is reconciled too.)
    const routine = this.submitted.has(gen.island) && !this.submittedKeys.has(gen.key);
    this.submittedKeys.add(gen.key);
    gen.resumable = !routine;
    if (routine) return;
    await this.reconcile(gen);
    this.submitted.add(gen.island);
  }

  private track(p: Promise<void>): void {
    this.background.add(p);
    void p.finally(() => this.background.delete(p));
  }

  private onCompleted(id: string, value: unknown): void {
    const entry = this.byJob.get(id);
    if (!entry || entry.chunk.done || entry.chunk.requeuing || entry.gen.collector.done) return;
    this.accept(entry.gen, entry.chunk, value);
  }

  private async onFailed(id: string): Promise<void> {
    const entry = this.byJob.get(id);
    if (!entry || entry.chunk.done || entry.gen.collector.done) return;
    try {
      // State first, then the job: a job read before its state could be older than that state.
      if ((await this.queue.getJobState(id)) !== 'failed') return;
      const job = await this.queue.getJob(id);
      if (job) await this.handleFailed(entry.gen, entry.chunk, job);
    } catch {
      this.needReconcile = true;
    }
  }

  private accept(gen: Generation, chunk: Chunk, value: unknown): void {
    let parsed;
    try {
      parsed = parseJobResult(
        value,
        {
          count: chunk.data.count,
          chunkHash: chunk.data.chunkHash,
          terms: termNames(gen.task),
          maxSteps: episodeSteps(chunk.episodeTask),
        },
        `job ${chunk.id}`,
      );
    } catch (e) {
      gen.collector.fail(new FarmError('bad-result', (e as Error).message));
      return;
    }
    const { results, worker } = parsed;
    if (this.refusedBy.has(worker)) {
      this.discard(gen, chunk, worker);
      return;
    }
    chunk.done = true;
    chunk.worker = worker;
    this.lastProgress = Date.now();
    // The check first: it holds the generation, which the last chunk taken would otherwise hand back.
    this.check(gen, chunk, worker, results);
    if (gen.units) this.takeEpisodes(gen, chunk, results);
    else gen.collector.take(chunk.data.start, results);
  }

  /**
   * A scenario job's episodes: stored per candidate; a first scenario that passes the gate adds
   * the candidate's later scenarios as jobs; a candidate whose episodes are all in is combined.
   */
  private takeEpisodes(gen: Generation, chunk: Chunk, results: readonly EvalResult[]): void {
    const units = gen.units!,
      s = chunk.data.scenario!;
    const added: Chunk[] = [];
    results.forEach((r, k) => {
      const i = chunk.data.start + k;
      units.episodes[i][s] = r;
      if (s !== 0 || !passesGate(gen.task, r.fitness)) return;
      for (let later = 1; later < units.tasks.length; later++) {
        const id = jobId(this.opts.run, gen.island, gen.generation, i, 1, later);
        if (units.made.has(id)) continue;
        units.made.add(id);
        added.push(this.chunk(gen, i, 1, later));
      }
    });
    if (added.length) this.addUnits(gen, added);
    for (let k = 0; k < results.length; k++) {
      const i = chunk.data.start + k,
        ep = units.episodes[i];
      if (!ep[0] || (passesGate(gen.task, ep[0].fitness) && ep.some((e) => !e))) continue;
      if (!gen.collector.take(i, [combineScenarios(gen.task, ep)])) return;
    }
  }

  /** Later-scenario jobs of a generation under way: queued now; in a session's first generation, looked up too (a resume may find them done). */
  private addUnits(gen: Generation, added: Chunk[]): void {
    for (const c of added) {
      gen.chunks.push(c);
      this.byJob.set(c.id, { gen, chunk: c });
    }
    this.lastProgress = Date.now();
    this.track(
      (async () => {
        try {
          await this.queue.addBulk(
            added.map((c) => ({ name: 'evaluate', data: c.data, opts: { ...JOB_OPTIONS, jobId: c.id } })),
          );
          if (gen.resumable) await this.reconcile(gen, added);
        } catch {
          // Redis is away: the reconciliation re-adds them once it is back.
          this.needReconcile = true;
        }
      })(),
    );
  }

  /** A chunk's results are taken back (its worker was refused): the candidates it served are needed again. */
  private reopen(gen: Generation, c: Chunk): void {
    c.done = false;
    c.worker = null;
    if (!gen.units) {
      gen.collector.reopen(c.data.start, c.data.count);
      return;
    }
    for (let i = c.data.start; i < c.data.start + c.data.count; i++) {
      gen.units.episodes[i][c.data.scenario!] = undefined;
      gen.collector.reopen(i, 1);
    }
  }

  /**
   * Re-simulates this chunk's sampled results here (verify.ts says which), then compares them
   * bit for bit. The generation waits for the comparison; a difference refuses the worker.
   */
  private check(gen: Generation, chunk: Chunk, worker: string, results: readonly CandidateResult[]): void {
    const v = this.opts.verify;
    if (!v || v.share <= 0) return;
    const { start, count } = chunk.data;
    const picked: number[] = [];
    for (let i = start; i < start + count; i++)
      if (sampledForCheck(v, this.opts.run, gen.island, gen.generation, i, chunk.data.scenario)) picked.push(i);
    // While the run is young, every worker has at least one result of every generation checked: a liar is caught in its first generation.
    if (picked.length === 0 && gen.generation < (v.young ?? YOUNG_GENERATIONS) && !gen.checked.has(worker))
      picked.push(start);
    if (picked.length === 0) return;
    gen.checked.add(worker);
    const bytesPer = chunk.data.floats * 4;
    const genomes = picked.map((i) => unpackGenomes(gen.bytes.subarray(i * bytesPer, (i + 1) * bytesPer)));
    const claimed = picked.map((i) => results[i - start]);
    const release = gen.collector.hold();
    void v.simulate(chunk.episodeTask, genomes).then(
      (local) => {
        this.checks += picked.length;
        for (let k = 0; k < picked.length; k++) {
          const diff = resultDifferences(claimed[k], local[k]);
          if (diff.length && !this.refusedBy.has(worker)) {
            this.refuse({
              worker,
              kind: 'differs',
              generation: gen.generation,
              island: gen.island,
              index: picked[k],
              reason: `its result differs from the re-simulation here (${diff.join(', ')})`,
            });
            break;
          }
        }
        release();
      },
      (e) => {
        gen.collector.fail(
          new FarmError(
            'verify',
            `cannot re-simulate a result of ${safeText(worker, 120)} here to check it: ${(e as Error).message}`,
          ),
        );
        release();
      },
    );
  }

  /**
   * Refuses a worker for the rest of the run: says so, and discards every result it gave to a
   * generation still in flight (those jobs are simulated again by the others).
   */
  private refuse(r: Refusal): void {
    this.refusedBy.set(r.worker, r);
    let n = 0;
    for (const gen of this.inFlight) {
      if (gen.collector.done) continue;
      for (const c of gen.chunks) {
        if (!c.done || c.worker !== r.worker) continue;
        n += c.data.count;
        this.reopen(gen, c);
        void this.requeue(gen, c);
      }
    }
    this.say(
      `farm: worker ${safeText(r.worker, 120)} refused: generation ${r.generation}${r.island ? ` (island ${r.island})` : ''}, genome ${r.index}: ${r.reason}; its ${n} result${n === 1 ? '' : 's'} of unrecorded generations are discarded and simulated again by the other workers`,
    );
  }

  /** An answer of a refused worker: thrown away, the job re-queued for the others. */
  private discard(gen: Generation, chunk: Chunk, worker: string): void {
    if (chunk.requeuing) return;
    chunk.discards++;
    if (chunk.discards > MAX_DISCARDS) {
      gen.collector.fail(
        new FarmError(
          'refused-answers',
          `job ${chunk.id}: answered ${MAX_DISCARDS} times by refused workers (last ${safeText(worker, 120)}); start a trusted farm worker`,
        ),
      );
      return;
    }
    void this.requeue(gen, chunk);
  }

  /** Removes the job's answer and adds the job again (same id, same data). */
  private async requeue(gen: Generation, chunk: Chunk): Promise<void> {
    chunk.requeuing = true;
    try {
      await this.queue.remove(chunk.id);
      if (!gen.collector.done) await this.queue.add('evaluate', chunk.data, { ...JOB_OPTIONS, jobId: chunk.id });
    } catch {
      // The reconciliation re-adds a job that is gone.
      this.needReconcile = true;
    } finally {
      chunk.requeuing = false;
    }
  }

  /**
   * A job in the failed set. Refusals and malformed jobs (a worker of another version: the
   * worker's coded failure) stop the run: results must never mix. Anything else (a worker that
   * died too often, a key that was missing) is put back in the queue a few times.
   */
  private async handleFailed(gen: Generation, chunk: Chunk, job: Job): Promise<void> {
    const failure = parseJobFailure(job.failedReason ?? 'unknown reason');
    const reason = safeText(failure.message, 600);
    if (failure.code !== null) {
      gen.collector.fail(new FarmError(failure.code, `job ${chunk.id} failed: ${reason}`));
      return;
    }
    if (chunk.requeues >= (this.opts.maxRequeues ?? 3)) {
      gen.collector.fail(new FarmError('job-failed', `job ${chunk.id} failed: ${reason}`));
      return;
    }
    chunk.requeues++;
    this.say(`job ${chunk.id} failed (${reason}): queued again (${chunk.requeues})`);
    await job.retry('failed');
  }

  /** Asks Redis about every unfinished job of `gen` (or of `only`) and acts on what it finds. */
  private async reconcile(gen: Generation, only: readonly Chunk[] = gen.chunks): Promise<void> {
    if (gen.collector.done) return;
    if (!(await this.redis.exists(gen.key))) await this.redis.set(gen.key, gen.bytes, 'EX', 86_400);
    const pending = only.filter((c) => !c.done);
    const missing: Chunk[] = [];
    for (let i = 0; i < pending.length; i += 256) {
      await Promise.all(
        pending.slice(i, i + 256).map(async (c) => {
          if (c.requeuing) return;
          // The state first, then the job: a job completes between two reads, never goes back,
          // so a job read after 'completed' holds its return value (read the other way round, a
          // job fetched while active and then reported completed had no result yet).
          const state = await this.queue.getJobState(c.id);
          if (state === 'unknown') {
            if (!c.requeuing) missing.push(c);
            return;
          }
          if (state !== 'completed' && state !== 'failed') return;
          const job = await this.queue.getJob(c.id);
          if (c.done || c.requeuing || gen.collector.done) return;
          // Removed since (by a resume that dropped it, or the age limit): add it again.
          if (!job) {
            missing.push(c);
            return;
          }
          if (state === 'completed') this.accept(gen, c, job.returnvalue);
          else await this.handleFailed(gen, c, job);
        }),
      );
    }
    if (missing.length && !gen.collector.done) {
      await this.queue.addBulk(
        missing.map((c) => ({ name: 'evaluate', data: c.data, opts: { ...JOB_OPTIONS, jobId: c.id } })),
      );
    }
  }

  /** Removes the genomes and jobs of the island's previous generation (recorded by now), unless that is `current` again. */
  private async dropFinished(island: number, current?: string): Promise<void> {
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
          } catch {
            /* not JSON: not a worker of ours */
          }
        }
      }
    } while (cursor !== '0');
    const refused = (b: Heartbeat) => this.refusedBy.has(`${b.host}:${b.pid}`);
    const ok = beats.filter((b) => b.app === this.app && b.engines.includes(this.opts.engine) && !refused(b));
    const status: FarmStatus = {
      machines: new Set(ok.map((b) => b.host)).size,
      workers: ok.reduce((n, b) => n + b.slots, 0),
      // Heartbeats are Redis data: every string escaped and bounded before it is shown.
      incompatible: beats
        .filter((b) => !ok.includes(b) && !refused(b))
        .map(
          (b) =>
            `${safeText(b.host, 100)}:${b.pid} (${safeText(b.app, 100)}, ${b.engines.map((e) => safeText(e, 100)).join(' or ')})`,
        )
        .sort(),
    };
    this.status = status;
    this.counted = new Set(ok.map((b) => `${b.host}:${b.pid}`));
    const text =
      this.describe() +
      (status.incompatible.length
        ? `; incompatible workers (they refuse this run's jobs): ${status.incompatible.join(', ')}`
        : '');
    if (text !== this.statusText) {
      this.statusText = text;
      if (status.workers > 0 || status.incompatible.length) this.say(text);
    }
    if (status.workers === 0 && !this.noWorkerSaid) {
      this.noWorkerSaid = true;
      this.say(
        `no farm worker is connected to ${this.display}; jobs wait in the queue until one starts: npm run farm-worker -- ${this.display}`,
      );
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
