/**
 * The evaluator contract: what simulates a list of genomes for a caller, whether worker threads
 * on this machine (SimPool) or a farm of machines on Redis (FarmEvaluator), and the two parts
 * both implementations share: the chunking rule and the result collector.
 *
 * Every option travels with its call, never as pool state: one evaluator serves an evolution,
 * the live view and replays at once, each call with its own engine build, priority and
 * cancellation (aborting a replay retires that replay's work only).
 *
 * Environment-neutral (the page, the CLI and the farm all import it): no DOM and no Node APIs.
 */
import { genomeLength } from '../core/control/encodings.ts';
import { AbortError, type AbortSignalLike, type EvaluateContext, type EvaluateFn } from '../core/search/driver.ts';
import type { TaskConfig } from '../core/task.ts';
import type { EvalRecording, EvalResult } from '../sim/evaluate.ts';

export { AbortError };

/** 'high' goes ahead of queued 'normal' work (the live view, a replay); first come first served within a priority. */
export type Priority = 'normal' | 'high';

export interface EvaluateOptions<R = EvalResult> {
  /** Aborting rejects this call with an AbortError and retires its work only: other calls go on untouched. */
  signal?: AbortSignalLike;
  /** Each genome's result as it arrives (any order, once per genome). */
  onResult?: (i: number, r: R) => void;
  /** Engine build (package name or a run file's engine id); default: the evaluator's. */
  engine?: string;
  priority?: Priority;
  /** Record every body's pose after every step: the results carry `poses`. */
  record?: boolean;
  /**
   * With `record` and one genome: its recorded frames while the episode runs (`from`: the first
   * frame's index in the order a replay plays them; sim/evaluate.ts onFrames), where the evaluator
   * can (SimPool; others ignore it). A retried episode starts again from frame 0. Only for showing
   * early: the result is the recording to trust.
   */
  onFrames?: (from: number, frames: Float32Array) => void;
  /** Which generation and island of a run: a remote evaluator names its jobs by them, so a resume reuses them. */
  at?: EvaluateContext;
}

export interface Evaluator {
  /** Simulation slots (worker threads, or a farm's workers): the chunk size follows it. */
  readonly size: number;
  /** Results in genome order; the caller's genomes are never changed or detached. */
  evaluate(
    task: TaskConfig,
    genomes: Float32Array[],
    opts: EvaluateOptions<EvalRecording> & { record: true },
  ): Promise<EvalRecording[]>;
  evaluate(task: TaskConfig, genomes: Float32Array[], opts?: EvaluateOptions): Promise<EvalResult[]>;
  /** Starts the slots on an engine build (to fail early, or before timing); the engine id of each. */
  warmUp(engine?: string): Promise<string[]>;
  /** Rejects unfinished calls with an AbortError and refuses further work. */
  close(): Promise<void>;
}

/** One genome with every pose recorded, ahead of queued work (live view, replay). */
export async function recordOne(
  ev: Evaluator,
  task: TaskConfig,
  genome: Float32Array,
  opts: Omit<EvaluateOptions<EvalRecording>, 'record' | 'onResult'> = {},
): Promise<EvalRecording> {
  const [r] = await ev.evaluate(task, [genome], { priority: 'high', ...opts, record: true });
  if (!(r?.poses instanceof Float32Array)) throw new Error('the evaluator returned a recording without poses');
  return r;
}

/** The search driver's EvaluateFn over an evaluator; `signal` (the run's) retires the run's work when it fires. */
export function driverEvaluate(ev: Evaluator, signal?: AbortSignalLike, engine?: string): EvaluateFn {
  return (task, genomes, onResult, at) => ev.evaluate(task, genomes, { signal, onResult, at, engine });
}

/** Throws naming the first genome that is not a Float32Array of the task's length. */
export function checkGenomes(task: TaskConfig, genomes: readonly Float32Array[]): void {
  const len = genomeLength(task);
  genomes.forEach((g, i) => {
    if (!(g instanceof Float32Array)) throw new TypeError(`genome ${i} is not a Float32Array`);
    if (g.length !== len) throw new RangeError(`genome ${i} has ${g.length} floats; this task needs ${len}`);
  });
}

/** A contiguous run of genomes: one batch of the pool, one job of the farm. */
export interface Span {
  start: number;
  count: number;
}

/**
 * The chunking rule: about four chunks per slot, so that no slot idles while another still has a
 * long list, and chunks large enough to keep the per-message overhead low; never below `min`.
 */
export function chunkSize(genomes: number, slots: number, min = 1): number {
  return Math.max(min, Math.ceil(genomes / (Math.max(1, slots) * 4)));
}

/** `genomes` cut into spans of `size` (the last one shorter). */
export function spans(genomes: number, size: number): Span[] {
  if (!Number.isInteger(size) || size < 1) throw new RangeError(`chunk size must be a whole number >= 1 (got ${size})`);
  const out: Span[] = [];
  for (let start = 0; start < genomes; start += size) out.push({ start, count: Math.min(size, genomes - start) });
  return out;
}

/** "0-3, 7, 9-10": candidate lists stay readable in error messages. */
export function ranges(xs: readonly number[]): string {
  const parts: string[] = [];
  for (let k = 0; k < xs.length;) {
    let j = k;
    while (j + 1 < xs.length && xs[j + 1] === xs[j] + 1) j++;
    parts.push(j === k ? `${xs[k]}` : `${xs[k]}-${xs[j]}`);
    k = j + 1;
  }
  return parts.join(', ');
}

/** A batch failed on every attempt; the message lists the candidates and each attempt's cause. */
export class SimPoolError extends Error {
  override name = 'SimPoolError';
  constructor(
    message: string,
    readonly candidates: number[],
    readonly causes: string[],
  ) {
    super(message);
  }
}

/** "candidates 0-3 could not be simulated after 3 attempts: attempt 1: ...; ..." (`what` names a scenario's episodes). */
export function failureMessage(indices: readonly number[], causes: readonly string[], what = ''): string {
  return (
    `${what}candidate${indices.length > 1 ? 's' : ''} ${ranges(indices)} could not be simulated after ${causes.length} attempt${causes.length > 1 ? 's' : ''}: ` +
    causes.map((c, k) => `attempt ${k + 1}: ${c}`).join('; ')
  );
}

export function abortReason(signal: AbortSignalLike): AbortError {
  const r = signal.reason;
  return new AbortError(
    r instanceof Error && r.message && r.name !== 'AbortError' ? r.message : 'simulation cancelled',
  );
}

/**
 * One call's results as its chunks come in, whichever way they come: each genome's result is
 * stored at its index and reported to onResult once; the call resolves when every genome has a
 * result and no check is outstanding, or rejects on the first failure or when its signal fires.
 * After it settles, late deliveries are ignored, so a chunk answered twice is never counted twice.
 */
export class Collector<R> {
  readonly promise: Promise<R[]>;
  private readonly results: R[];
  private readonly has: boolean[];
  private readonly reported: boolean[];
  private missing: number;
  private holds = 0;
  private settled = false;
  private resolve!: (r: R[]) => void;
  private reject!: (e: unknown) => void;
  private readonly onAbort: (() => void) | null = null;

  constructor(
    readonly size: number,
    private readonly opts: {
      onResult?: (i: number, r: R) => void;
      signal?: AbortSignalLike;
      /** Once, when the call settles (err null: every result is in); the owner drops or stops the call's work. */
      onSettle?: (err: unknown) => void;
    } = {},
  ) {
    this.promise = new Promise<R[]>((resolve, reject) => {
      this.resolve = resolve;
      this.reject = reject;
    });
    this.results = new Array(size);
    this.has = new Array(size).fill(false);
    this.reported = new Array(size).fill(false);
    this.missing = size;
    const { signal } = opts;
    if (signal) {
      if (signal.aborted) {
        void Promise.resolve().then(() => this.fail(abortReason(signal)));
        return;
      }
      this.onAbort = () => this.fail(abortReason(signal));
      signal.addEventListener('abort', this.onAbort, { once: true });
    }
    if (size === 0) void Promise.resolve().then(() => this.settle());
  }

  /** The call has resolved or rejected. */
  get done(): boolean {
    return this.settled;
  }

  /** Results of genomes start, start + 1, ...; false (and nothing stored) once the call has settled. */
  take(start: number, out: readonly R[]): boolean {
    if (this.settled) return false;
    if (start < 0 || start + out.length > this.size)
      throw new RangeError(`results for genomes ${start}-${start + out.length - 1} of a call with ${this.size}`);
    try {
      out.forEach((r, k) => {
        const i = start + k;
        this.results[i] = r;
        if (!this.has[i]) {
          this.has[i] = true;
          this.missing--;
        }
        if (!this.reported[i]) {
          this.reported[i] = true;
          this.opts.onResult?.(i, r);
        }
      });
    } catch (e) {
      this.fail(e);
      return false;
    }
    this.settle();
    return true;
  }

  /** Results of genomes start..start+count-1 turn out wrong: they are needed again (onResult is not called twice). */
  reopen(start: number, count: number): void {
    for (let i = start; i < start + count; i++) {
      if (this.has[i]) {
        this.has[i] = false;
        this.missing++;
      }
    }
  }

  /** Keeps the call from resolving until the returned function is called (a check still under way). */
  hold(): () => void {
    this.holds++;
    let released = false;
    return () => {
      if (released) return;
      released = true;
      this.holds--;
      this.settle();
    };
  }

  fail(err: unknown): void {
    if (this.settled) return;
    this.end(err);
    this.reject(err);
  }

  private settle(): void {
    if (this.settled || this.missing > 0 || this.holds > 0) return;
    this.end(null);
    this.resolve(this.results);
  }

  private end(err: unknown): void {
    this.settled = true;
    if (this.onAbort) this.opts.signal!.removeEventListener('abort', this.onAbort);
    this.opts.onSettle?.(err);
  }
}
