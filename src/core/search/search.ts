/**
 * What every search strategy (the GA, CMA-ES; entries in registry.ts) is to the rest of the
 * project: ask() hands out a generation's candidates, tell() takes their results in candidate
 * order and moves to the next generation, advance() does the same from a recorded generation
 * (rebuilding a run from its log, no physics). A strategy never simulates anything, so one
 * object drives the CLI, the page and the rebuild of any generation from a run file.
 */
import { hashGenomes } from './ga/breed.ts';
import type { RunConfig } from './settings.ts';
import { makeRecord } from './record.ts';
import type { Candidate, CandidateResult, GenerationRecord, StopReason } from './types.ts';

export interface SearchStrategy {
  readonly config: RunConfig;
  readonly seed: number;
  /** Index of the generation ask() returns. */
  readonly generation: number;
  /** The current generation's candidates (the same array until tell()). */
  ask(): Candidate[];
  /** Hash of the current generation's genomes (what its record's genomeHash will be). */
  genomeHash(): string;
  /**
   * Records the current generation and makes the next. `results` in candidate order (elites:
   * their `known` result); a wrong count or a negative fitness throws and changes nothing.
   */
  tell(results: readonly CandidateResult[]): GenerationRecord;
  /** Moves to the next generation as tell() would have, from the current generation's record. */
  advance(record: GenerationRecord): void;
  /** Why the run should stop after the generations told so far (null: keep going). */
  stopReason(): StopReason | null;
}

/**
 * What every strategy does the same way: a validated config and seed, the current generation's
 * candidates, their hash, tell() as "record, then advance()", and the stop rules. A strategy
 * sets `candidates` in its constructor and implements advance().
 */
export abstract class PopulationSearch implements SearchStrategy {
  readonly config: RunConfig;
  readonly seed: number;
  protected gen = 0;
  protected candidates: Candidate[] = [];
  protected readonly stop: StopTracker;

  constructor(config: RunConfig, seed: number) {
    if (!Number.isSafeInteger(seed) || seed < 0) throw new RangeError(`seed must be an integer >= 0, got ${seed}`);
    // Validated by whoever made it (createStrategy, strategies.ts): the strategies sit below the config module.
    this.config = config;
    this.seed = seed;
    this.stop = new StopTracker(this.config);
  }

  get generation(): number {
    return this.gen;
  }

  ask(): Candidate[] {
    return this.candidates;
  }

  genomeHash(): string {
    return hashGenomes(this.candidates.map((c) => c.genome));
  }

  /**
   * Non-finite fitness is recorded as 0 with the nonFinite flag; a negative fitness or a wrong
   * count throws and leaves the strategy unchanged.
   */
  tell(results: readonly CandidateResult[]): GenerationRecord {
    const n = this.candidates.length;
    if (!Array.isArray(results) || results.length !== n) {
      throw new RangeError(
        `generation ${this.gen}: expected ${n} results (one per candidate), got ${Array.isArray(results) ? results.length : typeof results}`,
      );
    }
    const record = makeRecord(this.gen, this.config.task, this.candidates, results, this.genomeHash());
    this.advance(record);
    return record;
  }

  stopReason(): StopReason | null {
    return this.stop.reason();
  }

  abstract advance(record: GenerationRecord): void;
}

/** A recorded generation does not match what the strategy rebuilds from config + seed + log. */
export class GenerationMismatchError extends Error {
  override name = 'GenerationMismatchError';
  constructor(
    readonly generation: number,
    message: string,
  ) {
    super(message);
  }
}

/**
 * Replays `records` (generations 0, 1, ... in order) into a fresh strategy. Each generation's
 * genomes are checked against its genomeHash first, so a log made with other operators, config
 * or seed fails at the first generation that differs.
 */
export function replayRecords<S extends SearchStrategy>(s: S, records: readonly GenerationRecord[]): S {
  records.forEach((rec, i) => {
    const n = s.ask().length;
    if (!rec || rec.index !== i)
      throw new GenerationMismatchError(
        i,
        `generation ${i}: record has index ${rec?.index}; records must be generations 0, 1, 2, ... in order`,
      );
    if (!Array.isArray(rec.fitness) || rec.fitness.length !== n)
      throw new GenerationMismatchError(
        i,
        `generation ${i}: ${rec.fitness?.length} fitness values recorded, the population is ${n}`,
      );
    const hash = s.genomeHash();
    if (rec.genomeHash !== hash) {
      throw new GenerationMismatchError(
        i,
        `generation ${i}: rebuilt genomes hash to ${hash} but the run recorded ${rec.genomeHash}; the run was made with different operators, config or seed`,
      );
    }
    try {
      s.advance(rec);
    } catch (e) {
      throw new GenerationMismatchError(
        i,
        `generation ${i}: cannot make the next generation from the recorded results: ${(e as Error).message}`,
      );
    }
  });
  return s;
}

/** The stop criteria of `config.ga` (generations, target fitness, stagnation), fed one generation's fitness values at a time. */
export class StopTracker {
  private generations = 0;
  private bestSoFar = -Infinity;
  private lastImprovement = -1;
  private lastBest = -Infinity;

  constructor(private readonly config: RunConfig) {}

  /** Generation `index` was told with these fitness values (the numbers the strategy used, not rec.stats). */
  record(index: number, fitness: readonly number[]): void {
    let best = -Infinity;
    for (const f of fitness) if (f > best) best = f;
    if (best > this.bestSoFar) {
      this.bestSoFar = best;
      this.lastImprovement = index;
    }
    this.lastBest = best;
    this.generations = index + 1;
  }

  reason(): StopReason | null {
    if (this.generations === 0) return null;
    const { stop, generations } = this.config.ga;
    if (stop.targetFitness !== null && this.lastBest >= stop.targetFitness) return 'target';
    if (stop.stagnation !== null && this.generations - 1 - this.lastImprovement >= stop.stagnation) return 'stagnation';
    if (this.generations >= generations) return 'generations';
    return null;
  }
}
