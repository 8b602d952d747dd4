/**
 * The live view's "new best" moment: whether the generation just completed beats the run's
 * record (every earlier generation's best, including those of a resumed run's earlier sessions).
 * The first generation sets a record but beats none, so it gives no cue.
 */
export interface NewBest {
  generation: number;
  best: number;
  /** The record it beat. */
  previous: number;
}

export function newBestOf(generations: readonly { stats: { best: number } }[]): NewBest | null {
  const last = generations.length - 1;
  if (last < 1) return null;
  let previous = -Infinity;
  for (let g = 0; g < last; g++) previous = Math.max(previous, generations[g].stats.best);
  const best = generations[last].stats.best;
  return best > previous ? { generation: last, best, previous } : null;
}
