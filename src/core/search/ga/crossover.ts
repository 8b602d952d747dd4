/**
 * Crossover at gene granularity: a cut always falls between two genes, so every gene of a
 * child is a verbatim copy of the same gene of one parent (a gene is one step's actions for
 * all 17 parts, thesis 3.1.1). Each kind produces a "swap mask" over genes; one copy routine
 * applies any mask, which keeps the kinds comparable and easy to test.
 */
import type { Rng } from '../../util/rng.ts';

/**
 * `k` distinct cut positions out of 1..n-1, ascending (Knuth's selection sampling: one integer
 * draw per position, exact in every engine). A cut at c separates genes c-1 and c.
 */
export function chooseCuts(n: number, k: number, rng: Rng): number[] {
  const positions = n - 1;
  if (k < 0 || k > positions) throw new RangeError(`cannot choose ${k} cuts among ${positions} positions`);
  const cuts: number[] = [];
  for (let c = 1; c <= positions && cuts.length < k; c++) {
    const left = positions - c + 1;
    if (rng.int(left) < k - cuts.length) cuts.push(c);
  }
  return cuts;
}

/** A crossover kind: the gene swap mask it draws for a genome of n genes. */
export interface CrossoverOperator {
  /** One line for help texts (CLI --help, the page's hover help). */
  readonly description: string;
  /** mask[g] = 1: child 1 takes gene g from parent b (and child 2 from a); 0: the other way round. */
  mask(n: number, rng: Rng): Uint8Array;
}

/** A mask that switches parent at every cut. */
function maskFromCuts(n: number, cuts: readonly number[]): Uint8Array {
  const mask = new Uint8Array(n);
  let side = 0,
    next = 0;
  for (let g = 0; g < n; g++) {
    if (next < cuts.length && cuts[next] === g) {
      side ^= 1;
      next++;
    }
    mask[g] = side;
  }
  return mask;
}

/** Cut positions of the cut-based kinds; [] when the genome has a single gene. */
const CUTS = {
  'one-point': (n: number, rng: Rng) => chooseCuts(n, 1, rng),
  'two-point': (n: number, rng: Rng) => chooseCuts(n, Math.min(2, n - 1), rng),
  variable: (n: number, rng: Rng) => chooseCuts(n, 1 + rng.int(n - 1), rng),
};
export function cutPoints(kind: keyof typeof CUTS, n: number, rng: Rng): number[] {
  return n < 2 ? [] : CUTS[kind](n, rng);
}
const byCuts = (kind: keyof typeof CUTS) => (n: number, rng: Rng) => maskFromCuts(n, cutPoints(kind, n, rng));

/** Every crossover kind by its config name (`ga.crossover.kind`): the schema, CLI and page list these. */
export const CROSSOVERS = {
  variable: {
    description: 'a random number of cuts, 1 to genes-1, at random places between genes (thesis 3.1.3)',
    mask: byCuts('variable'),
  },
  'one-point': { description: 'one cut at a random place between genes', mask: byCuts('one-point') },
  'two-point': { description: 'two cuts at random places between genes', mask: byCuts('two-point') },
  uniform: {
    description: 'every gene from either parent, by a fair coin',
    mask: (n, rng) => {
      const mask = new Uint8Array(n);
      for (let g = 0; g < n; g++) mask[g] = rng.u32() >>> 31;
      return mask;
    },
  },
} as const satisfies Record<string, CrossoverOperator>;
export type CrossoverKind = keyof typeof CROSSOVERS;

/** The GA's crossover settings (config.ts GaConfig.crossover). */
export interface CrossoverSettings {
  /** A name in CROSSOVERS, which describes each; cuts fall between genes. */
  kind: CrossoverKind;
  /** Probability that a pair of parents is crossed over; otherwise the children are copies. */
  rate: number;
}

export function swapMask(kind: CrossoverKind, n: number, rng: Rng): Uint8Array {
  return CROSSOVERS[kind].mask(n, rng);
}

/** Two children from two parents and a gene mask; parents are not modified. */
export function applyMask(
  a: Float32Array,
  b: Float32Array,
  mask: Uint8Array,
  geneSize: number,
): [Float32Array, Float32Array] {
  if (a.length !== b.length) throw new RangeError(`parents differ in length (${a.length} vs ${b.length})`);
  if (mask.length * geneSize !== a.length)
    throw new RangeError(`mask of ${mask.length} genes x ${geneSize} floats does not fit a genome of ${a.length}`);
  const c1 = a.slice(),
    c2 = b.slice();
  // Copy runs of swapped genes in one go.
  for (let g = 0; g < mask.length;) {
    if (!mask[g]) {
      g++;
      continue;
    }
    let e = g;
    while (e < mask.length && mask[e]) e++;
    const s = g * geneSize,
      t = e * geneSize;
    c1.set(b.subarray(s, t), s);
    c2.set(a.subarray(s, t), s);
    g = e;
  }
  return [c1, c2];
}

/**
 * With probability `rate` the parents are crossed with a fresh mask; otherwise the children
 * are plain copies. The rate draw always happens, so the stream's consumption depends only on
 * the outcomes, never on the genome contents.
 */
export function crossover(
  a: Float32Array,
  b: Float32Array,
  cx: CrossoverSettings,
  geneSize: number,
  rng: Rng,
): [Float32Array, Float32Array] {
  const n = a.length / geneSize;
  if (!rng.chance(cx.rate)) return [a.slice(), b.slice()];
  return applyMask(a, b, swapMask(cx.kind, n, rng), geneSize);
}
