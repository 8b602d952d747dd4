/**
 * `--replay <file> --generation g --candidate i`: rebuilds one genome from the run's event log
 * (no stored genome needed), re-simulates it in this process and compares with what the run
 * recorded. The comparison is exact: fitness as a float64 and the 64-bit trajectory hash.
 */
import { rebuildGenome, RunFileError } from '../core/runfile/index.ts';
import { evaluate } from '../sim/evaluate.ts';
import { initPhysics } from '../sim/rapier.ts';
import { UsageError, type ReplayCommand } from './args.ts';
import type { Io } from './evolve.ts';
import { readRunFile } from './store.ts';

export async function replay(cmd: ReplayCommand, io: Io): Promise<number> {
  const { file, generation: g, candidate: i } = cmd;
  const run = readRunFile(file, 'replay');
  const n = run.generations.length;
  if (g >= n) throw new UsageError(`--generation ${g}: ${file} has ${n === 0 ? 'no generations yet' : `generations 0..${n - 1}`}`);
  const P = run.config.ga.population;
  if (i >= P) throw new UsageError(`--candidate ${i}: generation ${g} has candidates 0..${P - 1}`);
  let genome: Float32Array;
  try {
    genome = rebuildGenome(run, g, i);
  } catch (e) {
    if (e instanceof RunFileError) throw new UsageError(`--replay ${file}: ${e.message}`);
    throw e;
  }
  // Re-simulated on the build the run was made with.
  try {
    await initPhysics(run.engine);
  } catch (e) {
    throw new UsageError(`--replay ${file}: ${(e as Error).message}`);
  }
  const rec = run.generations[g];
  const r = evaluate(genome, run.config.task);
  // Records store -0 as 0 (JSON); compare the recomputed value the same way.
  const fitness = r.fitness + 0;
  const fitOk = Object.is(fitness, rec.fitness[i]);
  const hashOk = r.stateHash === rec.stateHash[i];
  const lines = [
    `run:        ${file} (seed ${run.seed}, ${run.app.name} ${run.app.version}, ${run.engine})`,
    `candidate:  generation ${g}, candidate ${i}${rec.elite[i] ? ' (elite)' : ''}`,
    `recorded:   fitness ${rec.fitness[i]} stateHash ${rec.stateHash[i]}`,
    `recomputed: fitness ${fitness} stateHash ${r.stateHash}`,
  ];
  lines.push(fitOk && hashOk ? 'match: bit-for-bit' : `MISMATCH: ${[fitOk ? '' : 'fitness differs', hashOk ? '' : 'stateHash differs'].filter(Boolean).join(', ')}`);
  io.stdout.write(lines.join('\n') + '\n');
  return fitOk && hashOk ? 0 : 1;
}
