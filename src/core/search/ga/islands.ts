/**
 * The island model: K sub-populations evolve side by side, each with its own seed stream, and
 * every `migrateEvery` generations each island sends copies of its `migrants` best candidates
 * to the next island of a ring (island k -> k + 1, the last to 0), where they replace the worst
 * before breeding. Diversity is kept by isolation; good motions still spread.
 *
 * One IslandStrategy is an ask/tell strategy like the plain GA: ask() hands out every island's
 * candidates back to back (island k holds slots k·P .. k·P + P - 1, P = population / K), tell()
 * takes their results and records ONE generation for all islands. Migrants are chosen from the
 * recorded generation by fitness (ties to the lower index), never by who finished first, so the
 * run is the same whatever evaluates it, in one process or on a farm of any size, and a run
 * file rebuilds it without Redis or physics.
 */
import { Rng } from '../../util/rng.ts';
import { PopulationSearch } from '../search.ts';
import { breed, initialPopulation } from './breed.ts';
import { defaultIslandConfig, type RunConfig } from '../settings.ts';
import { eliteIndices } from './elitism.ts';
import { resultFromRecord } from '../record.ts';
import type { Candidate, GenerationRecord } from '../types.ts';

/** Candidates per island. */
export function islandPopulation(config: RunConfig): number {
  return config.ga.population / config.ga.islands.count;
}

/** Island k's seed: island 0 keeps the run's seed, the others draw theirs from a named stream. */
export function islandSeed(seed: number, k: number): number {
  return k === 0 ? seed : Rng.from(seed, `island:${k}`).u32();
}

/** Whether migration happens between generation g and g + 1. */
export function migratesAfter(config: RunConfig, g: number): boolean {
  const { count, migrateEvery } = config.ga.islands;
  return count > 1 && (g + 1) % migrateEvery === 0;
}

interface Island {
  config: RunConfig;
  seed: number;
  candidates: Candidate[];
}

/** ask() gives every island's candidates, island after island (the same array until tell()). */
export class IslandStrategy extends PopulationSearch {
  private readonly islands: Island[];

  constructor(config: RunConfig, seed: number) {
    super(config, seed);
    const K = this.config.ga.islands.count;
    const P = islandPopulation(this.config);
    // Each island is a plain GA of P candidates (its elitism, selection and operators as configured).
    const islandConfig: RunConfig = {
      task: this.config.task,
      ga: { ...this.config.ga, population: P, islands: defaultIslandConfig() },
    };
    this.islands = Array.from({ length: K }, (_, k) => {
      const s = islandSeed(seed, k);
      return { config: islandConfig, seed: s, candidates: initialPopulation(islandConfig, s) };
    });
    this.candidates = this.islands.flatMap((i) => i.candidates);
  }

  /** Moves to the next generation from the current one's record: migration, then breeding per island. */
  advance(rec: GenerationRecord): void {
    const P = islandPopulation(this.config);
    const K = this.islands.length;
    const pop = this.islands.map((island, k) => ({
      genomes: island.candidates.map((c) => c.genome),
      results: Array.from({ length: P }, (_, i) => resultFromRecord(rec, k * P + i)),
      // Per slot, the candidate of the whole generation it holds (a migrant: the sender's).
      origin: Array.from({ length: P }, (_, i) => k * P + i),
    }));
    if (migratesAfter(this.config, rec.index)) {
      const n = this.config.ga.islands.migrants;
      // All migrants are picked before any island changes: the ring's order never matters.
      const sent = pop.map((p) =>
        eliteIndices(
          p.results.map((r) => r.fitness),
          n,
        ).map((i) => ({ genome: p.genomes[i], result: p.results[i], origin: p.origin[i] })),
      );
      pop.forEach((p, k) => {
        const incoming = sent[(k - 1 + K) % K];
        worstIndices(
          p.results.map((r) => r.fitness),
          n,
        ).forEach((slot, m) => {
          p.genomes[slot] = incoming[m].genome;
          p.results[slot] = incoming[m].result;
          p.origin[slot] = incoming[m].origin;
        });
      });
    }
    const next = this.islands.map((island, k) =>
      breed(island.config, island.seed, rec.index + 1, pop[k].genomes, pop[k].results).map((c) => ({
        ...c,
        // breed() names slots of the island's pool; the record names candidates of the whole generation.
        parents: c.parents?.map((i) => pop[k].origin[i]),
      })),
    );
    this.stop.record(rec.index, rec.fitness);
    this.islands.forEach((island, k) => {
      island.candidates = next[k];
    });
    this.candidates = next.flat();
    this.gen = rec.index + 1;
  }
}

/** Indices of the `count` worst candidates, worst first; equal fitness: higher index first. */
export function worstIndices(fitness: ArrayLike<number>, count: number): number[] {
  const order = Array.from({ length: fitness.length }, (_, i) => i);
  order.sort((a, b) => fitness[a] - fitness[b] || b - a);
  return order.slice(0, count);
}
