/**
 * The GA as an ask/tell strategy (made by the `ga` entry of the strategy registry, ga/entry.ts):
 * ask() hands out a generation's candidates, tell() takes their results (candidate order) and
 * breeds the next generation.
 */
import { PopulationSearch, replayRecords } from '../search.ts';
import { breed, initialPopulation } from './breed.ts';
import type { RunConfig } from '../settings.ts';
import { resultFromRecord } from '../record.ts';
import type { GenerationRecord } from '../types.ts';

export class Strategy extends PopulationSearch {
  constructor(config: RunConfig, seed: number) {
    super(config, seed);
    this.candidates = initialPopulation(this.config, seed);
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
    const next = breed(
      this.config,
      this.seed,
      rec.index + 1,
      this.candidates.map((c) => c.genome),
      results,
    );
    this.stop.record(rec.index, rec.fitness);
    this.candidates = next;
    this.gen = rec.index + 1;
  }
}
