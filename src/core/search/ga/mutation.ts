/**
 * Mutation, decided gene by gene (thesis 3.1.2). The encodings know how a gene is laid out, so
 * whole- and partial-gene mutation delegate the actual re-drawing to them; the GA only picks
 * which gene (and which part).
 *
 * Arithmetic here is + and * in float64 followed by a store into a Float32Array: both are
 * exactly specified by IEEE 754, so a mutated genome is bit-identical in every engine.
 */
import type { Encoding } from '../../control/encodings.ts';
import { PART_COUNT } from '../../body/model.ts';
import type { Rng } from '../../util/rng.ts';

/** Adds sigma * N(0,1) to every value of one gene, clamped to the encoding's range [-1, 1]. */
export function gaussianGene(rng: Rng, genome: Float32Array, gene: number, geneSize: number, sigma: number): void {
  const from = gene * geneSize;
  for (let i = from; i < from + geneSize; i++) {
    const v = genome[i] + sigma * rng.gaussian();
    genome[i] = v < -1 ? -1 : v > 1 ? 1 : v;
  }
}

/** A mutation kind: how one chosen gene is changed. */
export interface MutationOperator {
  /** One line for help texts (CLI --help, the page's hover help). */
  readonly description: string;
  mutateGene(rng: Rng, genome: Float32Array, gene: number, enc: Encoding, geneSize: number, m: MutationSettings): void;
}

/** Every mutation kind by its config name (`ga.mutation.kind`): the schema, CLI and page list these. */
export const MUTATIONS = {
  'whole-gene': {
    description: 're-draw the whole gene',
    mutateGene: (rng, genome, g, enc) => enc.randomGene(rng, genome, g),
  },
  'partial-gene': {
    description: "re-draw one random body part's block of the gene (thesis 3.1.2)",
    mutateGene: (rng, genome, g, enc) => enc.randomPart(rng, genome, g, rng.int(PART_COUNT)),
  },
  gaussian: {
    description: 'add sigma * N(0,1) to every value of the gene, clamped to [-1, 1]',
    mutateGene: (rng, genome, g, _enc, geneSize, m) => gaussianGene(rng, genome, g, geneSize, m.sigma),
  },
} as const satisfies Record<string, MutationOperator>;
export type MutationKind = keyof typeof MUTATIONS;

/** The GA's mutation settings (config.ts GaConfig.mutation). */
export interface MutationSettings {
  /** A name in MUTATIONS, which describes each. */
  kind: MutationKind;
  /** Probability per gene that it mutates. */
  rate: number;
  /** Standard deviation of the gaussian perturbation (values are in [-1, 1]); only used by 'gaussian'. */
  sigma: number;
}

/**
 * Mutates `genome` in place: each gene mutates with probability `rate`. Returns how many genes
 * mutated (useful for tests and diagnostics).
 */
export function mutate(genome: Float32Array, m: MutationSettings, enc: Encoding, geneSize: number, rng: Rng): number {
  const genes = genome.length / geneSize;
  if (!Number.isInteger(genes))
    throw new RangeError(`genome of ${genome.length} floats is not a whole number of ${geneSize}-float genes`);
  const op = MUTATIONS[m.kind];
  let count = 0;
  for (let g = 0; g < genes; g++) {
    if (!rng.chance(m.rate)) continue;
    count++;
    op.mutateGene(rng, genome, g, enc, geneSize, m);
  }
  return count;
}
