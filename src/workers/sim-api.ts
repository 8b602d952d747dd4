/**
 * The API every simulation worker exposes, in the browser (Web Worker) and in Node
 * (worker_threads) alike. Types only: the main thread imports this without pulling in Rapier.
 *
 * Genomes travel packed back to back in ONE Float32Array whose buffer is transferred, so a
 * batch costs one message and no structured clone of the genome data; recorded poses come
 * back transferred the same way.
 */
import type { TaskConfig } from '../core/task.ts';
import type { EvalResult } from '../sim/evaluate.ts';

export interface BatchOptions {
  /** Record every body's pose after every step (for the live view and replay). */
  record?: boolean;
  /** Engine build to simulate with (package name or engine id); default: the build new runs use. */
  engine?: string;
  /**
   * With `record` and one genome: a port the worker posts the recorded frames on while the
   * episode runs (FramesMessage, each chunk's buffer transferred; sim/evaluate.ts onFrames), so a
   * replay can play before the episode ends. The result is the same with it or without.
   */
  frames?: FramesPort;
}

/** A chunk of recorded frames: `from` is its first frame's index in the order a replay plays them. */
export interface FramesMessage {
  from: number;
  frames: Float32Array;
}

/** What the worker needs of a MessagePort (the browser's or worker_threads'); the caller's end closes it. */
export interface FramesPort {
  postMessage(message: FramesMessage, transfer: ArrayBuffer[]): void;
}

export type BatchResult = EvalResult & { poses?: Float32Array };

export interface SimWorkerApi {
  /** Initialises an engine build (idempotent; default: the build new runs use) and names it. */
  init(engine?: string): Promise<{ engine: string }>;
  /**
   * Simulates `count` genomes of genomeLength(task) floats each, packed back to back in
   * `packed`; returns one result per genome, in order.
   */
  evaluateBatch(task: TaskConfig, packed: Float32Array, count: number, opts?: BatchOptions): Promise<BatchResult[]>;
}
