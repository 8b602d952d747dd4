/**
 * The run's best genomes, kept verbatim. Distinct genomes only: an elite is the same genome in
 * every generation it survives, and listing one champion three times would waste the slots.
 * Ties keep the earlier entry (lower generation, then lower candidate), so the list is the same
 * however the run was split into sessions.
 */
import { hashFloats } from '../util/hash.ts';
import type { GenerationRecord } from '../search/types.ts';
import { decodeGenome, encodeGenome } from './codec.ts';
import { BEST_KEEP, type BestGenome } from './types.ts';

interface Entry {
  generation: number;
  candidate: number;
  fitness: number;
  /** Already encoded (entries carried over) or still to encode (new ones). */
  text: string | null;
  genome: Float32Array | null;
}

function before(a: Entry, b: Entry): number {
  return b.fitness - a.fitness || a.generation - b.generation || a.candidate - b.candidate;
}

/** `best` merged with the candidates of one generation; returns a new array, best first. */
export function mergeBest(
  best: readonly BestGenome[],
  record: GenerationRecord,
  genomes: readonly Float32Array[],
  keep = BEST_KEEP,
): BestGenome[] {
  const list: Entry[] = best.map((b) => ({ ...b, text: b.genome, genome: null }));
  const seen = new Set(best.map((b) => hashFloats(decodeGenome(b.genome))));
  const floor = list.length >= keep ? Math.min(...list.map((e) => e.fitness)) : -Infinity;
  // Only candidates that could enter the list are hashed and encoded (a genome is ~120 KB).
  const order = record.fitness.map((_, i) => i).filter((i) => record.fitness[i] > floor);
  order.sort((a, b) => record.fitness[b] - record.fitness[a] || a - b);
  let added = 0;
  for (const i of order) {
    if (added >= keep) break;
    const hash = hashFloats(genomes[i]);
    if (seen.has(hash)) continue;
    seen.add(hash);
    list.push({ generation: record.index, candidate: i, fitness: record.fitness[i], text: null, genome: genomes[i] });
    added++;
  }
  list.sort(before);
  return list.slice(0, keep).map((e) => ({
    generation: e.generation,
    candidate: e.candidate,
    fitness: e.fitness,
    genome: e.text ?? encodeGenome(e.genome!),
  }));
}
