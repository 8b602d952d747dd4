/** Per-generation summary statistics (only + - * / and sqrt: identical in every engine). */
import type { TermValues } from '../fitness/terms.ts';
import type { GenerationStats } from './types.ts';

export function generationStats(fitness: readonly number[], termsOf: (i: number) => TermValues): GenerationStats {
  const n = fitness.length;
  if (n === 0) throw new RangeError('generationStats needs at least one fitness value');
  let best = fitness[0],
    min = fitness[0],
    bestIndex = 0,
    sum = 0;
  for (let i = 0; i < n; i++) {
    const f = fitness[i];
    sum += f;
    if (f > best) {
      best = f;
      bestIndex = i;
    }
    if (f < min) min = f;
  }
  const mean = sum / n;
  let sq = 0;
  for (const f of fitness) sq += (f - mean) * (f - mean);
  const sorted = fitness.slice().sort((a, b) => a - b);
  const mid = n >> 1;
  const median = n % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
  return { best, mean, median, min, std: Math.sqrt(sq / n), bestIndex, bestTerms: { ...termsOf(bestIndex) } };
}
