/**
 * Mutation, decided gene by gene (thesis 3.1.2). The encodings know how a gene is laid out, so
 * whole- and partial-gene mutation delegate the actual re-drawing to them; the GA only picks
 * which gene (and which part).
 *
 * Arithmetic here is + and * in float64 followed by a store into a Float32Array: both are
 * exactly specified by IEEE 754, so a mutated genome is bit-identical in every engine.
 */
import type { Encoding } from '../encodings.ts';
import { PART_COUNT } from '../model.ts';
import type { Rng } from '../rng.ts';
import type { GaConfig } from './config.ts';

/** Adds sigma * N(0,1) to every value of one gene, clamped to the encoding's range [-1, 1]. */
export function gaussianGene(rng: Rng, genome: Float32Array, gene: number, geneSize: number, sigma: number): void {
  const from = gene * geneSize;
  for (let i = from; i < from + geneSize; i++) {
    const v = genome[i] + sigma * rng.gaussian();
    genome[i] = v < -1 ? -1 : v > 1 ? 1 : v;
  }
}

/**
 * Mutates `genome` in place: each gene mutates with probability `rate`. Returns how many genes
 * mutated (useful for tests and diagnostics).
 */
export function mutate(genome: Float32Array, m: GaConfig['mutation'], enc: Encoding, geneSize: number, rng: Rng): number {
  const genes = genome.length / geneSize;
  if (!Number.isInteger(genes)) throw new RangeError(`genome of ${genome.length} floats is not a whole number of ${geneSize}-float genes`);
  let count = 0;
  for (let g = 0; g < genes; g++) {
    if (!rng.chance(m.rate)) continue;
    count++;
    switch (m.kind) {
      case 'whole-gene': enc.randomGene(rng, genome, g); break;
      case 'partial-gene': enc.randomPart(rng, genome, g, rng.int(PART_COUNT)); break;
      case 'gaussian': gaussianGene(rng, genome, g, geneSize, m.sigma); break;
    }
  }
  return count;
}
