/**
 * FarmEvaluator: the evaluator contract (workers/evaluator.ts) backed by BullMQ on Redis instead
 * of local threads. It plugs in where the local pool does, so the GA, the strategy and the run
 * file do not change; results are exactly the local pool's because every farm worker runs that
 * same pool. This module is the jobs' lifecycle: submit a generation (laid out by
 * job-layout.ts), take results as they come (one QueueEvents listener, plus a periodic
 * reconciliation that asks Redis for every unfinished job, since events can be missed), re-queue
 * what failed or was refused, and hand the generation back once its kept results are checked.
 * Who is on the farm is roster.ts; what is believed of them, trust.ts. Each chunk is taken once,
 * whichever path delivers it first, so nothing is lost or counted twice.
 *
 * No single worker can stop or fool a run: a worker that answers wrongly (a result that differs
 * from its re-simulation here, a malformed answer, another version, a coded refusal) is refused
 * for the run and its jobs go to the others; if results of it were already used, the run is sent
 * back to the first generation that used them (FarmRedo), which the caller redoes exactly.
 */
import type { Job } from 'bullmq';
import { episodeSteps } from '../core/control/encodings.ts';
import { AbortError, abortReason, checkGenomes, type EvaluateOptions, type Evaluator } from '../workers/evaluator.ts';
import type { EvalRecording, EvalResult } from '../sim/evaluate.ts';
import type { CandidateResult } from '../core/search/types.ts';
import type { RedoneGenerations, RefusalKind } from '../core/runfile/types.ts';
import type { TaskConfig } from '../core/task.ts';
import { APP_NAME, APP_VERSION } from '../core/version.ts';
import { parseRedisUrl, probe } from './connection.ts';
import { parseJobFailure, parseJobResult } from './protocol.ts';
import { termNames } from '../core/search/record.ts';
import { safeText } from '../core/text.ts';
import { DEFAULT_STALL_MS, type Refusal, type VerifyOptions } from './verify.ts';
import type { Chunk } from './job-layout.ts';
import { FarmQueue } from './farm-queue.ts';
import { EMPTY_ROSTER, readHeartbeats, rosterOf, rosterText, type Roster } from './roster.ts';
import { FarmRedo, Trust } from './trust.ts';
import { answerer, errorMessage, FarmError, kindText, noTrustedWorker } from './farm-error.ts';
import type { FarmOptions } from './farm-options.ts';
import { FarmGeneration } from './farm-generation.ts';
import { checkKept, sampleChunk, type CheckContext } from './checks.ts';

export { DEFAULT_STALL_MS, type Refusal, type VerifyOptions } from './verify.ts';
export { FarmRedo } from './trust.ts';
export { FarmError, type FarmErrorCode } from './farm-error.ts';

export { farmRunId, type FarmOptions } from './farm-options.ts';

export class FarmEvaluator implements Evaluator {
  readonly display: string;
  private readonly jobs: FarmQueue;
  private readonly app = `${APP_NAME}@${APP_VERSION}`;
  private readonly trust: Trust;
  private readonly byJob = new Map<string, { gen: FarmGeneration; chunk: Chunk }>();
  private readonly inFlight = new Set<FarmGeneration>();
  private timer: ReturnType<typeof setInterval> | null = null;
  private ticking = false;
  private closed = false;
  private lastProgress = 0;
  /** When a trusted worker last answered (or the generation started): the stall rule's clock. */
  private lastTrusted = 0;
  private current = 0;
  private needReconcile = false;
  private noWorkerSaid = false;
  private roster: Roster = EMPTY_ROSTER;
  private statusText = '';
  private readonly checks: CheckContext;

  private constructor(private readonly opts: FarmOptions) {
    this.trust = new Trust({ refused: opts.refused, redone: opts.redone });
    this.checks = {
      run: opts.run,
      verify: opts.verify,
      kept: opts.kept,
      trust: this.trust,
      refuse: (r) => this.refuse(r),
      failed: (gen, m) => gen.collector.fail(new FarmError('verify', m)),
    };
    const conn = parseRedisUrl(opts.url);
    this.display = conn.display;
    this.jobs = new FarmQueue(conn, {
      completed: (id, value) => this.onCompleted(id, value),
      failed: (id) => void this.onFailed(id),
      lost: () =>
        this.say(`Redis at ${this.display} lost: waiting for it (unfinished jobs are re-added when it is back)`),
      back: () => {
        this.needReconcile = true;
        this.say(`Redis at ${this.display} is back: checking unfinished jobs`);
      },
    });
  }

  /** Connects to Redis (failing with a clear message if it cannot) and starts watching the farm. */
  static async connect(opts: FarmOptions): Promise<FarmEvaluator> {
    await probe(parseRedisUrl(opts.url));
    const farm = new FarmEvaluator(opts);
    try {
      await farm.jobs.connect();
    } catch (e) {
      await farm.close();
      throw new FarmError('redis', `cannot use Redis at ${farm.display}: ${(e as Error).message}`);
    }
    farm.timer = setInterval(() => {
      void farm.tick();
    }, opts.tickMs ?? 1000);
    return farm;
  }

  /** Simulation slots of the trusted workers seen (the chunk size follows it). */
  get size(): number {
    return this.roster.workers;
  }

  /** "2 machines, 4 workers": for the progress line. */
  describe(): string {
    return rosterText(this.roster, this.trust.refusedCount);
  }

  /** Workers refused and generations redone in this run (earlier sessions included), in order. */
  refusals(): Refusal[] {
    return this.trust.refusals();
  }
  redone(): RedoneGenerations[] {
    return this.trust.redone();
  }

  /** Results re-simulated here so far, and their physics steps (their cost against the run's simulated steps). */
  get verified(): number {
    return this.trust.checks;
  }
  get verifiedSteps(): number {
    return this.trust.checkedSteps;
  }

  /** Takes a first look at the workers, so the user hears at once if there are none. */
  async warmUp(): Promise<string[]> {
    await this.scanWorkers();
    return [];
  }

  /**
   * One generation (opts.at names it; default generation 0 of island 0). An aborted call stops
   * waiting; its jobs stay queued (a resume reuses them). Rejects with FarmRedo when a worker
   * whose results earlier generations used is refused. The farm records no poses and runs the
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
    this.current = generation;
    const gen = FarmGeneration.of(
      task,
      genomes,
      { run: this.opts.run, island, generation, app: this.app, engine: this.opts.engine },
      // A generation's onResult takes EvalResult: what the workers' results are.
      { signal: opts.signal, onResult: opts.onResult as EvaluateOptions<CandidateResult>['onResult'] },
      !!(this.opts.kept && this.opts.verify),
    );
    // Genomes with a trusted result from a generation already returned (a redo) are not asked again.
    gen.layOut((h) => !!this.trust.lookup(h), this.roster.workers, this.opts.minChunk ?? 1);
    const done = gen.collector.promise;
    // Observed at once: the call can fail while its jobs are still being submitted; unobserved,
    // that rejection would end the process with a stack trace instead of the farm's one line.
    done.catch(() => {});
    this.inFlight.add(gen);
    for (const c of gen.chunks) this.byJob.set(c.id, { gen, chunk: c });
    this.lastProgress = this.lastTrusted = Date.now();
    gen.takeTrusted((h) => this.trust.lookup(h));
    checkKept(this.checks, gen);
    try {
      if (gen.chunks.length) await this.submit(gen);
    } catch {
      // Redis is away: the reconciliation re-adds everything once it is back.
      this.needReconcile = true;
    }
    // The previous generation's jobs and genomes go while this one's are simulated, not before
    // they are queued: the removal costs round trips that would delay every generation's start.
    this.jobs.track(this.jobs.dropFinished(island, gen.key));
    try {
      const results = await done;
      this.trust.returned(generation, gen.trusted());
      // Name the workers that did this generation now, not at the next tick, when one of them
      // is not counted yet (a quick generation can end before the tick that would have seen it join).
      if ([...gen.workers()].some((w) => !this.roster.trusted.has(w))) await this.scanWorkers().catch(() => {});
      return results;
    } finally {
      this.inFlight.delete(gen);
      for (const c of gen.chunks) this.byJob.delete(c.id);
      this.jobs.finished(gen);
    }
  }

  /** Rejects unfinished evaluations with an AbortError (their jobs stay queued: a resume reuses them) and disconnects. */
  async close(): Promise<void> {
    this.closed = true;
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    for (const gen of [...this.inFlight]) gen.collector.fail(new AbortError('the farm evaluator is closed'));
    await this.jobs.close();
  }

  private async submit(gen: FarmGeneration): Promise<void> {
    if (!(await this.jobs.submit(gen))) return;
    await this.reconcile(gen);
    this.jobs.submittedFirst(gen.island);
  }

  private onCompleted(id: string, value: unknown): void {
    const entry = this.byJob.get(id);
    if (!entry || entry.chunk.state.kind !== 'queued' || entry.gen.collector.done) return;
    this.accept(entry.gen, entry.chunk, value, null);
  }

  private async onFailed(id: string): Promise<void> {
    const entry = this.byJob.get(id);
    if (!entry || entry.chunk.state.kind !== 'queued' || entry.gen.collector.done) return;
    try {
      // State first, then the job: a job read before its state could be older than that state.
      if ((await this.jobs.queue.getJobState(id)) !== 'failed') return;
      const job = await this.jobs.queue.getJob(id);
      if (job) await this.handleFailed(entry.gen, entry.chunk, job);
    } catch {
      this.needReconcile = true;
    }
  }

  /** A job's answer: checked against the job; a refused worker's is thrown away; a malformed one refuses its worker. */
  private accept(gen: FarmGeneration, chunk: Chunk, value: unknown, processedBy: string | null): void {
    let parsed;
    try {
      parsed = parseJobResult(
        value,
        {
          count: chunk.data.count,
          chunkHash: chunk.data.chunkHash,
          terms: termNames(gen.layout.task),
          maxSteps: episodeSteps(chunk.episodeTask),
        },
        `job ${chunk.id}`,
      );
    } catch (e) {
      const worker = answerer(value) ?? processedBy;
      // Who answered is BullMQ's record of the job (its worker's name): read it before refusing.
      if (!worker) return this.named(gen, chunk, value);
      this.refuse({ worker, kind: 'malformed', generation: gen.generation, reason: errorMessage(e) });
      chunk.thrownAway++;
      this.requeue(gen, chunk);
      return;
    }
    const { results, worker } = parsed;
    if (this.trust.isRefused(worker)) {
      chunk.thrownAway++;
      this.requeue(gen, chunk);
      return;
    }
    this.lastProgress = this.lastTrusted = Date.now();
    const { units, later } = gen.take(chunk, worker, results);
    // The sample first: its check holds the generation, which the last chunk taken would otherwise hand back.
    sampleChunk(this.checks, gen, chunk, units);
    if (later.length) this.addUnits(gen, later);
    gen.completeChunk(chunk);
    checkKept(this.checks, gen);
  }

  /** A malformed answer without a name in it: refused under the name BullMQ recorded for the job. */
  private named(gen: FarmGeneration, chunk: Chunk, value: unknown): void {
    this.jobs.track(
      this.jobs.queue
        .getJob(chunk.id)
        .then((job) => job && this.accept(gen, chunk, value, job.processedBy ?? 'an unnamed worker'))
        .catch(() => {
          this.needReconcile = true;
        }),
    );
  }

  /** Later-scenario jobs of a generation under way: queued now; in a session's first generation, looked up too (a resume may find them done). */
  private addUnits(gen: FarmGeneration, added: Chunk[]): void {
    for (const c of added) {
      gen.chunks.push(c);
      this.byJob.set(c.id, { gen, chunk: c });
    }
    this.lastProgress = Date.now();
    this.jobs.track(
      (async () => {
        try {
          await this.jobs.add(added);
          if (gen.resumable) await this.reconcile(gen, added);
        } catch {
          // Redis is away: the reconciliation re-adds them once it is back.
          this.needReconcile = true;
        }
      })(),
    );
  }

  /**
   * Refuses a worker for the rest of the run: says so, and re-queues every job of a generation
   * in flight that it answered. If earlier generations used its results, the run goes back to
   * the first of them (every call in flight rejects with FarmRedo).
   */
  private refuse(r: Refusal): void {
    if (!this.trust.refuse(r)) return;
    let n = 0;
    for (const gen of this.inFlight) {
      if (gen.collector.done) continue;
      for (const c of gen.chunks) {
        if (c.state.kind !== 'done' || c.state.worker !== r.worker) continue;
        n += c.data.count;
        gen.reopen(c);
        this.requeue(gen, c);
      }
    }
    const where = `generation ${r.generation}${r.island ? ` (island ${r.island})` : ''}${r.index !== undefined ? `, genome ${r.index}` : ''}`;
    this.say(
      `farm: worker ${safeText(r.worker, 120)} refused (${kindText(r.kind)}): ${where}: ${safeText(r.reason, 600)}${n ? `; its ${n} result${n === 1 ? '' : 's'} of this generation are simulated again by the other workers` : ''}`,
    );
    const redo = this.trust.redoFrom(r.worker, this.current);
    if (!redo) return;
    this.say(
      `farm: generations ${redo.from}-${redo.through} used results of ${safeText(r.worker, 120)}: they are redone from generation ${redo.from} (results of trusted workers are reused)`,
    );
    for (const gen of this.inFlight) gen.collector.fail(new FarmRedo(redo));
  }

  private requeue(gen: FarmGeneration, chunk: Chunk): void {
    this.jobs.requeue(gen, chunk, () => {
      this.needReconcile = true;
    });
  }

  /**
   * A job in the failed set. A coded failure (the worker refused it: another version or build,
   * or a job it cannot read) refuses that worker and re-queues the job for the others. Anything
   * else (a worker that died too often, a key that was missing) is put back a few times.
   */
  private async handleFailed(gen: FarmGeneration, chunk: Chunk, job: Job): Promise<void> {
    const failure = parseJobFailure(job.failedReason ?? 'unknown reason');
    const reason = safeText(failure.message, 600);
    if (failure.code !== null) {
      const worker = job.processedBy ?? /refused by (\S+?)[:;)]?\s/.exec(failure.message + ' ')?.[1];
      const kind: RefusalKind = failure.code === 'refused' ? 'incompatible' : 'refused';
      if (worker) this.refuse({ worker, kind, generation: gen.generation, reason });
      chunk.thrownAway++;
      this.requeue(gen, chunk);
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
  private reconcile(gen: FarmGeneration, only: readonly Chunk[] = gen.chunks): Promise<void> {
    return this.jobs.reconcile(gen, only, (c, state, job) =>
      state === 'completed'
        ? this.accept(gen, c, job.returnvalue, job.processedBy ?? null)
        : this.handleFailed(gen, c, job),
    );
  }

  private async scanWorkers(): Promise<void> {
    const beats = await readHeartbeats(this.jobs.redis);
    const roster = rosterOf(beats, { app: this.app, engine: this.opts.engine }, (w) => this.trust.isRefused(w));
    // A worker that cannot serve this run is refused before it answers a job: its answer could
    // only be a refusal, or results of other physics.
    for (const x of roster.incompatible)
      this.refuse({ worker: x.worker, kind: 'incompatible', generation: this.current, reason: x.why });
    this.roster = roster;
    const text = this.describe();
    if (text !== this.statusText) {
      this.statusText = text;
      if (roster.workers > 0) this.say(text);
    }
    if (roster.workers === 0 && !this.noWorkerSaid) {
      this.noWorkerSaid = true;
      this.say(
        `no ${this.trust.refusedCount ? 'trusted ' : ''}farm worker is connected to ${this.display}; jobs wait in the queue until one starts: npm run farm-worker -- ${this.display}`,
      );
    }
    if (roster.workers > 0) this.noWorkerSaid = false;
  }

  private async tick(): Promise<void> {
    if (this.ticking) return;
    this.ticking = true;
    try {
      this.checkStall();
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

  /** Refused workers answer and no trusted one has for the stall time: the run stops, naming them. */
  private checkStall(): void {
    const stall = this.opts.stallMs ?? DEFAULT_STALL_MS;
    if (!this.inFlight.size || !this.trust.refusedCount || this.jobs.lostRedis) return;
    if (Date.now() - this.lastTrusted < stall) return;
    const err = noTrustedWorker(this.trust.refusals(), stall, `${this.app} with ${this.opts.engine}`, this.display);
    for (const gen of [...this.inFlight]) gen.collector.fail(err);
  }

  private say(message: string): void {
    this.opts.onStatus?.(message);
  }
}
