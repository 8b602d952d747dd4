/**
 * What the replay view offers the page (replay-view.ts implements it): the run it opens, a motion
 * known before the re-simulation ends, and the view's own surface.
 */
import type { RunFile } from '../../core/runfile/index.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { Evaluator } from '../../workers/evaluator.ts';
import type { GrowingMotion } from '../model/growing-motion.ts';
import type { PlayView } from '../play/play-view.ts';
import type { ReplayScene } from './replay-scene.ts';

export interface ReplayRun {
  id: string;
  name: string;
  run: RunFile;
}

/** A candidate's motion known before its re-simulation ends (the walker's, shipped with the page): played at once. */
export interface KnownMotion {
  generation: number;
  candidate: number;
  poses: Float32Array;
  lastFrame: number;
  /** The motion still arriving from the candidate's own episode (poses: its frames so far; share/early-link.ts). */
  growing?: GrowingMotion;
}

export interface ReplayView {
  readonly el: HTMLElement;
  /**
   * Covers the page at once with a title and a progress line, before the run is at hand; with
   * `early`, that motion plays meanwhile (open() with the same poses as `known` plays on undisturbed).
   */
  showPending(
    title: string,
    progress: string,
    early?: { task: TaskConfig; poses: Float32Array; lastFrame: number },
  ): void;
  /**
   * Opens the replay of `run` at a generation (default: the last) and candidate (default: its
   * best). With `known` for that candidate, its motion plays while the re-simulation checks it.
   */
  open(run: ReplayRun, generation?: number, candidate?: number, known?: KnownMotion): Promise<void>;
  close(): void;
  /**
   * What is shown (null: closed or pending): the run, candidate and, once re-simulated, its
   * genome. Each new selection dispatches `replay-select` on `el`, closing `replay-close`
   * (the page's address follows them: src/app/share).
   */
  readonly shown: { run: ReplayRun; generation: number; candidate: number; genome: Float32Array | null } | null;
  /** The 3D view (null before the first replay, or without WebGL): what picture and video export record. */
  readonly scene: ReplayScene | null;
  /** A row under the title for the page's own tools (share, export: src/app/share, src/app/export). */
  readonly tools: HTMLElement;
}

export interface ReplayViewOptions {
  pool: Evaluator;
  /** The page's play mode (none: no Play live button). */
  play?: PlayView;
  onOpenChange?(open: boolean): void;
}
