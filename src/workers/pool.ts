/**
 * SimPool: runs simulations on N workers, environment-neutral (the caller injects `spawn`, so the
 * same pool drives Node worker_threads and browser Web Workers).
 *
 * Why it is built this way:
 * - Work is cut into batches on one shared queue and every free worker takes the next batch, so
 *   no worker idles while another still has a long list; batches keep per-message overhead low.
 * - Genomes are copied into one packed buffer per batch that is transferred, never cloned, and
 *   the caller's arrays stay intact (the GA still needs them after evaluation).
 * - A worker that dies (error/exit, or a call that rejects, e.g. a WASM panic that may have left
 *   the engine in a bad state) is replaced and its batch retried; physics is deterministic, so a
 *   retried batch gives exactly the results the first attempt would have.
 * - Cancelling terminates the workers (the only way to stop a synchronous simulation mid-episode)
 *   and rejects pending work with an AbortError; the next call spawns fresh workers.
 */
import { wrap, transfer, type Endpoint, type Remote } from 'comlink';
import { genomeLength } from '../core/control/encodings.ts';
import { AbortError, type EvaluateFn } from '../core/search/driver.ts';

export { AbortError };
import type { TaskConfig } from '../core/task.ts';
import type { EvalRecording, EvalResult } from '../sim/evaluate.ts';
import type { BatchResult, SimWorkerApi } from './sim-api.ts';

/** One worker as the pool sees it: a comlink endpoint, a way to kill it, and crash notification. */
export interface WorkerHandle {
  endpoint: Endpoint;
  terminate(): void;
  /** Called once if the worker dies on its own (uncaught error, exit); not after terminate(). */
  onCrash(cb: (err: Error) => void): void;
}

/** The GA driver's EvaluateFn, with the more precise EvalResult (which fits CandidateResult). */
export type PoolEvaluateFn = (task: TaskConfig, genomes: Float32Array[], onResult?: (i: number, r: EvalResult) => void) => Promise<EvalResult[]>;
// Compile-time check that the pool plugs straight into runEvolution.
const fitsDriver: (f: PoolEvaluateFn) => EvaluateFn = (f) => f;
void fitsDriver;

export interface SimPoolOptions {
  size: number;
  spawn: () => WorkerHandle;
  /** Genomes per batch; default ceil(n / (size * 4)) so each worker gets about four batches. */
  batchSize?: number;
  /** Extra attempts for a batch whose worker failed before the batch is given up (default 2). */
  maxRetries?: number;
  /** Engine build (package name or a run file's engine id); default: the build new runs use. */
  engine?: string;
}

/** A batch failed on every attempt; the message lists the candidates and each attempt's cause. */
export class SimPoolError extends Error {
  override name = 'SimPoolError';
  constructor(message: string, readonly candidates: number[], readonly causes: string[]) {
    super(message);
  }
}

interface Job {
  task: TaskConfig;
  engine: string | undefined;
  genomes: Float32Array[];
  record: boolean;
  results: BatchResult[];
  remaining: number;
  onResult?: (i: number, r: BatchResult) => void;
  resolve(r: BatchResult[]): void;
  reject(e: unknown): void;
  done: boolean;
}

interface Batch {
  job: Job;
  indices: number[];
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
  cancelled: boolean;
}

export class SimPool {
  readonly size: number;
  private readonly spawnWorker: () => WorkerHandle;
  private readonly batchSize: number | undefined;
  private readonly maxRetries: number;
  private engine: string | undefined;
  private readonly slots: (Slot | null)[];
  private readonly running: boolean[];
  private queue: Batch[] = [];
  private jobs = new Set<Job>();
  private closed = false;

  constructor(opts: SimPoolOptions) {
    if (!Number.isInteger(opts.size) || opts.size < 1) throw new RangeError(`pool size must be a whole number >= 1 (got ${opts.size})`);
    if (opts.batchSize !== undefined && (!Number.isInteger(opts.batchSize) || opts.batchSize < 1)) throw new RangeError(`batchSize must be a whole number >= 1 (got ${opts.batchSize})`);
    const retries = opts.maxRetries ?? 2;
    if (!Number.isInteger(retries) || retries < 0) throw new RangeError(`maxRetries must be a whole number >= 0 (got ${retries})`);
    this.size = opts.size;
    this.spawnWorker = opts.spawn;
    this.batchSize = opts.batchSize;
    this.maxRetries = retries;
    this.engine = opts.engine;
    this.slots = new Array<Slot | null>(opts.size).fill(null);
    this.running = new Array<boolean>(opts.size).fill(false);
  }

  /** Simulates every genome; results in genome order, onResult(i, r) as each batch arrives. */
  evaluate: PoolEvaluateFn = (task, genomes, onResult) => {
    const size = this.batchSize ?? Math.max(1, Math.ceil(genomes.length / (this.size * 4)));
    return this.submit(task, genomes, false, size, onResult, false);
  };

  /** evaluate() on a given engine build, whatever the pool's current one (a farm worker serves runs of either build). */
  evaluateWith(engine: string, task: TaskConfig, genomes: Float32Array[]): Promise<EvalResult[]> {
    const size = this.batchSize ?? Math.max(1, Math.ceil(genomes.length / (this.size * 4)));
    return this.submit(task, genomes, false, size, undefined, false, engine);
  }

  /** One genome with every pose recorded, ahead of queued work (live view, replay). */
  async evaluateRecorded(task: TaskConfig, genome: Float32Array, engine: string | undefined = this.engine): Promise<EvalRecording> {
    const [r] = await this.submit(task, [genome], true, 1, undefined, true, engine);
    if (!r.poses) throw new Error('worker returned a recording without poses');
    return r as EvalRecording;
  }

  /**
   * The engine build later work runs on (a run file's engine id to resume or replay it); work
   * already queued keeps the build it was submitted with.
   */
  useEngine(engine: string | undefined): void {
    this.engine = engine;
  }

  /**
   * Starts every worker and waits until each has initialised the engine build (for timing, or to
   * fail early); the engine id of each worker.
   */
  async warmUp(): Promise<string[]> {
    this.assertOpen();
    const engines: string[] = [];
    for (let i = 0; i < this.size; i++) {
      if (!this.slots[i]) this.slots[i] = this.makeSlot();
    }
    for (const s of this.slots) {
      if (!s) continue;
      await Promise.race([s.ready, s.down]);
      engines.push((await Promise.race([s.api.init(this.engine), s.down])).engine);
    }
    return engines;
  }

  /** Stops everything now: workers are terminated, pending promises reject with an AbortError. */
  cancel(): void {
    const err = new AbortError('simulation cancelled');
    this.queue = [];
    for (const job of [...this.jobs]) this.finish(job, err);
    for (const slot of this.slots) {
      if (!slot) continue;
      slot.cancelled = true;
      this.retire(slot);
      slot.fail(err);
    }
  }

  /** Like cancel(), and the pool refuses further work. */
  async close(): Promise<void> {
    this.closed = true;
    const handles = this.slots.filter((s): s is Slot => s !== null).map((s) => s.handle);
    this.cancel();
    // Node's Worker.terminate() returns a promise; waiting lets the process exit cleanly.
    await Promise.all(handles.map((h) => Promise.resolve(h.terminate() as unknown).catch(() => undefined)));
  }

  private assertOpen(): void {
    if (this.closed) throw new Error('the simulation pool is closed');
  }

  private submit(task: TaskConfig, genomes: Float32Array[], record: boolean, batchSize: number, onResult: Job['onResult'], urgent: boolean, engine = this.engine): Promise<BatchResult[]> {
    return new Promise<BatchResult[]>((resolve, reject) => {
      this.assertOpen();
      const len = genomeLength(task);
      genomes.forEach((g, i) => {
        if (!(g instanceof Float32Array)) throw new TypeError(`genome ${i} is not a Float32Array`);
        if (g.length !== len) throw new RangeError(`genome ${i} has ${g.length} floats; this task needs ${len}`);
      });
      if (genomes.length === 0) return resolve([]);
      const job: Job = { task, engine, genomes, record, results: new Array(genomes.length), remaining: genomes.length, onResult, resolve, reject, done: false };
      this.jobs.add(job);
      const batches: Batch[] = [];
      for (let start = 0; start < genomes.length; start += batchSize) {
        const indices: number[] = [];
        for (let i = start; i < Math.min(genomes.length, start + batchSize); i++) indices.push(i);
        batches.push({ job, indices, causes: [] });
      }
      this.queue = urgent ? [...batches, ...this.queue] : [...this.queue, ...batches];
      this.pump();
    });
  }

  private pump(): void {
    for (let i = 0; i < this.size && this.queue.length > 0; i++) {
      if (this.running[i]) continue;
      const batch = this.queue.shift()!;
      this.running[i] = true;
      void this.run(i, batch).finally(() => {
        this.running[i] = false;
        this.pump();
      });
    }
  }

  private async run(i: number, batch: Batch): Promise<void> {
    const { job, indices } = batch;
    let slot: Slot | null = null;
    try {
      slot = this.slots[i] ?? (this.slots[i] = this.makeSlot());
      slot.busy = true;
      await Promise.race([slot.ready, slot.down]);
      if (job.done) return;
      const len = job.genomes[indices[0]].length;
      const packed = new Float32Array(len * indices.length);
      indices.forEach((idx, k) => packed.set(job.genomes[idx], k * len));
      const out = await Promise.race([
        slot.api.evaluateBatch(job.task, transfer(packed, [packed.buffer]), indices.length, { record: job.record, engine: job.engine }),
        slot.down,
      ]);
      if (!Array.isArray(out) || out.length !== indices.length) throw new Error(`worker returned ${Array.isArray(out) ? out.length : typeof out} results for ${indices.length} genomes`);
      this.deliver(batch, out);
    } catch (e) {
      if (slot?.cancelled) return;
      if (slot) this.retire(slot);
      if (job.done) return;
      batch.causes.push(describe(e));
      if (batch.causes.length > this.maxRetries) {
        const msg = `candidate${indices.length > 1 ? 's' : ''} ${ranges(indices)} could not be simulated after ${batch.causes.length} attempt${batch.causes.length > 1 ? 's' : ''}: ` +
          batch.causes.map((c, k) => `attempt ${k + 1}: ${c}`).join('; ');
        this.finish(job, new SimPoolError(msg, indices, batch.causes));
      } else {
        this.queue.unshift(batch);
      }
    } finally {
      if (slot) slot.busy = false;
    }
  }

  private deliver(batch: Batch, out: BatchResult[]): void {
    const { job, indices } = batch;
    if (job.done) return;
    try {
      indices.forEach((idx, k) => {
        job.results[idx] = out[k];
        job.onResult?.(idx, out[k]);
      });
    } catch (e) {
      this.finish(job, e);
      return;
    }
    job.remaining -= indices.length;
    if (job.remaining === 0) this.finish(job, null);
  }

  private finish(job: Job, err: unknown): void {
    if (job.done) return;
    job.done = true;
    this.jobs.delete(job);
    this.queue = this.queue.filter((b) => b.job !== job);
    if (err === null) job.resolve(job.results);
    else job.reject(err);
  }

  private makeSlot(): Slot {
    let fail!: (e: Error) => void;
    const down = new Promise<never>((_, reject) => { fail = reject; });
    down.catch(() => undefined);
    const handle = this.spawnWorker();
    const api = wrap<SimWorkerApi>(handle.endpoint);
    const slot: Slot = { handle, api, ready: api.init(), down, fail, busy: false, dead: false, cancelled: false };
    slot.ready.catch(() => undefined);
    handle.onCrash((err) => {
      slot.fail(err);
      // A crash while idle: replace the worker before it is handed a batch.
      if (!slot.busy) this.retire(slot);
    });
    return slot;
  }

  private retire(slot: Slot): void {
    if (slot.dead) return;
    slot.dead = true;
    try { slot.handle.terminate(); } catch { /* already gone */ }
    const i = this.slots.indexOf(slot);
    if (i >= 0) this.slots[i] = null;
  }
}

function describe(e: unknown): string {
  if (e instanceof Error) return `${e.name && e.name !== 'Error' ? `${e.name}: ` : ''}${e.message}`;
  return String(e);
}

/** "0-3, 7, 9-10": candidate lists stay readable in error messages. */
export function ranges(xs: number[]): string {
  const parts: string[] = [];
  for (let k = 0; k < xs.length;) {
    let j = k;
    while (j + 1 < xs.length && xs[j + 1] === xs[j] + 1) j++;
    parts.push(j === k ? `${xs[k]}` : `${xs[k]}-${xs[j]}`);
    k = j + 1;
  }
  return parts.join(', ');
}
