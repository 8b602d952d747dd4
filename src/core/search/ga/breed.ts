/**
 * Making generations: the initial random population, and generation g+1 from generation g's
 * genomes and recorded results. Only this file composes the operators, so the strategy and a
 * rebuild from a run file cannot drift apart.
 *
 * Randomness comes from streams named per generation ("selection:5", "crossover:5",
 * "mutation:5" for building generation 5), so what generation g draws never depends on how
 * much earlier generations consumed.
 */
import { geneCount, geneSize, getEncoding, randomGenome } from '../../control/encodings.ts';
import { Hasher } from '../../util/hash.ts';
import { decodeGenome } from '../../runfile/codec.ts';
import { Rng } from '../../util/rng.ts';
import type { RunConfig } from '../settings.ts';
import { crossover } from './crossover.ts';
import { eliteIndices } from './elitism.ts';
import { mutate } from './mutation.ts';
import { makeSelector } from './selection.ts';
import type { Candidate, CandidateResult } from '../types.ts';

export function initialPopulation(config: RunConfig, seed: number): Candidate[] {
  const rng = Rng.from(seed, 'init');
  const out: Candidate[] = [];
  const init = config.ga.init;
  if (init) return seededPopulation(config, init, rng);
  for (let i = 0; i < config.ga.population; i++)
    out.push({ genome: randomGenome(config.task, rng), elite: false, known: null });
  return out;
}

/** ga.init's genome, decoded and checked against the task (its length, values in [-1, 1]); shared with CMA-ES's mean. */
export function initGenome(config: RunConfig, init: { genome: string }): Float32Array {
  const base = decodeGenome(init.genome, 'ga.init.genome');
  const need = geneCount(config.task) * geneSize(getEncoding(config.task.encoding.name));
  if (base.length !== need)
    throw new RangeError(
      `ga.init.genome has ${base.length} floats; encoding "${config.task.encoding.name}" with this task needs ${need}`,
    );
  if (!base.every((x) => x >= -1 && x <= 1))
    throw new RangeError('ga.init.genome: every value must be a number in [-1, 1]');
  return base;
}

/** ga.init: the genome itself, then copies with gaussian noise of `spread` per gene, clamped to [-1, 1]. */
function seededPopulation(config: RunConfig, init: { genome: string; spread: number }, rng: Rng): Candidate[] {
  const base = initGenome(config, init);
  const out: Candidate[] = [{ genome: Float32Array.from(base), elite: false, known: null }];
  for (let i = 1; i < config.ga.population; i++) {
    const g = new Float32Array(base.length);
    for (let k = 0; k < g.length; k++) {
      const x = base[k] + init.spread * rng.gaussian();
      g[k] = x < -1 ? -1 : x > 1 ? 1 : x;
    }
    out.push({ genome: g, elite: false, known: null });
  }
  return out;
}

/**
 * Generation `next` from the previous generation's genomes and results (candidate order).
 * Elites (best first, ties to the lower index) fill the first slots with their known result;
 * the rest are bred in pairs: select two parents, cross them (with the crossover rate), mutate
 * each child; an odd last slot drops the second child. Each candidate says where it came from
 * (`parents`: an elite its source, a child its two parents, the one it starts as first); that
 * bookkeeping draws nothing, so the genomes are what they were before it was kept.
 */
export function breed(
  config: RunConfig,
  seed: number,
  next: number,
  prev: readonly Float32Array[],
  results: readonly CandidateResult[],
): Candidate[] {
  const { ga, task } = config;
  if (prev.length !== ga.population || results.length !== ga.population) {
    throw new RangeError(
      `breeding generation ${next}: expected ${ga.population} genomes and results, got ${prev.length} and ${results.length}`,
    );
  }
  const enc = getEncoding(task.encoding.name);
  const gs = geneSize(enc);
  const expected = geneCount(task) * gs;
  for (let i = 0; i < prev.length; i++) {
    if (prev[i].length !== expected)
      throw new RangeError(
        `breeding generation ${next}: genome ${i} has ${prev[i].length} floats, the task needs ${expected}`,
      );
  }
  const fitness = results.map((r) => r.fitness);
  const out: Candidate[] = [];
  for (const i of eliteIndices(fitness, ga.elitism))
    out.push({ genome: prev[i].slice(), elite: true, known: results[i], parents: [i] });

  const select = makeSelector(ga.selection, fitness);
  const sRng = Rng.from(seed, `selection:${next}`);
  const xRng = Rng.from(seed, `crossover:${next}`);
  const mRng = Rng.from(seed, `mutation:${next}`);
  while (out.length < ga.population) {
    const a = select(sRng),
      b = select(sRng);
    const [c1, c2] = crossover(prev[a], prev[b], ga.crossover, gs, xRng);
    mutate(c1, ga.mutation, enc, gs, mRng);
    // c1 starts as a copy of a (b's genes swapped in where the mask says), c2 as a copy of b.
    out.push({ genome: c1, elite: false, known: null, parents: [a, b] });
    if (out.length < ga.population) {
      mutate(c2, ga.mutation, enc, gs, mRng);
      out.push({ genome: c2, elite: false, known: null, parents: [b, a] });
    }
  }
  return out;
}

/** Hash over every genome of a generation, in order, by float32 bit pattern. */
export function hashGenomes(genomes: readonly Float32Array[]): string {
  const h = new Hasher();
  for (const g of genomes) h.floats(g);
  return h.word(genomes.length).hex();
}
