/**
 * `npm run judge -- <run file> [--generation g --candidate i] [--push-seeds 101,102,103] [--bump-seed 7]`:
 * judges one candidate (default: the run's best) the way the robust-walking targets read, on
 * episodes it was not scored on (src/core/scenario/judging.ts: 30 s flat with the walking goals,
 * 30 s with 4 pushes of 250 N per push seed, 20 s up 5 degrees, 20 s over 3 cm bumps).
 * Prints a line per episode, the pushed episodes survived and a verdict; exit 0 when every
 * episode passes, 1 otherwise.
 */
import { readFileSync } from 'node:fs';
import { decodeGenome, parseRunFile, rebuildGenome } from '../src/core/runfile/index.ts';
import { formatGaitReport } from '../src/core/fitness/gait-report.ts';
import { emptyGaitQuality, formatGaitQuality } from '../src/core/fitness/gait-quality.ts';
import { resolvePushes } from '../src/core/scenario/pushes.ts';
import { judgeEpisodes, judgeProblems, JUDGE_BUMP_SEED, JUDGE_PUSH_SEEDS } from '../src/core/scenario/judging.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { initPhysics } from '../src/sim/engines.ts';

interface Args {
  file: string;
  generation: number | null;
  candidate: number | null;
  pushSeeds: number[];
  bumpSeed: number;
}

function args(argv: string[]): Args {
  const a: Args = {
    file: '',
    generation: null,
    candidate: null,
    pushSeeds: [...JUDGE_PUSH_SEEDS],
    bumpSeed: JUDGE_BUMP_SEED,
  };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const val = () => {
      const v = argv[++i];
      if (v === undefined) throw new Error(`${k} needs a value`);
      return v;
    };
    if (k === '--generation') a.generation = Number(val());
    else if (k === '--candidate') a.candidate = Number(val());
    else if (k === '--push-seeds') a.pushSeeds = val().split(',').map(Number);
    else if (k === '--bump-seed') a.bumpSeed = Number(val());
    else if (k.startsWith('--')) throw new Error(`unknown flag ${k}`);
    else if (!a.file) a.file = k;
    else throw new Error(`unexpected argument ${k}`);
  }
  if (!a.file)
    throw new Error(
      'usage: npm run judge -- <run file> [--generation g --candidate i] [--push-seeds 101,102,103] [--bump-seed 7]',
    );
  if (a.pushSeeds.some((s) => !Number.isInteger(s) || s < 0))
    throw new Error('--push-seeds: whole numbers >= 0, comma-separated');
  return a;
}

async function main(): Promise<void> {
  const a = args(process.argv.slice(2));
  const run = parseRunFile(readFileSync(a.file, 'utf8'), a.file);
  const genome =
    a.generation !== null && a.candidate !== null
      ? rebuildGenome(run, a.generation, a.candidate)
      : decodeGenome(run.best[0].genome);
  await initPhysics(run.engine);
  let pass = true,
    pushed = 0,
    survived = 0;
  for (const e of judgeEpisodes(run.config.task, a.pushSeeds, a.bumpSeed)) {
    const r = evaluate(genome, e.task);
    const q = r.quality ?? emptyGaitQuality();
    const problems = judgeProblems(e.kind, r.gait, q);
    if (e.kind === 'pushed') {
      pushed++;
      if (r.gait.upright) survived++;
    }
    const pushes = e.task.pushes
      ? ` pushes at ${resolvePushes(e.task.pushes)
          .map((p) => `${p.at.toFixed(1)} s`)
          .join(', ')};`
      : '';
    console.log(
      `${problems.length ? 'FAIL' : 'pass'}  ${e.name.padEnd(22)} ${formatGaitReport(r.gait)}; ${formatGaitQuality(q)};${pushes}${problems.length ? ` — ${problems.join(', ')}` : ''}`,
    );
    if (problems.length) pass = false;
  }
  console.log(`pushed episodes survived: ${survived} of ${pushed}`);
  console.log(pass ? 'verdict: meets every robust-walking target' : 'verdict: misses at least one target');
  process.exitCode = pass ? 0 : 1;
}

main().catch((e: unknown) => {
  console.error(`error: ${e instanceof Error ? e.message : String(e)}`);
  process.exitCode = 2;
});
