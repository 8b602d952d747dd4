/**
 * Rebuilding a generation's genomes from a run file: the event-log idea of the format. Runs the
 * strategy (GA operators or CMA-ES updates) forward from config + seed with the recorded fitness values (no physics) and checks
 * every generation on the way against its recorded genomeHash.
 */
import { GenerationMismatchError } from '../search/search.ts';
import { resumeStrategy } from '../search/strategies.ts';
import type { Candidate } from '../search/types.ts';
import { RunFileError, type RunFile } from './types.ts';

export function rebuildGeneration(run: RunFile, generation: number): Candidate[] {
  const n = run.generations.length;
  if (!Number.isInteger(generation) || generation < 0 || generation >= n) {
    throw new RunFileError(
      `generation ${generation} is not in this run (it has ${n} generation${n === 1 ? '' : 's'}${n ? `: 0..${n - 1}` : ''})`,
    );
  }
  try {
    const s = resumeStrategy(run.config, run.seed, run.generations.slice(0, generation));
    const hash = s.genomeHash();
    const recorded = run.generations[generation].genomeHash;
    if (hash !== recorded) {
      throw new GenerationMismatchError(
        generation,
        `generation ${generation}: rebuilt genomes hash to ${hash} but the run recorded ${recorded}; the run was made with different operators, config or seed`,
      );
    }
    return s.ask();
  } catch (e) {
    if (e instanceof GenerationMismatchError)
      throw new RunFileError(`generations[${e.generation}].genomeHash: ${e.message}`);
    throw e;
  }
}

/** One candidate's genome from a run file, hash-checked (see rebuildGeneration). */
export function rebuildGenome(run: RunFile, generation: number, candidate: number): Float32Array {
  const P = run.config.ga.population;
  if (!Number.isInteger(candidate) || candidate < 0 || candidate >= P)
    throw new RunFileError(`candidate ${candidate} is not in generation ${generation} (population ${P}: 0..${P - 1})`);
  return rebuildGeneration(run, generation)[candidate].genome;
}
