/**
 * Elitism (thesis 3.1.4): the best x candidates go unchanged into the first x slots of the next
 * generation. With deterministic physics their results are known, so they are not re-simulated.
 */

/** Indices of the best `count` candidates, best first; equal fitness: lower index first. */
export function eliteIndices(fitness: ArrayLike<number>, count: number): number[] {
  if (count <= 0) return [];
  const order = Array.from({ length: fitness.length }, (_, i) => i);
  order.sort((a, b) => fitness[b] - fitness[a] || a - b);
  return order.slice(0, count);
}
