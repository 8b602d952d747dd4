/**
 * Data that crosses the strategy's boundary: candidates going out to be simulated, results
 * coming back, and the per-generation record that goes into the run file. Plain data only, so
 * records survive JSON, IndexedDB and structured cloning unchanged.
 */
import type { TermValues } from '../fitness/terms.ts';
import type { GaitReport } from '../fitness/gait-report.ts';
import type { GaitQuality } from '../fitness/gait-quality.ts';

/** One scenario's outcome for a candidate (a task with scenarios, core/scenario/scenarios.ts). */
export interface ScenarioSummary {
  name: string;
  fitness: number;
  terms: TermValues;
  gait: GaitReport;
  quality: GaitQuality;
  /** Not simulated: the first scenario scored below the task's scenarioGate. */
  skipped: boolean;
}

export interface CandidateFlags {
  /** The simulation produced NaN/Infinity (or the evaluator returned a non-finite fitness). */
  nonFinite: boolean;
  /** A body left the arena. */
  outOfArena: boolean;
}

/** What an evaluation says about one genome (structurally an EvalResult without poses). */
export interface CandidateResult {
  fitness: number;
  terms: TermValues;
  stateHash: string;
  steps: number;
  flags: CandidateFlags;
  /** The strict gait report (core/fitness/gait-report.ts), when the evaluator gives one. */
  gait?: GaitReport;
  /** Speed, step length, cadence, torso, stance knee (core/fitness/gait-quality.ts), when the evaluator gives them. */
  quality?: GaitQuality;
  /** A task with scenarios: each scenario's outcome, in order. */
  scenarios?: ScenarioSummary[];
}

export interface Candidate {
  genome: Float32Array;
  /** Copied unchanged from the previous generation's best (thesis 3.1.4). */
  elite: boolean;
  /** known result (elites: deterministic physics, not re-simulated) */
  known: CandidateResult | null;
  /**
   * Indices in the previous generation of what it was made from (an elite: itself; a child: the
   * parent it starts as, then the other). Absent in generation 0 and for strategies without
   * parents; written to its record's `parents`, never read by any operator.
   */
  parents?: number[];
}

export interface GenerationStats {
  best: number;
  mean: number;
  median: number;
  min: number;
  /** Population standard deviation (divides by n, not n - 1). */
  std: number;
  /** First candidate with the best fitness. */
  bestIndex: number;
  bestTerms: TermValues;
}

export interface GenerationRecord {
  index: number;
  /** Candidate order. These values, with config and seed, are all a rebuild needs. */
  fitness: number[];
  /** Per term name, candidate order. */
  terms: Record<string, number[]>;
  /** Per candidate: hash of the simulated trajectory (replay compares against it). */
  stateHash: string[];
  /** Per candidate. */
  elite: boolean[];
  stats: GenerationStats;
  /** Hash over all genomes of this generation, in order (see hashGenomes). */
  genomeHash: string;
  /** Episodes simulated. */
  evaluated: number;
  /** Elites whose result was reused instead of re-simulated. */
  reused: number;
  /** Per candidate: physics steps simulated (fewer than the episode's when it ended early). Always written; optional on read. */
  steps?: number[];
  /** Per candidate: bit set of FLAG_NON_FINITE | FLAG_OUT_OF_ARENA (0 = clean run). Always written; optional on read. */
  flags?: number[];
  /** The gait report of the generation's best candidate (stats.bestIndex); null when it has none. Run file v4 (RUN_VERSION); absent in older files. */
  bestGait?: GaitReport | null;
  /** The gait quality figures of the generation's best candidate; null when it has none. Run file v5. */
  bestQuality?: GaitQuality | null;
  /** A task with scenarios: per scenario name, each candidate's fitness in it (candidate order). Run file v5. */
  scenarioFitness?: Record<string, number[]>;
  /** A task with scenarios: the best candidate's outcome in each. Run file v5. */
  bestScenarios?: ScenarioSummary[] | null;
  /**
   * Per candidate, the indices of its parents in the previous generation (an elite: itself; a
   * child: the one or two it was bred from). Run file v6; absent in older files, in generation 0
   * and for strategies without parents.
   */
  parents?: number[][];
}

export const FLAG_NON_FINITE = 1;
export const FLAG_OUT_OF_ARENA = 2;

export type StopReason = 'generations' | 'target' | 'stagnation';
