/**
 * Parent selection. Each kind is built once per generation from the fitness values (a
 * `Selector`) and then drawn from repeatedly, so the O(n log n) preparation is not repeated
 * per draw. Every draw consumes randomness only from the rng it is given.
 */
import type { Rng } from '../../util/rng.ts';

/** Draws the index of one parent. */
export type Selector = (rng: Rng) => number;

/**
 * Refuses fitness values no selection scheme can use meaningfully. The strategy already turns
 * non-finite results into 0 with a flag, so reaching this is a bug upstream: fail loudly rather
 * than let a NaN silently skew the wheel.
 */
export function checkSelectable(fitness: ArrayLike<number>): void {
  if (fitness.length < 1) throw new RangeError('selection needs at least one candidate');
  for (let i = 0; i < fitness.length; i++) {
    const f = fitness[i];
    if (typeof f !== 'number' || !Number.isFinite(f))
      throw new RangeError(`fitness[${i}] is ${String(f)}; selection needs finite fitness values >= 0`);
    if (f < 0) throw new RangeError(`fitness[${i}] is ${f} (negative); selection needs finite fitness values >= 0`);
  }
}

/**
 * The thesis's roulette wheel (3.1.5): cumulative selection probabilities, so candidate i owns
 * the interval [cum[i-1], cum[i]). The last bound is forced to exactly 1 so rounding in the sum
 * can never leave a draw outside every interval.
 */
export function cumulativeProbabilities(weights: ArrayLike<number>): Float64Array {
  const n = weights.length;
  const cum = new Float64Array(n);
  let total = 0;
  for (let i = 0; i < n; i++) total += weights[i];
  let run = 0;
  for (let i = 0; i < n; i++) {
    run += weights[i];
    cum[i] = run / total;
  }
  // Trailing zero-weight candidates must keep zero width, so only the last non-empty interval is closed at 1.
  let last = n - 1;
  while (last > 0 && weights[last] === 0) last--;
  for (let i = last; i < n; i++) cum[i] = 1;
  return cum;
}

/** Smallest i with r < cum[i] (binary search); r in [0, 1). Zero-width intervals are never returned. */
export function searchWheel(cum: Float64Array, r: number): number {
  let lo = 0,
    hi = cum.length - 1;
  while (lo < hi) {
    const mid = (lo + hi) >>> 1;
    if (r < cum[mid]) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

/** Probability proportional to fitness; all-zero fitness means a uniform choice. */
export function rouletteSelector(fitness: ArrayLike<number>): Selector {
  checkSelectable(fitness);
  const n = fitness.length;
  let total = 0;
  for (let i = 0; i < n; i++) total += fitness[i];
  if (total === 0) return (rng) => rng.int(n);
  const cum = cumulativeProbabilities(fitness);
  return (rng) => searchWheel(cum, rng.float());
}

/**
 * Best of k uniform picks (with replacement). Ties go to the lower index so the outcome does
 * not depend on draw order subtleties.
 */
export function tournamentSelector(fitness: ArrayLike<number>, k: number): Selector {
  checkSelectable(fitness);
  const n = fitness.length;
  if (!Number.isInteger(k) || k < 1) throw new RangeError(`tournament size must be an integer >= 1, got ${k}`);
  return (rng) => {
    let best = rng.int(n);
    for (let j = 1; j < k; j++) {
      const c = rng.int(n);
      if (fitness[c] > fitness[best] || (fitness[c] === fitness[best] && c < best)) best = c;
    }
    return best;
  };
}

/**
 * Linear ranking: the worst candidate has weight 1, the best n; equal fitness values share
 * their average rank, so all-equal fitness (including all-zero) is a uniform choice and the
 * pressure is independent of the fitness scale.
 */
export function rankWeights(fitness: ArrayLike<number>): Float64Array {
  const n = fitness.length;
  const order = Array.from({ length: n }, (_, i) => i).sort((a, b) => fitness[a] - fitness[b] || a - b);
  const w = new Float64Array(n);
  for (let i = 0; i < n;) {
    let j = i;
    while (j + 1 < n && fitness[order[j + 1]] === fitness[order[i]]) j++;
    // Ranks i+1 .. j+1 share their mean.
    const avg = (i + j + 2) / 2;
    for (let t = i; t <= j; t++) w[order[t]] = avg;
    i = j + 1;
  }
  return w;
}

export function rankSelector(fitness: ArrayLike<number>): Selector {
  checkSelectable(fitness);
  const cum = cumulativeProbabilities(rankWeights(fitness));
  return (rng) => searchWheel(cum, rng.float());
}

/** A selection scheme: built once per generation from the fitness values, then drawn from. */
export interface SelectionOperator {
  /** One line for help texts (CLI --help, the page's hover help). */
  readonly description: string;
  make(fitness: ArrayLike<number>, sel: SelectionSettings): Selector;
}

/** Every selection scheme by its config name (`ga.selection.kind`): the schema, CLI and page list these. */
export const SELECTIONS = {
  roulette: { description: 'chance proportional to fitness (thesis 3.1.5)', make: (f) => rouletteSelector(f) },
  tournament: {
    description: 'the fittest of tournamentSize uniform picks',
    make: (f, sel) => tournamentSelector(f, sel.tournamentSize),
  },
  rank: { description: 'chance proportional to rank (scale-free)', make: (f) => rankSelector(f) },
} as const satisfies Record<string, SelectionOperator>;
export type SelectionKind = keyof typeof SELECTIONS;

/** The GA's selection settings (config.ts GaConfig.selection). */
export interface SelectionSettings {
  /** A name in SELECTIONS, which describes each. */
  kind: SelectionKind;
  /** Picks per tournament (only used by 'tournament'; 1 <= k <= population). */
  tournamentSize: number;
}

export function makeSelector(sel: SelectionSettings, fitness: ArrayLike<number>): Selector {
  return SELECTIONS[sel.kind].make(fitness, sel);
}
