/**
 * What the coordinator believes of its workers. A result is a pure function of (genome, task,
 * engine build, app version), so one re-simulation that differs proves a worker wrong, whatever
 * its reason; and since every generation is a pure function of the ones before, a run that used
 * a wrong result can be redone exactly from the first generation that used one.
 *
 * - Refusals: a worker whose result differed, whose answer was malformed, that runs another
 *   version or build, or that refused a job with a code, is refused by name for the rest of the
 *   run (its answers are thrown away and its jobs re-queued); the run file lists every refusal.
 * - Uses: which generation first used each worker's results in this session. A worker refused
 *   after its results were used sends the run back to that generation (FarmRedo); the redone
 *   generations are listed in the run file.
 * - Trusted results by genome: results of trusted workers from generations already returned.
 *   A redone generation takes them instead of asking the farm again (the genomes before the
 *   first forged result are the same), so a redo costs only what the refused worker did.
 * - Checks: which results are re-simulated here. Every result that would be kept (a new elite,
 *   a new entry of the run's best list: `keptResults`), before its generation is returned, and a
 *   random share of the rest (verify.ts).
 */
import { BEST_KEEP, type RedoneGenerations, type RunFile } from '../core/runfile/types.ts';
import { getStrategy } from '../core/search/registry.ts';
import type { CandidateResult } from '../core/search/types.ts';
import type { EvalResult } from '../sim/evaluate.ts';
import type { Refusal } from './verify.ts';

/** One episode's result as a worker gave it: a whole candidate's, or one scenario's. */
export interface Unit {
  slot: number;
  worker: string;
  result: EvalResult;
  /** Re-simulated here and found identical. */
  checked: boolean;
}

/** A candidate's result and the episodes it was made of, kept for a redo. */
export interface TrustedResult {
  result: CandidateResult;
  units: Unit[];
}

/** The run was sent back: generations `from` through `through` used a refused worker's results. */
export class FarmRedo extends Error {
  override name = 'FarmRedo';
  constructor(readonly redo: RedoneGenerations) {
    super(
      `generations ${redo.from}-${redo.through} used results of the refused worker ${redo.worker}: they are simulated again`,
    );
  }
}

export class Trust {
  private readonly refused = new Map<string, Refusal>();
  private readonly firstUse = new Map<string, number>();
  private readonly byGenome = new Map<string, TrustedResult>();
  private readonly redos: RedoneGenerations[];
  /** Generations returned in this session with results of each worker (the young-run rule counts them). */
  private readonly served = new Map<string, number>();
  /** Results re-simulated here. */
  checks = 0;
  /** Simulated steps of those re-simulations (their cost, for the summary). */
  checkedSteps = 0;

  constructor(earlier: { refused?: readonly Refusal[]; redone?: readonly RedoneGenerations[] } = {}) {
    for (const r of earlier.refused ?? []) this.refused.set(r.worker, { ...r });
    this.redos = (earlier.redone ?? []).map((r) => ({ ...r }));
  }

  isRefused(worker: string): boolean {
    return this.refused.has(worker);
  }

  /** Records a refusal; false if the worker was refused already (the first reason stays). */
  refuse(r: Refusal): boolean {
    if (this.refused.has(r.worker)) return false;
    this.refused.set(r.worker, { ...r });
    for (const [hash, t] of this.byGenome) if (t.units.some((u) => u.worker === r.worker)) this.byGenome.delete(hash);
    return true;
  }

  /** Every refusal of the run (earlier sessions first), in order. */
  refusals(): Refusal[] {
    return [...this.refused.values()].map((r) => ({ ...r }));
  }

  get refusedCount(): number {
    return this.refused.size;
  }

  redone(): RedoneGenerations[] {
    return this.redos.map((r) => ({ ...r }));
  }

  /**
   * A generation's results were returned, made by `workers`; each candidate's result is kept by
   * genome for a redo. A refused worker's later uses are not counted (it has none).
   */
  returned(generation: number, byGenome: ReadonlyMap<string, TrustedResult>): void {
    const workers = new Set<string>();
    for (const t of byGenome.values()) for (const u of t.units) workers.add(u.worker);
    for (const w of workers) this.served.set(w, (this.served.get(w) ?? 0) + 1);
    for (const [hash, t] of byGenome) {
      for (const u of t.units) {
        const first = this.firstUse.get(u.worker);
        if (first === undefined || generation < first) this.firstUse.set(u.worker, generation);
      }
      this.byGenome.set(hash, t);
    }
  }

  /** How many generations returned in this session used results of `worker`. */
  generationsOf(worker: string): number {
    return this.served.get(worker) ?? 0;
  }

  /** The generation a refusal of `worker` sends the run back to (null: none of its results was used). */
  redoFrom(worker: string, current: number): RedoneGenerations | null {
    const from = this.firstUse.get(worker);
    if (from === undefined) return null;
    this.firstUse.delete(worker);
    // Generations from `from` on are made again: the uses counted there go too, and are counted again as they are redone.
    for (const [w, g] of this.firstUse) if (g >= from) this.firstUse.delete(w);
    const redo = { worker, from, through: Math.max(from, current) };
    this.redos.push(redo);
    return redo;
  }

  /** A trusted result of this genome from a generation already returned. */
  lookup(hash: string): TrustedResult | undefined {
    return this.byGenome.get(hash);
  }
}

/**
 * Which of a generation's simulated results would be kept (positions in the evaluator's call:
 * the non-elite genomes, island by island): a result that becomes one of the next generation's
 * elites (it ranks among its island's best `elitism` with the current elites, which are the
 * previous generation's best of that island, and which win ties, sitting first), or one that
 * enters the run's best list (it beats the list's last entry, or the list is not full), hence
 * also the final best. With islands, an island's best also migrate: as many as migrate are kept.
 */
export function keptResults(run: RunFile, generation: number, fitness: readonly number[]): number[] {
  const { config } = run;
  const islands = config.ga.islands.count;
  const perIsland = Math.max(
    getStrategy(config.ga.strategy).elites(config),
    islands > 1 ? config.ga.islands.migrants : 0,
  );
  const n = fitness.length;
  const per = n / islands;
  const out = new Set<number>();
  const prev = generation > 0 ? run.generations[generation - 1] : undefined;
  for (let k = 0; k < islands && perIsland > 0; k++) {
    // The island's current elites: the previous generation's best of the island (none in generation 0).
    const size = prev ? prev.fitness.length / islands : 0;
    const elites = prev
      ? prev.fitness
          .slice(k * size, (k + 1) * size)
          .sort((a, b) => b - a)
          .slice(0, Math.min(perIsland, size))
      : [];
    const own: number[] = [];
    for (let i = k * per; i < (k + 1) * per; i++) own.push(i);
    for (const i of entering(fitness, own, elites, perIsland)) out.add(i);
  }
  // The best list keeps its earlier entry on a tie, as the elites do.
  const all = fitness.map((_, i) => i);
  for (const i of entering(
    fitness,
    all,
    run.best.map((b) => b.fitness),
    BEST_KEEP,
  ))
    out.add(i);
  return [...out].sort((a, b) => a - b);
}

/** Which of `idx` rank among the best `k` of them together with `held` (which win ties; ties among idx go to the lower index). */
function entering(fitness: readonly number[], idx: number[], held: readonly number[], k: number): number[] {
  const order = [...idx].sort((a, b) => fitness[b] - fitness[a] || a - b);
  return order.filter((i, rank) => held.filter((f) => f >= fitness[i]).length + rank < k);
}
