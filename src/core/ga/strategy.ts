/**
 * The GA as an ask/tell strategy (the `ga` entry of the strategy registry, strategies.ts):
 * ask() hands out a generation's candidates, tell() takes their results (candidate order) and
 * breeds the next generation.
 */
import { replayRecords, StopTracker, type SearchStrategy } from '../search.ts';
import { breed, hashGenomes, initialPopulation } from './breed.ts';
import { parseRunConfig, type RunConfig } from './config.ts';
import { makeRecord, resultFromRecord } from './record.ts';
import type { Candidate, CandidateResult, GenerationRecord, StopReason } from './types.ts';

export class Strategy implements SearchStrategy {
  readonly config: RunConfig;
  readonly seed: number;
  private gen = 0;
  private candidates: Candidate[];
  private readonly stop: StopTracker;

  constructor(config: RunConfig, seed: number) {
    if (!Number.isSafeInteger(seed) || seed < 0) throw new RangeError(`seed must be an integer >= 0, got ${seed}`);
    this.config = parseRunConfig(config);
    this.seed = seed;
    this.candidates = initialPopulation(this.config, seed);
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
      throw new RangeError(`generation ${this.gen}: expected ${n} results (one per candidate), got ${Array.isArray(results) ? results.length : typeof results}`);
    }
    const record = makeRecord(this.gen, this.config.task, this.candidates, results, this.genomeHash());
    this.advance(record);
    return record;
  }

  stopReason(): StopReason | null {
    return this.stop.reason();
  }

  /** Rebuilds the strategy after `records` by re-running the operators on the recorded fitness values (no physics). */
  static resume(config: RunConfig, seed: number, records: readonly GenerationRecord[]): Strategy {
    return replayRecords(new Strategy(config, seed), records);
  }

  /**
   * Elites' known results come from the record (not from the raw results), so a strategy
   * resumed from a run file holds exactly the state of one that never stopped.
   */
  advance(rec: GenerationRecord): void {
    const n = this.candidates.length;
    const results = Array.from({ length: n }, (_, i) => resultFromRecord(rec, i));
    const next = breed(this.config, this.seed, rec.index + 1, this.candidates.map((c) => c.genome), results);
    this.stop.record(rec.index, rec.fitness);
    this.candidates = next;
    this.gen = rec.index + 1;
  }
}
