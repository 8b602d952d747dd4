/**
 * CMA-ES as a search strategy (the `cma-es` entry of STRATEGIES), with the GA's contract:
 * deterministic from config + seed, and rebuilt from a run file's fitness values alone.
 *
 * - λ = ga.population, μ = ⌊λ/2⌋; no elites (every candidate is a new sample).
 * - Generation 0 is centred on genome 0 (for the motor encodings: the standing pose, zero torque
 *   for the torque encodings) with step size ga.cmaes.sigma.
 * - Generation g's samples come from the stream `cma-es:g`.
 * - Genes must lie in [-1, 1]: each sample is clamped into the box (and rounded to float32, as
 *   every genome is), and CMA-ES adapts on the clamped points it actually evaluated; their steps
 *   are length-capped (see CmaEs.tell), so clamping shortens steps but cannot inflate σ. Clamping
 *   rather than mirroring: for motor targets and torques the bounds are meaningful values (a
 *   joint limit, the full strength), and a clamped gene stays there, where a mirrored one would
 *   bounce back inside.
 * - The mean stays in the box (a weighted mean of points in the box), up to rounding, which a
 *   final clamp removes.
 */
import { genomeLength } from '../../control/encodings.ts';
import type { RunConfig } from '../settings.ts';
import type { Candidate, GenerationRecord } from '../types.ts';
import { Rng } from '../../util/rng.ts';
import { PopulationSearch } from '../search.ts';
import { CmaEs, type CovarianceKind } from './cma-es.ts';
import { initGenome } from '../ga/breed.ts';

/**
 * Up to this many genes, covariance 'auto' means a full matrix. Its Jacobi decomposition costs
 * O(n³) about every generation (~0.1 s at n = 100 in Node here), and rebuilding generation g
 * from a run file repeats it g times; above it the diagonal form costs O(n) per sample.
 */
export const FULL_COVARIANCE_MAX_DIM = 100;

export function covarianceKind(config: RunConfig): CovarianceKind {
  const c = config.ga.cmaes.covariance;
  if (c !== 'auto') return c;
  return genomeLength(config.task) <= FULL_COVARIANCE_MAX_DIM ? 'full' : 'diagonal';
}

/** Candidate indices best first: higher fitness first, ties to the lower index. */
function rankByFitness(fitness: readonly number[]): number[] {
  return fitness.map((_, i) => i).sort((a, b) => fitness[b] - fitness[a] || a - b);
}

export class CmaEsStrategy extends PopulationSearch {
  private readonly es: CmaEs;

  constructor(config: RunConfig, seed: number) {
    super(config, seed);
    const dim = genomeLength(this.config.task);
    // ga.init: the search starts at that genome with step size `spread` (as the GA draws its first
    // population around it); otherwise at the all-zero genome with cmaes.sigma.
    const init = this.config.ga.init;
    const mean = init ? Float64Array.from(initGenome(this.config, init)) : new Float64Array(dim);
    const sigma = init ? init.spread : this.config.ga.cmaes.sigma;
    this.es = new CmaEs({
      dim,
      lambda: this.config.ga.population,
      sigma,
      mean,
      covariance: covarianceKind(this.config),
    });
    this.candidates = this.sample();
  }

  advance(rec: GenerationRecord): void {
    if (rec.fitness.length !== this.candidates.length)
      throw new RangeError(
        `generation ${rec.index}: ${rec.fitness.length} fitness values for ${this.candidates.length} candidates`,
      );
    this.es.tell(
      this.candidates.map((c) => c.genome),
      rankByFitness(rec.fitness),
    );
    const m = this.es.mean;
    for (let i = 0; i < m.length; i++) m[i] = Math.min(1, Math.max(-1, m[i]));
    this.stop.record(rec.index, rec.fitness);
    this.gen = rec.index + 1;
    this.candidates = this.sample();
  }

  private sample(): Candidate[] {
    return this.es.ask(Rng.from(this.seed, `cma-es:${this.gen}`)).map((x) => {
      const genome = new Float32Array(x.length);
      for (let i = 0; i < x.length; i++) genome[i] = Math.min(1, Math.max(-1, x[i]));
      return { genome, elite: false, known: null };
    });
  }
}
