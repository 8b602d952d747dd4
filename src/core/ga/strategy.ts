/**
 * The GA as an ask/tell strategy: ask() hands out a generation's candidates, tell() takes their
 * results (candidate order) and breeds the next generation. The strategy never simulates
 * anything, so the same object drives the headless CLI, the browser, and rebuilding
 * generations from a run file.
 */
import { breed, hashGenomes, initialPopulation } from './breed.ts';
import { parseRunConfig, type RunConfig } from './config.ts';
import { makeRecord, resultFromRecord } from './record.ts';
import type { Candidate, CandidateResult, GenerationRecord, StopReason } from './types.ts';

/** A recorded generation does not match what the operators rebuild from config + seed + log. */
export class GenerationMismatchError extends Error {
  override name = 'GenerationMismatchError';
  constructor(readonly generation: number, message: string) {
    super(message);
  }
}

export class Strategy {
  readonly config: RunConfig;
  readonly seed: number;
  private gen = 0;
  private candidates: Candidate[];
  private bestSoFar = -Infinity;
  private lastImprovement = -1;
  private lastBest = -Infinity;

  constructor(config: RunConfig, seed: number) {
    if (!Number.isSafeInteger(seed) || seed < 0) throw new RangeError(`seed must be an integer >= 0, got ${seed}`);
    this.config = parseRunConfig(config);
    this.seed = seed;
    this.candidates = initialPopulation(this.config, seed);
  }

  /** Index of the generation ask() returns. */
  get generation(): number {
    return this.gen;
  }

  /** The current generation's candidates (the same array until tell()). */
  ask(): Candidate[] {
    return this.candidates;
  }

  /** Hash of the current generation's genomes (what its record's genomeHash will be). */
  genomeHash(): string {
    return hashGenomes(this.candidates.map((c) => c.genome));
  }

  /**
   * Records the current generation and breeds the next. `results` in candidate order; for
   * elites pass their `known` result. Non-finite fitness is recorded as 0 with the nonFinite
   * flag; a negative fitness or a wrong count throws and leaves the strategy unchanged.
   */
  tell(results: readonly CandidateResult[]): GenerationRecord {
    const n = this.candidates.length;
    if (!Array.isArray(results) || results.length !== n) {
      throw new RangeError(`generation ${this.gen}: expected ${n} results (one per candidate), got ${Array.isArray(results) ? results.length : typeof results}`);
    }
    const record = makeRecord(this.gen, this.config.task, this.candidates, results, this.genomeHash());
    this.advance(record);
    return record;
  }

  /** Why the run should stop after the generations told so far (null: keep going). */
  stopReason(): StopReason | null {
    if (this.gen === 0) return null;
    const { stop, generations } = this.config.ga;
    if (stop.targetFitness !== null && this.lastBest >= stop.targetFitness) return 'target';
    if (stop.stagnation !== null && this.gen - 1 - this.lastImprovement >= stop.stagnation) return 'stagnation';
    if (this.gen >= generations) return 'generations';
    return null;
  }

  /**
   * Rebuilds the strategy after `records` by re-running the operators on the recorded fitness
   * values (no physics). Each generation's genomes are checked against its genomeHash first, so
   * a log made with other operators, config or seed fails at the first generation that differs.
   */
  static resume(config: RunConfig, seed: number, records: readonly GenerationRecord[]): Strategy {
    const s = new Strategy(config, seed);
    for (let i = 0; i < records.length; i++) s.replay(records[i], i);
    return s;
  }

  private replay(rec: GenerationRecord, i: number): void {
    const n = this.candidates.length;
    if (!rec || rec.index !== i) throw new GenerationMismatchError(i, `generation ${i}: record has index ${rec?.index}; records must be generations 0, 1, 2, ... in order`);
    if (!Array.isArray(rec.fitness) || rec.fitness.length !== n) throw new GenerationMismatchError(i, `generation ${i}: ${rec.fitness?.length} fitness values recorded, the population is ${n}`);
    const hash = this.genomeHash();
    if (rec.genomeHash !== hash) {
      throw new GenerationMismatchError(i, `generation ${i}: rebuilt genomes hash to ${hash} but the run recorded ${rec.genomeHash}; the run was made with different operators, config or seed`);
    }
    try {
      this.advance(rec);
    } catch (e) {
      throw new GenerationMismatchError(i, `generation ${i}: cannot breed from the recorded results: ${(e as Error).message}`);
    }
  }

  private advance(rec: GenerationRecord): void {
    const n = this.candidates.length;
    const results = Array.from({ length: n }, (_, i) => resultFromRecord(rec, i));
    const next = breed(this.config, this.seed, rec.index + 1, this.candidates.map((c) => c.genome), results);
    // From the fitness values, not rec.stats: those are the numbers breeding used.
    let best = -Infinity;
    for (const f of rec.fitness) if (f > best) best = f;
    if (best > this.bestSoFar) { this.bestSoFar = best; this.lastImprovement = rec.index; }
    this.lastBest = best;
    this.candidates = next;
    this.gen = rec.index + 1;
  }
}
