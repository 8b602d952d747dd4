/**
 * The page's test and debugging hook, `window.__ragdoll`: the run as computed in this page.
 * Its fields are stable (e2e tests read them); mountPage (mount-page.ts) returns it.
 */
import type { GenerationRecord, RunFile } from '../core/runfile/types.ts';
import type { evaluateInWorkers } from './browser-pool.ts';
import type { RunState, Speed } from './model/evolve-controller.ts';

/** Test and debugging hook: the run as computed in this page (stable; e2e tests read it). */
export interface RagdollHook {
  readonly records: GenerationRecord[];
  readonly run: RunFile | null;
  readonly state: RunState;
  readonly speed: Speed;
  /** Live-view frames rendered in the last full second (none while the replay covers it). */
  readonly fps: number;
  readonly evalsPerSecond: number;
  /** Episodes simulated for the GA since the page loaded. */
  readonly evaluations: number;
  readonly storeId: string | null;
  /** Live-view frames rendered since the page loaded. */
  readonly frames: number;
  readonly quality: string;
  /** The 3D view's WebGL context is lost right now (the page says so; evolution goes on). */
  readonly glLost: boolean;
  /** Screen position of a drawn ragdoll's pelvis (to click it), or null. */
  screenPosition(slot: number): { x: number; y: number } | null;
  /** The live view's layout and show set (index.html #layout, #show-set), the slot clicked (-1: none) and the slots drawn. */
  readonly layout: string;
  readonly show: string;
  readonly selected: number;
  readonly drawnSlots: number[];
  /** "New best" cues given (generation, best, the record it beat), latest last. */
  readonly newBests: readonly { generation: number; best: number; previous: number }[];
  /** Mean cost of one live-view render (ms, smoothed): what the drawing takes from the main thread. */
  readonly renderMs: number;
  /** Genomes evaluated on a fresh pool of this page's workers (browser benchmark, cross-engine test). */
  evaluateInWorkers: typeof evaluateInWorkers;
}
declare global {
  interface Window {
    __ragdoll?: RagdollHook;
  }
}
