/**
 * What a resumed run breeds from is simulated again before it goes on: a file can be
 * consistent (stats, best list and elites recomputed by the project's own functions) and still
 * forged, and a forged elite would never be simulated again (elites reuse their result). The
 * next generation's elites and the run's best genomes are the results the run keeps, so each is
 * re-simulated and compared bit for bit (fitness and trajectory hash) with what the file says.
 * Pure: the caller simulates (the CLI's pool, the page's workers).
 */
import type { TaskConfig } from '../task.ts';
import { resumeStrategy } from '../search/strategies.ts';
import { hashFloats } from '../util/hash.ts';
import { decodeGenome } from './codec.ts';
import { ResumeError } from './lifecycle.ts';
import type { RunFile } from './types.ts';

export interface KeptSource {
  /** Where the file records it, for the message. */
  field: string;
  genome: Float32Array;
  fitness: number;
  stateHash: string;
}

/** The next generation's elites (their recorded results) and the best list's genomes, each once. */
export function keptSources(run: RunFile): KeptSource[] {
  const out: KeptSource[] = [];
  const seen = new Set<string>();
  const add = (s: KeptSource) => {
    const h = hashFloats(s.genome);
    if (seen.has(h)) return;
    seen.add(h);
    out.push(s);
  };
  const last = run.generations.length - 1;
  if (last < 0) return out;
  const next = resumeStrategy(run.config, run.seed, run.generations).ask();
  const prev = run.generations[last];
  next.forEach((c) => {
    if (!c.known) return;
    // An elite is an unchanged copy of a candidate of the last generation: name that one.
    const at = prev.fitness.findIndex(
      (f, i) => Object.is(f, c.known!.fitness) && prev.stateHash[i] === c.known!.stateHash,
    );
    add({
      field: at >= 0 ? `generations[${last}].fitness[${at}]` : `the elite of generations[${last}]`,
      genome: c.genome,
      fitness: c.known.fitness,
      stateHash: c.known.stateHash,
    });
  });
  run.best.forEach((b, i) => {
    const g = run.generations[b.generation];
    add({
      field: `best[${i}] (generations[${b.generation}].fitness[${b.candidate}])`,
      genome: decodeGenome(b.genome, `best[${i}].genome`),
      fitness: b.fitness,
      stateHash: g?.stateHash[b.candidate] ?? '',
    });
  });
  return out;
}

/**
 * Re-simulates keptSources(run) with `simulate` and throws a ResumeError ('forged') naming the
 * first whose fitness or trajectory hash differs from the file's. Returns how many were checked.
 */
export async function checkKeptSources(
  run: RunFile,
  simulate: (task: TaskConfig, genomes: Float32Array[]) => Promise<{ fitness: number; stateHash: string }[]>,
): Promise<number> {
  const sources = keptSources(run);
  if (!sources.length) return 0;
  const got = await simulate(
    run.config.task,
    sources.map((s) => s.genome.slice()),
  );
  sources.forEach((s, i) => {
    const r = got[i];
    const diff: string[] = [];
    if (!Object.is(r.fitness + 0, s.fitness + 0)) diff.push(`fitness ${s.fitness} in the file, ${r.fitness} simulated`);
    if (r.stateHash !== s.stateHash) diff.push(`trajectory hash ${s.stateHash} in the file, ${r.stateHash} simulated`);
    if (diff.length)
      throw new ResumeError(
        `${s.field}: the run would breed from this result, and it does not reproduce (${diff.join('; ')}); the file was edited or made by other physics`,
        'forged',
      );
  });
  return sources.length;
}
