/**
 * One live play session: its own worker (workers/play-service.ts) running one genome on one
 * scenario. The session ends when its signal aborts (a new scenario, a reset, leaving play mode):
 * the worker is terminated at once, which stops an episode mid-step, and whatever it still
 * answers is dropped, so an old session can never write over a new one.
 */
import { wrap, type Remote } from 'comlink';
import { errorText } from '../../core/util/error-text.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { PlayFrame, PlayWorkerApi } from '../../workers/play-api.ts';
import { AbortError } from '../../workers/evaluator.ts';

export interface SessionStart {
  engine: string;
  task: TaskConfig;
  genome: Float32Array;
  scenario: number;
  signal: AbortSignal;
  /** The session failed (its worker, or a call): the message, once; not after the signal aborted. */
  onError(message: string): void;
}

export class PlaySession {
  private readonly worker: Worker;
  private readonly api: Remote<PlayWorkerApi>;
  private readonly signal: AbortSignal;
  private failed = false;

  private constructor(private readonly opts: SessionStart) {
    this.signal = opts.signal;
    this.worker = new Worker(new URL('../../workers/play-worker.browser.ts', import.meta.url), {
      type: 'module',
      name: 'ragdoll-play',
    });
    this.worker.addEventListener('error', (e) => {
      e.preventDefault();
      this.fail(`the play worker failed: ${e.message || 'error while loading or running it'}`);
    });
    this.api = wrap<PlayWorkerApi>(this.worker);
    this.signal.addEventListener('abort', () => this.worker.terminate(), { once: true });
  }

  /**
   * Starts a session. Every failure is reported through onError (once) and rejects; a session
   * cancelled meanwhile never settles (nobody waits for it any more).
   */
  static async start(opts: SessionStart): Promise<PlaySession> {
    if (opts.signal.aborted) throw new AbortError('play session cancelled');
    let s: PlaySession;
    try {
      s = new PlaySession(opts);
    } catch (e) {
      opts.onError(errorText(e));
      throw e;
    }
    await s.call((api) => api.start(opts.engine, opts.task, opts.genome.slice(), opts.scenario));
    return s;
  }

  get live(): boolean {
    return !this.signal.aborted && !this.failed;
  }

  /** Simulates `steps` steps; the frame after them (never resolves for an ended session). */
  advance(steps: number): Promise<PlayFrame> {
    return this.call((api) => api.advance(steps));
  }

  push(part: number, force: { x: number; y: number; z: number }, seconds: number): void {
    this.fire((api) => api.push(part, force, seconds));
  }

  steer(target: { x: number; z: number } | null, speed?: number | null): Promise<void> {
    return this.call((api) => api.steer(target, speed));
  }

  reset(): Promise<void> {
    return this.call((api) => api.reset());
  }

  /** A call whose answer is dropped once the session ended; a failure ends the session. */
  private call<T>(f: (api: Remote<PlayWorkerApi>) => Promise<T>): Promise<T> {
    if (!this.live) return new Promise<T>(() => {});
    return new Promise<T>((resolve, reject) => {
      f(this.api).then(
        (v) => {
          if (this.live) resolve(v);
        },
        (e) => {
          if (this.signal.aborted) return;
          this.fail(errorText(e));
          reject(e instanceof Error ? e : new Error(String(e)));
        },
      );
    });
  }

  private fire(f: (api: Remote<PlayWorkerApi>) => Promise<void>): void {
    this.call(f).catch(() => {});
  }

  private fail(message: string): void {
    if (this.failed || this.signal.aborted) return;
    this.failed = true;
    this.worker.terminate();
    this.opts.onError(message);
  }
}
