/**
 * SimPool: the Evaluator (evaluator.ts) over N workers of this machine, environment-neutral
 * (the caller injects `spawn`, so the same pool drives Node worker_threads and browser Web Workers).
 *
 * Why it is built this way:
 * - Work is cut into batches (the shared chunking rule) on one queue, high priority first, and
 *   every free worker takes the next batch, so no worker idles while another still has a long
 *   list; batches keep per-message overhead low.
 * - Genomes are copied into one packed buffer per batch that is transferred, never cloned, and
 *   the caller's arrays stay intact (the GA still needs them after evaluation).
 * - A worker that dies (error/exit, or a call that rejects, e.g. a WASM panic that may have left
 *   the engine in a bad state) is replaced and its batch retried; physics is deterministic, so a
 *   retried batch gives exactly the results the first attempt would have.
 * - Cancelling is per call: an aborted call's queued batches are dropped and the workers running
 *   its batches are terminated (the only way to stop a synchronous simulation mid-episode); the
 *   other calls keep their workers and their batches. Workers start again on demand.
 * - Workers idle for `idleMs` are shut down (a page left open holds no engines it does not use).
 * - A task with scenarios is scheduled as (candidate, scenario) units (scenario-units.ts): every
 *   candidate's first scenario, then the later ones of those that pass the gate as calls of their
 *   own, so a generation of few long candidates still spreads over every worker.
 */
import { wrap, transfer, type Endpoint, type Remote } from 'comlink';
import type { EvaluateFn } from '../core/search/driver.ts';
import type { TaskConfig } from '../core/task.ts';
import type { EvalRecording, EvalResult } from '../sim/evaluate.ts';
import {
  AbortError,
  abortReason,
  checkGenomes,
  chunkSize,
  Collector,
  driverEvaluate,
  failureMessage,
  ranges,
  SimPoolError,
  spans,
  type EvaluateOptions,
  type Evaluator,
  type Span,
} from './evaluator.ts';
import type { BatchResult, FramesMessage, FramesPort, SimWorkerApi } from './sim-api.ts';
import { evaluateInUnits } from './scenario-units.ts';

export { AbortError, ranges, SimPoolError };

/** One worker as the pool sees it: a comlink endpoint, a way to kill it, and crash notification. */
export interface WorkerHandle {
  endpoint: Endpoint;
  terminate(): void;
  /** Called once if the worker dies on its own (uncaught error, exit); not after terminate(). */
  onCrash(cb: (err: Error) => void): void;
}

// Compile-time check that the pool plugs into runEvolution through driverEvaluate.
const fitsDriver: (p: SimPool) => EvaluateFn = (p) => driverEvaluate(p);
void fitsDriver;

export interface SimPoolOptions {
  size: number;
  spawn: () => WorkerHandle;
  /** Genomes per batch; default: the chunking rule (about four batches per worker). */
  batchSize?: number;
  /** Extra attempts for a batch whose worker failed before the batch is given up (default 2). */
  maxRetries?: number;
  /** Engine build of calls that name none (package name or a run file's engine id); default: the build new runs use. */
  engine?: string;
  /** A worker with nothing to do for this long is shut down, and started again when work comes (default 60 s). */
  idleMs?: number;
  /**
   * false: a scenario task's candidates go whole to one worker each, as before they were
   * scheduled as units (for benches comparing the two; the results are the same). Default true.
   */
  units?: boolean;
}

interface Job {
  task: TaskConfig;
  engine: string | undefined;
  genomes: Float32Array[];
  record: boolean;
  /** The recorded frames while one genome's episode runs (EvaluateOptions.onFrames). */
  onFrames: ((from: number, frames: Float32Array) => void) | undefined;
  high: boolean;
  collector: Collector<BatchResult>;
}

interface Batch extends Span {
  job: Job;
  causes: string[];
}

interface Slot {
  handle: WorkerHandle;
  api: Remote<SimWorkerApi>;
  ready: Promise<unknown>;
  /** Rejects when the worker crashes or is terminated by the pool. */
  down: Promise<never>;
  fail(e: Error): void;
  busy: boolean;
  dead: boolean;
  /** Terminated by the pool on purpose (its call was aborted, the pool closed): not a failure to retry. */
  cancelled: boolean;
  idle: ReturnType<typeof setTimeout> | null;
}

export class SimPool implements Evaluator {
  private slotCount: number;
  private readonly spawnWorker: () => WorkerHandle;
  private readonly batchSize: number | undefined;
  private readonly maxRetries: number;
  private readonly engine: string | undefined;
  private readonly idleMs: number;
  private readonly units: boolean;
  private readonly slots: (Slot | null)[] = [];
  /** The batch each slot index is running (null: free). */
  private readonly running: (Batch | null)[] = [];
  private queue: Batch[] = [];
  private jobs = new Set<Job>();
  private closed = false;

  constructor(opts: SimPoolOptions) {
    if (opts.batchSize !== undefined && (!Number.isInteger(opts.batchSize) || opts.batchSize < 1))
      throw new RangeError(`batchSize must be a whole number >= 1 (got ${opts.batchSize})`);
    const retries = opts.maxRetries ?? 2;
    if (!Number.isInteger(retries) || retries < 0)
      throw new RangeError(`maxRetries must be a whole number >= 0 (got ${retries})`);
    const idle = opts.idleMs ?? 60_000;
    if (!(idle > 0)) throw new RangeError(`idleMs must be > 0 (got ${idle})`);
    this.slotCount = checkSize(opts.size);
    this.spawnWorker = opts.spawn;
    this.batchSize = opts.batchSize;
    this.maxRetries = retries;
    this.engine = opts.engine;
    this.idleMs = idle;
    this.units = opts.units ?? true;
    this.fit();
  }

  get size(): number {
    return this.slotCount;
  }

  /** Simulates every genome (see EvaluateOptions); results in genome order. */
  evaluate(
    task: TaskConfig,
    genomes: Float32Array[],
    opts: EvaluateOptions<EvalRecording> & { record: true },
  ): Promise<EvalRecording[]>;
  evaluate(task: TaskConfig, genomes: Float32Array[], opts?: EvaluateOptions): Promise<EvalResult[]>;
  evaluate(task: TaskConfig, genomes: Float32Array[], opts: EvaluateOptions<never> = {}): Promise<BatchResult[]> {
    try {
      this.assertOpen();
      checkGenomes(task, genomes);
      if (opts.signal?.aborted) throw abortReason(opts.signal);
    } catch (e) {
      return Promise.reject(e);
    }
    const batch = this.batchSize ?? chunkSize(genomes.length, this.size);
    // A scenario task's episodes are units of their own (scenario-units.ts); a recording stays one
    // whole-candidate call (its scenario is picked inside the worker).
    if (task.scenarios && opts.record !== true && this.units)
      return evaluateInUnits(task, genomes, opts as EvaluateOptions, (t, g, o) =>
        this.submit(t, g, o as EvaluateOptions<never>, batch),
      );
    return this.submit(task, genomes, opts, batch);
  }

  /** Queues one call's genomes in batches of `batch`; checked by evaluate(). */
  private submit(
    task: TaskConfig,
    genomes: Float32Array[],
    opts: EvaluateOptions<never>,
    batch: number,
  ): Promise<BatchResult[]> {
    if (this.closed) return Promise.reject(new AbortError('the simulation pool is closed'));
    if (opts.signal?.aborted) return Promise.reject(abortReason(opts.signal));
    const job: Job = {
      task,
      genomes,
      engine: opts.engine ?? this.engine,
      record: opts.record === true,
      onFrames: opts.record === true && genomes.length === 1 ? opts.onFrames : undefined,
      high: opts.priority === 'high',
      // A recording's onResult takes EvalRecording: what the workers return when record is set.
      collector: new Collector<BatchResult>(genomes.length, {
        onResult: opts.onResult as ((i: number, r: BatchResult) => void) | undefined,
        signal: opts.signal,
        onSettle: (err) => this.retireJob(job, err),
      }),
    };
    this.jobs.add(job);
    const batches = spans(genomes.length, batch).map((s): Batch => ({ ...s, job, causes: [] }));
    // High priority goes after the high-priority batches already queued, before everything else.
    const at = job.high ? this.queue.findIndex((b) => !b.job.high) : -1;
    this.queue.splice(at < 0 ? this.queue.length : at, 0, ...batches);
    this.pump();
    return job.collector.promise;
  }

  /**
   * Workers from now on (the page's worker count changed): new ones start on demand; surplus ones
   * stop when idle, or after the batch they are running.
   */
  resize(size: number): void {
    this.slotCount = checkSize(size);
    for (let i = this.slotCount; i < this.slots.length; i++) {
      const s = this.slots[i];
      if (s && !this.running[i]) this.retire(s);
    }
    this.fit();
    this.pump();
  }

  /**
   * Starts every worker and waits until each has initialised the engine build (for timing, or to
   * fail early); the engine id of each worker.
   */
  async warmUp(engine: string | undefined = this.engine): Promise<string[]> {
    this.assertOpen();
    const engines: string[] = [];
    for (let i = 0; i < this.size; i++) {
      if (!this.slots[i]) this.slots[i] = this.makeSlot();
    }
    for (const s of this.slots.slice(0, this.size)) {
      if (!s) continue;
      await Promise.race([s.ready, s.down]);
      engines.push((await Promise.race([s.api.init(engine), s.down])).engine);
      this.armIdle(s);
    }
    return engines;
  }

  /** Rejects every unfinished call with an AbortError, terminates the workers and refuses further work. */
  async close(): Promise<void> {
    this.closed = true;
    const handles = this.slots.filter((s): s is Slot => s !== null).map((s) => s.handle);
    const err = new AbortError('the simulation pool is closed');
    for (const job of [...this.jobs]) job.collector.fail(err);
    for (const slot of this.slots) if (slot) this.stop(slot, err);
    // Node's Worker.terminate() returns a promise; waiting lets the process exit cleanly.
    await Promise.all(handles.map((h) => Promise.resolve(h.terminate() as unknown).catch(() => undefined)));
  }

  private assertOpen(): void {
    if (this.closed) throw new Error('the simulation pool is closed');
  }

  /** A call settled: its queued batches go; on failure or abort, the workers running its batches are stopped. */
  private retireJob(job: Job, err: unknown): void {
    this.jobs.delete(job);
    this.queue = this.queue.filter((b) => b.job !== job);
    if (err === null) return;
    this.running.forEach((b, i) => {
      const slot = this.slots[i];
      if (b?.job === job && slot) this.stop(slot, err instanceof Error ? err : new Error(String(err)));
    });
  }

  private pump(): void {
    for (let i = 0; i < this.size && this.queue.length > 0; i++) {
      if (this.running[i]) continue;
      const batch = this.queue.shift()!;
      this.running[i] = batch;
      void this.run(i, batch).finally(() => {
        this.running[i] = null;
        const s = this.slots[i];
        if (s && i >= this.size) this.retire(s);
        this.fit();
        this.pump();
        if (s && !s.dead && !this.running[i]) this.armIdle(s);
      });
    }
  }

  private async run(i: number, batch: Batch): Promise<void> {
    const { job, start, count } = batch;
    let slot: Slot | null = null;
    try {
      slot = this.slots[i] ?? (this.slots[i] = this.makeSlot());
      slot.busy = true;
      if (slot.idle !== null) {
        clearTimeout(slot.idle);
        slot.idle = null;
      }
      await Promise.race([slot.ready, slot.down]);
      if (job.collector.done) return;
      const len = job.genomes[start].length;
      const packed = new Float32Array(len * count);
      for (let k = 0; k < count; k++) packed.set(job.genomes[start + k], k * len);
      const frames = job.onFrames ? framesChannel(job.onFrames) : null;
      const batchOpts = { record: job.record, engine: job.engine, ...(frames ? { frames: frames.port } : {}) };
      const out = await Promise.race([
        slot.api.evaluateBatch(
          job.task,
          transfer(packed, [packed.buffer]),
          count,
          frames ? transfer(batchOpts, [frames.port as unknown as Transferable]) : batchOpts,
        ),
        slot.down,
      ]).finally(() => frames?.close());
      if (!Array.isArray(out) || out.length !== count)
        throw new Error(`worker returned ${Array.isArray(out) ? out.length : typeof out} results for ${count} genomes`);
      job.collector.take(start, out);
    } catch (e) {
      if (slot?.cancelled) return;
      if (slot) this.retire(slot);
      if (job.collector.done) return;
      batch.causes.push(describe(e));
      if (batch.causes.length > this.maxRetries) {
        const indices = Array.from({ length: count }, (_, k) => start + k);
        job.collector.fail(new SimPoolError(failureMessage(indices, batch.causes), indices, batch.causes));
      } else {
        this.queue.unshift(batch);
      }
    } finally {
      if (slot) slot.busy = false;
    }
  }

  /** Slot arrays as long as the size, or longer while surplus workers finish their batch. */
  private fit(): void {
    while (this.slots.length < this.size) {
      this.slots.push(null);
      this.running.push(null);
    }
    while (
      this.slots.length > this.size &&
      !this.slots[this.slots.length - 1] &&
      !this.running[this.running.length - 1]
    ) {
      this.slots.pop();
      this.running.pop();
    }
  }

  private makeSlot(): Slot {
    let fail!: (e: Error) => void;
    const down = new Promise<never>((_, reject) => {
      fail = reject;
    });
    down.catch(() => undefined);
    const handle = this.spawnWorker();
    const api = wrap<SimWorkerApi>(handle.endpoint);
    const slot: Slot = {
      handle,
      api,
      ready: api.init(),
      down,
      fail,
      busy: false,
      dead: false,
      cancelled: false,
      idle: null,
    };
    slot.ready.catch(() => undefined);
    handle.onCrash((err) => {
      slot.fail(err);
      // A crash while idle: replace the worker before it is handed a batch.
      if (!slot.busy) this.retire(slot);
    });
    return slot;
  }

  /** Shuts the worker down after idleMs unless it gets work first (run() clears the timer). */
  private armIdle(slot: Slot): void {
    if (slot.idle !== null || slot.dead) return;
    const t = setTimeout(() => {
      slot.idle = null;
      if (!slot.busy && !slot.dead) this.retire(slot);
      this.fit();
    }, this.idleMs);
    // Node: an idle timer alone must not keep the process alive.
    (t as { unref?: () => void }).unref?.();
    slot.idle = t;
  }

  /** Terminates a worker on purpose: what it was running rejects with `err` and is not retried. */
  private stop(slot: Slot, err: Error): void {
    slot.cancelled = true;
    this.retire(slot);
    slot.fail(err);
  }

  private retire(slot: Slot): void {
    if (slot.dead) return;
    slot.dead = true;
    if (slot.idle !== null) {
      clearTimeout(slot.idle);
      slot.idle = null;
    }
    try {
      slot.handle.terminate();
    } catch {
      /* already gone */
    }
    const i = this.slots.indexOf(slot);
    if (i >= 0) this.slots[i] = null;
  }
}

/**
 * A channel for one episode's frames (BatchOptions.frames): `port` goes to the worker, the
 * chunks arriving on the other end go to `onFrames` until close().
 */
function framesChannel(onFrames: (from: number, frames: Float32Array) => void): {
  port: FramesPort;
  close(): void;
} {
  const ch = new MessageChannel();
  ch.port1.onmessage = (e: MessageEvent<FramesMessage>) => {
    if (e.data && e.data.frames instanceof Float32Array) onFrames(e.data.from, e.data.frames);
  };
  return {
    port: ch.port2 as unknown as FramesPort,
    close: () => {
      ch.port1.onmessage = null;
      ch.port1.close();
    },
  };
}

function checkSize(size: number): number {
  if (!Number.isInteger(size) || size < 1) throw new RangeError(`pool size must be a whole number >= 1 (got ${size})`);
  return size;
}

function describe(e: unknown): string {
  if (e instanceof Error) return `${e.name && e.name !== 'Error' ? `${e.name}: ` : ''}${e.message}`;
  return String(e);
}
