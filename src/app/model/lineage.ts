/**
 * Which candidate of one generation continues a candidate of an earlier one, so a selection in the
 * live view follows it from generation to generation: an elite is the same genome carried over
 * (its slot in the next generation is where elitism put it); a child continues its first parent's
 * line, when the run records parents (GenerationRecord.parents, run file v6). Without parents only
 * elites are followed. Generations the view skipped are chained through.
 */

/** How many generations back a line is followed (the view never lags the search by more in practice). */
const KEEP = 64;

export class Lineage {
  /** Per generation: for each candidate, the candidate of the generation before that it continues (-1: none). */
  private readonly from = new Map<number, Int32Array>();

  clear(): void {
    this.from.clear();
  }

  /**
   * Records generation `generation`'s links to the one before: `elites[i]` is the earlier
   * candidate that slot i (< elites.length) copies; `parents[i]`, when given, every slot's parents
   * (first one followed). `population`: the generation's size.
   */
  record(
    generation: number,
    population: number,
    elites: readonly number[],
    parents?: readonly (readonly number[])[],
  ): void {
    const links = new Int32Array(population).fill(-1);
    for (let i = 0; i < population; i++) {
      const p = parents?.[i]?.[0];
      links[i] = i < elites.length ? elites[i] : p !== undefined && Number.isInteger(p) && p >= 0 ? p : -1;
    }
    this.from.set(generation, links);
    this.from.delete(generation - KEEP);
  }

  /** The candidate of generation `to` that continues `candidate` of generation `from` (-1: its line ended, or is not known). */
  follow(from: number, candidate: number, to: number): number {
    if (to === from) return candidate;
    if (to < from || candidate < 0) return -1;
    let line = candidate;
    for (let g = from + 1; g <= to; g++) {
      const links = this.from.get(g);
      if (!links) return -1;
      const next = links.indexOf(line);
      if (next < 0) return -1;
      line = next;
    }
    return line;
  }
}
