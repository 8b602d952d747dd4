/**
 * Turning a generation's results into its GenerationRecord and back. The strategy derives the
 * elites' known results from the record (not from the raw results), so a strategy resumed from
 * a run file holds exactly the same state as one that never stopped.
 */
import type { TermValues } from '../fitness/terms.ts';
import type { TaskConfig } from '../task.ts';
import type { GaitReport } from '../fitness/gait-report.ts';
import { generationStats } from './stats.ts';
import {
  FLAG_NON_FINITE,
  FLAG_OUT_OF_ARENA,
  type Candidate,
  type CandidateResult,
  type GenerationRecord,
  type ScenarioSummary,
} from './types.ts';
import type { GaitQuality } from '../fitness/gait-quality.ts';

/** Term names of a task, in config order, without duplicates. */
export function termNames(task: TaskConfig): string[] {
  return [...new Set(task.fitness.terms.map((t) => t.term))];
}

/** 0 for anything that is not a finite number; -0 becomes 0 so values compare equal after JSON. */
function clean(x: unknown): number {
  return typeof x === 'number' && Number.isFinite(x) ? x + 0 : 0;
}

/**
 * Sanitises one result. A non-finite fitness (an evaluator bug or a blown-up simulation the
 * evaluator did not catch) becomes 0 with the nonFinite flag, as the simulator itself does: a
 * NaN must never reach selection, and JSON cannot store it. A negative fitness is outside the
 * [0, 1] contract of every fitness term and is refused.
 */
export function normaliseResult(r: CandidateResult, names: readonly string[], where: string): CandidateResult {
  if (!r || typeof r !== 'object') throw new TypeError(`${where}: expected a result object, got ${String(r)}`);
  const finite = typeof r.fitness === 'number' && Number.isFinite(r.fitness);
  if (finite && r.fitness < 0) throw new RangeError(`${where}: fitness ${r.fitness} is negative; fitness must be >= 0`);
  const terms: TermValues = {};
  for (const n of names)
    (terms as Record<string, number>)[n] = finite ? clean((r.terms as Record<string, unknown> | undefined)?.[n]) : 0;
  return {
    fitness: finite ? r.fitness + 0 : 0,
    terms,
    stateHash: String(r.stateHash ?? ''),
    steps: clean(r.steps),
    flags: { nonFinite: !finite || !!r.flags?.nonFinite, outOfArena: !!r.flags?.outOfArena },
    ...(isGaitReport(r.gait) ? { gait: { ...r.gait } } : {}),
    ...(isQuality(r.quality) ? { quality: { ...r.quality } } : {}),
    ...(Array.isArray(r.scenarios) ? { scenarios: r.scenarios.map((x) => normaliseScenario(x, names)) } : {}),
  };
}

const QUALITY_KEYS = ['speed', 'stepLength', 'cadence', 'torsoPitchMean', 'torsoPitchWorst', 'stanceKnee'] as const;

function isQuality(q: unknown): q is GaitQuality {
  if (!q || typeof q !== 'object') return false;
  const x = q as Record<string, unknown>;
  return QUALITY_KEYS.every((k) => typeof x[k] === 'number' && Number.isFinite(x[k]));
}

function normaliseScenario(x: ScenarioSummary, names: readonly string[]): ScenarioSummary {
  const terms: TermValues = {};
  for (const n of names)
    (terms as Record<string, number>)[n] = clean((x.terms as Record<string, unknown> | undefined)?.[n]);
  return {
    name: String(x.name),
    fitness: clean(x.fitness),
    terms,
    gait: isGaitReport(x.gait)
      ? { ...x.gait }
      : { distance: 0, upright: false, fallSeconds: 0, steps: 0, flight: 0, seconds: 0 },
    quality: isQuality(x.quality)
      ? { ...x.quality }
      : { speed: 0, stepLength: 0, cadence: 0, torsoPitchMean: 0, torsoPitchWorst: 0, stanceKnee: 0 },
    skipped: x.skipped === true,
  };
}

function isGaitReport(g: unknown): g is GaitReport {
  if (!g || typeof g !== 'object') return false;
  const x = g as Record<string, unknown>;
  const num = (v: unknown) => typeof v === 'number' && Number.isFinite(v);
  return (
    num(x.distance) &&
    typeof x.upright === 'boolean' &&
    (x.fallSeconds === null || num(x.fallSeconds)) &&
    num(x.steps) &&
    num(x.flight) &&
    num(x.seconds)
  );
}

export function flagBits(f: CandidateResult['flags']): number {
  return (f.nonFinite ? FLAG_NON_FINITE : 0) | (f.outOfArena ? FLAG_OUT_OF_ARENA : 0);
}

export function makeRecord(
  index: number,
  task: TaskConfig,
  candidates: readonly Candidate[],
  results: readonly CandidateResult[],
  genomeHash: string,
): GenerationRecord {
  const names = termNames(task);
  const rs = results.map((r, i) => normaliseResult(r, names, `generation ${index}, candidate ${i}`));
  const terms: Record<string, number[]> = {};
  for (const n of names) terms[n] = rs.map((r) => (r.terms as Record<string, number>)[n]);
  const fitness = rs.map((r) => r.fitness);
  const reused = candidates.filter((c) => c.known !== null).length;
  const stats = generationStats(fitness, (i) => rs[i].terms);
  return {
    index,
    fitness,
    terms,
    stateHash: rs.map((r) => r.stateHash),
    elite: candidates.map((c) => c.elite),
    stats,
    genomeHash,
    evaluated: candidates.length - reused,
    reused,
    steps: rs.map((r) => r.steps),
    flags: rs.map((r) => flagBits(r.flags)),
    bestGait: rs[stats.bestIndex].gait ?? null,
    ...(rs[stats.bestIndex].quality ? { bestQuality: rs[stats.bestIndex].quality } : {}),
    ...(task.scenarios
      ? scenarioFields(
          task.scenarios.map((x) => x.name),
          rs,
          stats.bestIndex,
        )
      : {}),
    ...parentsField(index, candidates),
  };
}

/** Every candidate's parents when the strategy gave them (generation 0 and CMA-ES have none). */
function parentsField(index: number, candidates: readonly Candidate[]): Pick<GenerationRecord, 'parents'> {
  if (index === 0 || candidates.length === 0 || !candidates.every((c) => Array.isArray(c.parents))) return {};
  return { parents: candidates.map((c) => [...c.parents!]) };
}

/** Per scenario, every candidate's fitness (0 where a result has none: an elite carried over), and the best's outcomes. */
function scenarioFields(
  names: readonly string[],
  rs: readonly CandidateResult[],
  best: number,
): Pick<GenerationRecord, 'scenarioFitness' | 'bestScenarios'> {
  const scenarioFitness: Record<string, number[]> = {};
  names.forEach((n, k) => {
    scenarioFitness[n] = rs.map((r) => r.scenarios?.[k]?.fitness ?? 0);
  });
  return { scenarioFitness, bestScenarios: rs[best].scenarios ?? null };
}

/**
 * Candidate i's result as the record stores it. Records without `steps`/`flags` (written by
 * hand or trimmed) fall back to 0 and no flags: those fields are informational and never
 * influence breeding.
 */
export function resultFromRecord(rec: GenerationRecord, i: number): CandidateResult {
  const terms: TermValues = {};
  for (const [n, v] of Object.entries(rec.terms)) (terms as Record<string, number>)[n] = v[i];
  const bits = rec.flags?.[i] ?? 0;
  return {
    fitness: rec.fitness[i],
    terms,
    stateHash: rec.stateHash[i],
    steps: rec.steps?.[i] ?? 0,
    flags: { nonFinite: (bits & FLAG_NON_FINITE) !== 0, outOfArena: (bits & FLAG_OUT_OF_ARENA) !== 0 },
    // Only the best candidate's report is stored (an elite carried over keeps it).
    ...(i === rec.stats.bestIndex && rec.bestGait ? { gait: { ...rec.bestGait } } : {}),
    ...(i === rec.stats.bestIndex && rec.bestQuality ? { quality: { ...rec.bestQuality } } : {}),
    ...(i === rec.stats.bestIndex && rec.bestScenarios ? { scenarios: rec.bestScenarios.map((x) => ({ ...x })) } : {}),
  };
}
