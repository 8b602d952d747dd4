/** What the evolve controller and the page share about a run: its speeds, states, events and what the scene shows. */
import type { GenerationRecord } from '../../core/search/types.ts';
import type { TermValues } from '../../core/fitness/terms.ts';
import type { GaitReport } from '../../core/fitness/gait-report.ts';
import type { RunFile } from '../../core/runfile/runfile.ts';
import type { RunSink } from '../../core/runfile/lifecycle.ts';
import type { TaskConfig } from '../../core/task.ts';

export type Speed = 1 | 2 | 4 | 8 | 'max';
export const SPEEDS: readonly Speed[] = [1, 2, 4, 8, 'max'];

/** Ragdolls drawn at once; a bigger population is still evaluated in full, only not all drawn. */
export const MAX_SHOWN = 48;

export type RunState = 'idle' | 'starting' | 'running' | 'paused' | 'stopping';

/** What the scene shows: a generation being played (paced), or one candidate on a loop (Max, or the end of a run). */
export interface Shown {
  kind: 'none' | 'generation' | 'best';
  generation: number;
  task: TaskConfig | null;
  /** Per slot: the candidate's index in its generation. */
  candidate: number[];
  /** Per slot: copied unchanged from the previous generation (drawn with a green outline). */
  elite: boolean[];
  /** Per slot: the simulation's result, once known. */
  fitness: (number | null)[];
  terms: (TermValues | null)[];
  /** Per slot: the strict gait report (distance, steps, upright), once known. */
  gait: (GaitReport | null)[];
  /** Slot with the highest known fitness (-1: none yet). */
  bestSlot: number;
  /** Bumped on every change, so the view re-colours only when needed. */
  version: number;
}

export interface ControllerEvents {
  state(s: RunState): void;
  /** A generation's evaluation begins (index, population). */
  generationStart(generation: number, population: number, run: RunFile): void;
  /** Candidates of the current generation whose result is known (elites count as known). */
  progress(done: number, total: number): void;
  /** One episode was simulated for the GA (for evaluations per second). */
  evaluated(): void;
  /** A generation completed and, when runs are stored, has been saved. */
  generationDone(record: GenerationRecord, run: RunFile): void;
  /** The run ended: complete, stopped by the user, or failed (message; run is null if it never started). */
  finished(run: RunFile | null, how: 'complete' | 'stopped' | 'error', message?: string): void;
}

/** Where the page keeps a run: a RunSink (core/runfile) for the stored run it continues (null: a new one); see persist.ts. */
export type RunSinks = (storeId: string | null) => RunSink;
