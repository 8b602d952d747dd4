/**
 * What evaluate() returns, and the one function that makes a scenario task's candidate result
 * from its scenarios' episodes. No engine here: the pool and the farm's coordinator combine
 * episodes on threads that never load Rapier.
 */
import { emptyGaitReport, type GaitReport } from '../core/fitness/gait-report.ts';
import { emptyGaitQuality, type GaitQuality } from '../core/fitness/gait-quality.ts';
import type { TermValues } from '../core/fitness/terms.ts';
import { aggregateFitness, passesGate, scenarioNames } from '../core/scenario/scenarios.ts';
import type { TaskConfig } from '../core/task.ts';
import { Hasher } from '../core/util/hash.ts';

export interface EvalFlags {
  /**
   * A body's position or rotation became NaN or infinite, or the genome held a value that is
   * not a finite number in [-1, 1] (the engine silently freezes on a NaN impulse, which would
   * otherwise score a perfect "stand").
   */
  nonFinite: boolean;
  /** A body left the arena (farther than arenaRadius from the start, or fell below the ground). */
  outOfArena: boolean;
}

export interface EvalResult {
  /** Weighted mean of the task's terms, in [0, 1]; 0 when a flag is set. */
  fitness: number;
  terms: TermValues;
  /** Physics steps simulated (fewer than the episode's when it ended early). */
  steps: number;
  /** 64-bit hash (hex) of every body's position and rotation at every sample. */
  stateHash: string;
  flags: EvalFlags;
  /** The strict gait report (core/fitness/gait-report.ts), judged through one extra second after the episode. */
  gait: GaitReport;
  /** Speed, step length, cadence, torso pitch, stance knee (core/fitness/gait-quality.ts); always set by evaluate(). */
  quality?: GaitQuality;
  /**
   * A task with scenarios: each one's result, in order (gait and quality above are the first
   * one's). Absent for a task without scenarios.
   */
  scenarios?: ScenarioResult[];
}

/** One scenario's episode (core/scenario/scenarios.ts): an episode's result, its quality always set. */
export interface ScenarioResult extends Omit<EvalResult, 'quality' | 'scenarios'> {
  name: string;
  quality: GaitQuality;
  /** Not simulated: the first scenario scored below task.scenarioGate (fitness 0). */
  skipped: boolean;
}

/**
 * A scenario task's candidate result from its scenarios' own episodes: `episodes[i]` is
 * evaluate(genome, scenarioTasks(task)[i]), or undefined when it was not simulated (only allowed
 * below the gate). The one place the combination is made: evaluate() and the schedulers that run
 * scenario episodes as units of their own (the pool, the farm) both call it, so their results
 * cannot drift apart. Below the gate a later scenario reads as not simulated even when it was
 * (a recording of it), so every path agrees on every field. Fitness and every term aggregated as
 * the task says, the state hash over the scenarios' hashes in order, steps summed, gait and
 * quality the first scenario's.
 */
export function combineScenarios(task: TaskConfig, episodes: readonly (EvalResult | undefined)[]): EvalResult {
  const names = scenarioNames(task);
  if (!task.scenarios || episodes.length !== names.length)
    throw new RangeError(
      `combineScenarios: ${episodes.length} episodes for a task with ${task.scenarios ? names.length : 'no'} scenarios`,
    );
  const first = episodes[0];
  if (!first) throw new RangeError("combineScenarios: the first scenario's episode is missing");
  const gated = !passesGate(task, first.fitness);
  const results: ScenarioResult[] = episodes.map((r, i) => {
    const skipped = i > 0 && gated;
    if (skipped)
      return {
        name: names[i],
        fitness: 0,
        terms: zeroTerms(task),
        steps: 0,
        stateHash: new Hasher().word(0).hex(),
        flags: { nonFinite: false, outOfArena: false },
        gait: emptyGaitReport(),
        quality: emptyGaitQuality(),
        skipped,
      };
    if (!r) throw new RangeError(`combineScenarios: scenario ${i} (${names[i]}) passed the gate but has no episode`);
    return {
      name: names[i],
      fitness: r.fitness,
      terms: r.terms,
      steps: r.steps,
      stateHash: r.stateHash,
      flags: r.flags,
      gait: r.gait,
      quality: r.quality ?? emptyGaitQuality(),
      skipped,
    };
  });
  const terms: TermValues = {};
  for (const t of task.fitness.terms)
    terms[t.term] = aggregateFitness(
      task,
      results.map((r) => r.terms[t.term] ?? 0),
    );
  const h = new Hasher();
  let steps = 0;
  for (const r of results) {
    h.string(r.stateHash);
    steps += r.steps;
  }
  return {
    fitness: aggregateFitness(
      task,
      results.map((r) => r.fitness),
    ),
    terms,
    steps,
    stateHash: h.hex(),
    flags: { nonFinite: results.some((r) => r.flags.nonFinite), outOfArena: results.some((r) => r.flags.outOfArena) },
    gait: results[0].gait,
    quality: results[0].quality,
    scenarios: results,
  };
}

/** Every term of the task at 0 (a failed or unsimulated episode). */
export function zeroTerms(task: TaskConfig): TermValues {
  const t: TermValues = {};
  for (const x of task.fitness.terms) t[x.term] = 0;
  return t;
}
