/**
 * `--replay <file> --generation g --candidate i`: the replay check of core/runfile/replay.ts (the page's
 * too): the genome rebuilt from the run's event log (or, if the log no longer rebuilds, the
 * run's verbatim best genome), re-simulated in this process and compared exactly: fitness as a
 * float64 and the 64-bit trajectory hash.
 */
import { replayCandidate, ReplayError, type ReplaySimulator } from '../core/runfile/replay.ts';
import { evaluate, type EvalResult } from '../sim/evaluate.ts';
import { formatGaitReport } from '../core/fitness/gait-report.ts';
import { loadEngine, type Engine } from '../sim/engines.ts';
import { UsageError, type ReplayCommand } from './args.ts';
import type { Io } from './evolve.ts';
import { readRunFile } from './store.ts';
import { safeText } from '../core/text.ts';
import type { GaitReport } from '../core/fitness/gait-report.ts';

export async function replay(cmd: ReplayCommand, io: Io): Promise<number> {
  const { file, generation: g, candidate: i } = cmd;
  const run = readRunFile(file, 'replay');
  // Re-simulated on the build the run was made with; no poses needed here.
  const sim: ReplaySimulator<EvalResult> = {
    async evaluateRecorded(task, genome, engine) {
      let built: Engine;
      try {
        built = await loadEngine(engine);
      } catch (e) {
        throw new UsageError(`--replay ${file}: ${(e as Error).message}`);
      }
      return evaluate(genome, task, built);
    },
  };
  let o;
  try {
    o = await replayCandidate(run, g, i, sim);
  } catch (e) {
    if (!(e instanceof ReplayError)) throw e;
    throw new UsageError(
      `${e.field === 'generation' ? `--generation ${g}` : e.field === 'candidate' ? `--candidate ${i}` : `--replay ${file}`}: ${e.message}`,
    );
  }
  const { recorded, result, verdict } = o;
  // The generation's best candidate has its gait report recorded: a tampered one is a mismatch too.
  const rec = run.generations[g];
  const gaitDiff = rec.stats.bestIndex === i && rec.bestGait ? gaitDifferences(rec.bestGait, result.gait) : [];
  const differences = [
    ...(verdict.reproduced ? [] : verdict.differences),
    ...(gaitDiff.length ? [`gait report (generations[${g}].bestGait: ${gaitDiff.join(', ')})`] : []),
  ];
  const lines = [
    // Strings from the file are escaped and bounded: none can clear the screen or forge a line.
    `run:        ${file} (seed ${run.seed}, ${safeText(run.app.name, 80)} ${safeText(run.app.version, 80)}, ${safeText(run.engine, 120)})`,
    `candidate:  generation ${g}, candidate ${i}${recorded.elite ? ' (elite)' : ''}${o.genomeSource === 'verbatim' ? ", genome from the run's best genomes (the log does not rebuild)" : ''}`,
    `recorded:   fitness ${recorded.fitness} stateHash ${recorded.stateHash}`,
    // A stored -0 reads back as 0 (JSON): shown the same way.
    `recomputed: fitness ${result.fitness + 0} stateHash ${result.stateHash}`,
    `gait:       ${formatGaitReport(result.gait)}`,
    differences.length === 0 ? 'match: bit-for-bit' : `MISMATCH: ${differences.join(', ')}`,
  ];
  io.stdout.write(lines.join('\n') + '\n');
  return differences.length === 0 ? 0 : 1;
}

/** Fields of two gait reports that differ (exactly; a stored -0 reads back as 0). */
function gaitDifferences(recorded: GaitReport, recomputed: GaitReport): string[] {
  const out: string[] = [];
  for (const k of Object.keys(recomputed) as (keyof GaitReport)[]) {
    const a = recorded[k],
      b = recomputed[k];
    const eq = typeof a === 'number' && typeof b === 'number' ? Object.is(a + 0, b + 0) : a === b;
    if (!eq) out.push(`${k} recorded ${safeText(String(a), 40)}, recomputed ${String(b)}`);
  }
  return out;
}
