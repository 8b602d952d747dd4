/**
 * `--replay <file> --generation g --candidate i`: the replay check of core/runfile/replay.ts (the page's
 * too): the genome rebuilt from the run's event log (or, if the log no longer rebuilds, the
 * run's verbatim best genome), re-simulated in this process and compared exactly: fitness as a
 * float64 and the 64-bit trajectory hash.
 */
import { replayCandidate, ReplayError, type ReplaySimulator } from '../core/runfile/replay.ts';
import { evaluate, type EvalResult } from '../sim/evaluate.ts';
import { formatGaitReport } from '../core/fitness/gait-report.ts';
import { initPhysics } from '../sim/rapier.ts';
import { UsageError, type ReplayCommand } from './args.ts';
import type { Io } from './evolve.ts';
import { readRunFile } from './store.ts';

export async function replay(cmd: ReplayCommand, io: Io): Promise<number> {
  const { file, generation: g, candidate: i } = cmd;
  const run = readRunFile(file, 'replay');
  // Re-simulated on the build the run was made with; no poses needed here.
  const sim: ReplaySimulator<EvalResult> = {
    async evaluateRecorded(task, genome, engine) {
      try {
        await initPhysics(engine);
      } catch (e) {
        throw new UsageError(`--replay ${file}: ${(e as Error).message}`);
      }
      return evaluate(genome, task);
    },
  };
  let o;
  try {
    o = await replayCandidate(run, g, i, sim);
  } catch (e) {
    if (!(e instanceof ReplayError)) throw e;
    throw new UsageError(`${e.field === 'generation' ? `--generation ${g}` : e.field === 'candidate' ? `--candidate ${i}` : `--replay ${file}`}: ${e.message}`);
  }
  const { recorded, result, verdict } = o;
  const lines = [
    `run:        ${file} (seed ${run.seed}, ${run.app.name} ${run.app.version}, ${run.engine})`,
    `candidate:  generation ${g}, candidate ${i}${recorded.elite ? ' (elite)' : ''}${o.genomeSource === 'verbatim' ? ', genome from the run\'s best genomes (the log does not rebuild)' : ''}`,
    `recorded:   fitness ${recorded.fitness} stateHash ${recorded.stateHash}`,
    // A stored -0 reads back as 0 (JSON): shown the same way.
    `recomputed: fitness ${result.fitness + 0} stateHash ${result.stateHash}`,
    `gait:       ${formatGaitReport(result.gait)}`,
    verdict.reproduced ? 'match: bit-for-bit' : `MISMATCH: ${verdict.differences.join(', ')}`,
  ];
  io.stdout.write(lines.join('\n') + '\n');
  return verdict.reproduced ? 0 : 1;
}
