/**
 * One generation evaluated for the view at 1x-8x: every drawn candidate simulated with its poses
 * recorded, the elites drawn from the previous generation's recordings (or re-recorded for
 * display), the rest evaluated plainly. Recordings reach the view (RunView) as they arrive; the
 * results handed back are exactly what a plain evaluation gives (stripPoses).
 */
import { eliteIndices } from '../../core/search/ga/elitism.ts';
import { resultFromRecord } from '../../core/search/record.ts';
import type { Candidate, CandidateResult, GenerationRecord } from '../../core/search/types.ts';
import type { TermValues } from '../../core/fitness/terms.ts';
import type { GaitReport } from '../../core/fitness/gait-report.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { EvalResult } from '../../sim/evaluate.ts';
import { recordOne, type Evaluator } from '../../workers/evaluator.ts';
import type { Shown } from './run-types.ts';

/** A completed generation: its candidates and whatever poses were recorded (by candidate). */
export interface Previous {
  record: GenerationRecord;
  candidates: Candidate[];
  poses: (Float32Array | null)[];
}

/** A generation evaluated with recordings: what the view shows of it, and its recordings by slot. */
export interface PacedGeneration {
  generation: number;
  task: TaskConfig;
  shown: Shown;
  /** By slot (= candidate index): its recording once in (null: not yet, or not drawn). */
  poses: (Float32Array | null)[];
  /** Slots whose recording will not come (an elite whose display recording failed). */
  dropped: Set<number>;
  complete: boolean;
}

/** Where a paced generation's recordings go as they arrive (RunView). */
export interface PacedSink {
  /** The generation's evaluation begins (the view may start playing it now). */
  begin(gen: PacedGeneration): void;
  /** Slot `slot`'s recording (and result) is in: gen.poses and gen.shown hold it already. */
  placed(gen: PacedGeneration, slot: number): void;
  /** Slot `slot`'s recording will not come. */
  dropped(gen: PacedGeneration, slot: number): void;
}

/** The GA's view of a simulation: the result without the recording. */
export function stripPoses(r: EvalResult & { poses?: Float32Array }): CandidateResult {
  // Every field the search records (what a headless run records from the same result), without the poses.
  return {
    fitness: r.fitness,
    terms: r.terms,
    stateHash: r.stateHash,
    steps: r.steps,
    flags: { nonFinite: r.flags.nonFinite, outOfArena: r.flags.outOfArena },
    gait: r.gait,
    ...(r.quality ? { quality: r.quality } : {}),
    ...(r.scenarios
      ? {
          scenarios: r.scenarios.map(({ name, fitness, terms, gait, quality, skipped }) => ({
            name,
            fitness,
            terms,
            gait,
            quality,
            skipped,
          })),
        }
      : {}),
  };
}

export function termsAt(record: GenerationRecord, i: number): TermValues {
  return resultFromRecord(record, i).terms;
}

/**
 * One paced generation: slots 0..elites-1 are the elites (their poses from the previous
 * generation's recordings, or re-recorded for display), then the bred candidates in order.
 */
export async function evaluatePaced(a: {
  pool: Evaluator;
  task: TaskConfig;
  genomes: Float32Array[];
  elites: number;
  generation: number;
  prev: Previous | null;
  maxShown: number;
  sink: PacedSink;
  tick: (i: number, r: CandidateResult) => void;
  call: { signal: AbortSignal; engine: string };
}): Promise<CandidateResult[]> {
  const { pool, task, genomes, elites, generation, prev, sink, tick, call } = a;
  const population = elites + genomes.length;
  const shownN = Math.min(population, a.maxShown);
  const poses: (Float32Array | null)[] = new Array(population).fill(null);
  const gen: PacedGeneration = {
    generation,
    task,
    poses,
    dropped: new Set(),
    complete: false,
    shown: {
      kind: 'generation',
      generation,
      task,
      candidate: Array.from({ length: shownN }, (_, i) => i),
      elite: Array.from({ length: shownN }, (_, i) => i < elites),
      fitness: new Array(shownN).fill(null),
      terms: new Array(shownN).fill(null),
      gait: new Array(shownN).fill(null),
      bestSlot: -1,
      version: 0,
    },
  };
  sink.begin(gen);
  const shown = gen.shown;
  const place = (slot: number, p: Float32Array, fitness: number, terms: TermValues, gait: GaitReport | null) => {
    if (slot >= shownN) return;
    poses[slot] = p;
    shown.fitness[slot] = fitness;
    shown.terms[slot] = terms;
    shown.gait[slot] = gait;
    if (shown.bestSlot < 0 || fitness > (shown.fitness[shown.bestSlot] ?? -Infinity)) shown.bestSlot = slot;
    sink.placed(gen, slot);
  };
  const drop = (slot: number) => {
    gen.dropped.add(slot);
    sink.dropped(gen, slot);
  };

  // Elites: results known; draw them from the previous generation's recordings when there are some.
  const display: Array<() => Promise<void>> = [];
  if (elites > 0 && prev) {
    const src = eliteIndices(prev.record.fitness, elites);
    src.forEach((from, slot) => {
      if (slot >= shownN) return;
      const fitness = prev.record.fitness[from],
        terms = termsAt(prev.record, from);
      // The record keeps the report of its best only; a re-recording gives it for any elite.
      const gait = resultFromRecord(prev.record, from).gait ?? null;
      const p = prev.poses[from];
      if (p) {
        place(slot, p, fitness, terms, gait);
        return;
      }
      // Display only: a failure here must not fail the generation, the elite is just not drawn.
      display.push(() =>
        recordOne(pool, task, prev.candidates[from].genome, call).then(
          (r) => place(slot, r.poses, fitness, terms, r.gait),
          () => drop(slot),
        ),
      );
    });
  } else {
    for (let slot = 0; slot < Math.min(elites, shownN); slot++) drop(slot);
  }

  const results: CandidateResult[] = new Array(genomes.length);
  const recorded: number[] = [],
    rest: number[] = [];
  genomes.forEach((_, i) => (elites + i < shownN ? recorded : rest).push(i));
  const jobs: Array<() => Promise<void>> = recorded.map(
    (i) => () =>
      recordOne(pool, task, genomes[i], call).then((r) => {
        const res = stripPoses(r);
        results[i] = res;
        place(elites + i, r.poses, res.fitness, res.terms, res.gait ?? null);
        tick(i, res);
      }),
  );
  // Recordings go ahead of queued work, first come first served: submitted in slot order, they play roughly in order.
  const pending: Promise<void>[] = [...display, ...jobs].map((job) => job());
  if (rest.length > 0) {
    // Candidates beyond what is drawn: plain evaluation, no recording.
    pending.push(
      pool
        .evaluate(
          task,
          rest.map((i) => genomes[i]),
          { ...call, onResult: (k, r) => tick(rest[k], stripPoses(r)) },
        )
        .then((out) => {
          out.forEach((r, k) => {
            results[rest[k]] = stripPoses(r);
          });
        }),
    );
  }
  await Promise.all(pending);
  return results;
}
