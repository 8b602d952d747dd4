/**
 * `npm run judge -- <run file> [flags]`: judges one candidate (default: the run's best) on
 * episodes it was not scored on, after the same consistency checks as
 * `npm run headless -- --replay` (a file whose log, best list or recorded fitness is not what
 * its genomes make is refused, exit 2). See docs/judging.md for every flag, the figures and the
 * JSON document (`--json`, schema in src/core/judge/report.ts).
 *
 * Sections, one function each (add one the same way: a flag in FLAGS or SWITCHES and a field in
 * JudgeArgs, core/judge/args.ts; a function from the Context to its section of the report and its
 * printed lines):
 *   episodes     the robust-walking episodes (core/scenario/judging.ts): flat, pushed per push seed, uphill, bumps
 *   pushSweep    --push-sweep: the largest survivable pelvis push per direction x gait phase
 *   stands       --stand SECONDS, --stand-pushes
 *   gaitLab      --gait-lab: the gait lab's figures of the flat episode (core/gait: curves against human norms, cost of transport)
 * Exit 0 when every judged figure meets its target, 1 otherwise, 2 on bad usage or a refused file.
 * Episodes run on a pool of worker threads (--workers); progress goes to stderr.
 */
import { availableParallelism } from 'node:os';
import type { RunFile } from '../src/core/runfile/index.ts';
import { loadRun } from './lib/load-run.ts';
import { replayCandidate, ReplayError } from '../src/core/runfile/replay.ts';
import { formatGaitReport } from '../src/core/fitness/gait-report.ts';
import { emptyGaitQuality, formatGaitQuality } from '../src/core/fitness/gait-quality.ts';
import { resolvePushes } from '../src/core/scenario/pushes.ts';
import { judgeEpisodes, judgePushes, judgeProblems } from '../src/core/scenario/judging.ts';
import { hashFloats } from '../src/core/util/hash.ts';
import { safeText } from '../src/core/text.ts';
import { APP_NAME, APP_VERSION } from '../src/core/version.ts';
import type { TaskConfig } from '../src/core/task.ts';
import {
  JUDGE_FORMAT,
  JUDGE_VERSION,
  JudgeReportSchema,
  type JudgeConsistency,
  type JudgeEpisodeReport,
  type JudgeReport,
  type JudgeRun,
} from '../src/core/judge/report.ts';
import { SWEEP_DEFAULTS, bisectionEpisodes } from '../src/core/judge/push-sweep.ts';
import { JUDGE_USAGE, JudgeUsageError, parseJudgeArgs, type JudgeArgs } from '../src/core/judge/args.ts';
import { heldStand, pushSweep, pushedStands, type JudgeSimulator } from '../src/core/judge/sections.ts';
import { formatPushSweep, formatStandPushes, formatHeldStand, verdictProblems } from '../src/core/judge/format.ts';
import type { EvalRecording, EvalResult } from '../src/sim/evaluate.ts';
import { judgedGaitLab, LAB_SECONDS } from '../src/core/gait/judged.ts';
import { formatLabTable } from '../src/core/gait/format.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import type { SimPool } from '../src/workers/pool.ts';

/** A problem with the command line or the file: exit 2, nothing judged. */
const UsageError = JudgeUsageError;
type Args = JudgeArgs;

/** What every section reads. */
interface Context {
  args: Args;
  run: RunFile;
  genome: Float32Array;
  task: TaskConfig;
  pool: SimPool;
  sim: JudgeSimulator;
  progress: (done: number, total: number, what: string) => void;
}

/** A section's part of the report and its lines for people. */
interface Section<K extends keyof JudgeReport> {
  report: Pick<JudgeReport, K>;
  lines: string[];
}

/**
 * The candidate and the replay check: its genome rebuilt from the log (or the run's verbatim best
 * genome when the log no longer rebuilds), simulated once on the run's own task and build, and
 * compared bit for bit with what the file records. A difference refuses the file (exit 2).
 */
async function checkCandidate(
  args: Args,
  run: RunFile,
  pool: SimPool,
): Promise<{ genome: Float32Array; run: JudgeRun; consistency: JudgeConsistency; lines: string[] }> {
  const g = args.generation ?? run.best[0].generation;
  const i = args.candidate ?? run.best[0].candidate;
  let o;
  try {
    o = await replayCandidate(run, g, i, {
      evaluateRecorded: async (task, genome) => (await pool.evaluate(task, [genome]))[0],
    });
  } catch (e) {
    if (!(e instanceof ReplayError)) throw e;
    const flag =
      e.field === 'generation' ? `--generation ${g}` : e.field === 'candidate' ? `--candidate ${i}` : args.file;
    throw new UsageError(`${flag}: ${e.message}`);
  }
  const where = `${args.file}: generation ${g}, candidate ${i}`;
  if (o.verbatimMatch === false)
    throw new UsageError(`${where}: refused: the genome kept in best differs from the one the log rebuilds`);
  if (!o.verdict.reproduced)
    throw new UsageError(
      `${where}: refused: the recorded result is not what its genome makes (${o.verdict.differences.join(', ')}: recorded fitness ${o.recorded.fitness}, re-simulated ${o.result.fitness + 0})`,
    );
  // The generation's best has its gait report recorded: a tampered one is refused too, as --replay does.
  const rec = run.generations[g];
  if (rec.stats.bestIndex === i && rec.bestGait) {
    const got = o.result.gait as unknown as Record<string, unknown>,
      kept = rec.bestGait as unknown as Record<string, unknown>;
    const differs = Object.keys(got).filter((k) =>
      typeof got[k] === 'number' && typeof kept[k] === 'number'
        ? !Object.is((got[k] as number) + 0, (kept[k] as number) + 0)
        : got[k] !== kept[k],
    );
    if (differs.length)
      throw new UsageError(
        `${where}: refused: generations[${g}].bestGait differs from the re-simulated gait report (${differs.join(', ')})`,
      );
  }
  const genome = o.genome;
  return {
    genome,
    run: {
      file: args.file,
      app: { name: run.app.name, version: run.app.version },
      engine: run.engine,
      seed: run.seed,
      task: run.config.task.preset ?? null,
      generation: g,
      candidate: i,
      fitness: o.recorded.fitness,
      genomeHash: hashFloats(genome),
      genomeLength: genome.length,
    },
    consistency: {
      problems: [],
      genomeSource: o.genomeSource,
      recorded: { fitness: o.recorded.fitness, stateHash: o.recorded.stateHash },
      recomputed: { fitness: o.result.fitness + 0, stateHash: o.result.stateHash },
      reproduced: true,
    },
    lines: [
      `run:        ${safeText(args.file, 200)} (seed ${run.seed}, ${safeText(run.app.name, 80)} ${safeText(run.app.version, 80)}, ${safeText(run.engine, 120)})`,
      `candidate:  generation ${g}, candidate ${i}, fitness ${o.recorded.fitness}${o.genomeSource === 'verbatim' ? " (genome from the run's best genomes: the log does not rebuild)" : ''}`,
      `consistent: the log checks out and the candidate replays bit for bit (stateHash ${o.result.stateHash})`,
    ],
  };
}

/** The robust-walking episodes: flat, pushed per push seed, uphill, bumps. */
async function episodesSection(c: Context): Promise<Section<'episodes' | 'pushSets'>> {
  const list = c.args.episodes ? judgeEpisodes(c.task, c.args.pushSeeds, c.args.bumpSeed) : [];
  let done = 0;
  const results = await Promise.all(
    list.map(async (e) => {
      const r = (await c.pool.evaluate(e.task, [c.genome]))[0];
      c.progress(++done, list.length, 'episodes');
      return r;
    }),
  );
  const episodes: JudgeEpisodeReport[] = [];
  const lines: string[] = [];
  list.forEach((e, k) => {
    const r: EvalResult = results[k];
    const q = r.quality ?? emptyGaitQuality();
    const problems = judgeProblems(e.kind, r.gait, q);
    const pushes = resolvePushes(e.task.pushes);
    episodes.push({
      name: e.name,
      kind: e.kind,
      episodeSeconds: e.task.episodeSeconds,
      pushSeed: e.kind === 'pushed' && e.task.pushes && !Array.isArray(e.task.pushes) ? e.task.pushes.seed : null,
      pass: problems.length === 0,
      problems,
      gait: { ...r.gait },
      quality: { ...q },
      pushes: pushes.map((p) => ({ at: p.at, part: p.part, force: { ...p.force }, seconds: p.seconds })),
    });
    const at = pushes.length ? ` pushes at ${pushes.map((p) => `${p.at.toFixed(1)} s`).join(', ')};` : '';
    lines.push(
      `${problems.length ? 'FAIL' : 'pass'}  ${e.name.padEnd(22)} ${formatGaitReport(r.gait)}; ${formatGaitQuality(q)};${at}${problems.length ? ` — ${problems.join(', ')}` : ''}`,
    );
  });
  const pushed = episodes.filter((e) => e.kind === 'pushed');
  const survived = pushed.filter((e) => e.gait.upright).length;
  const draw = judgePushes(0);
  if (list.length) lines.push(`pushed episodes survived: ${survived} of ${pushed.length}`);
  return {
    report: {
      episodes,
      pushSets: {
        seeds: c.args.episodes ? [...c.args.pushSeeds] : [],
        newtons: draw.newtons,
        seconds: draw.seconds,
        count: draw.count,
        survived,
        of: pushed.length,
      },
    },
    lines,
  };
}

/** --push-sweep. */
async function pushSweepSection(c: Context): Promise<Section<'pushSweep'>> {
  const a = c.args;
  const s = await pushSweep(
    c.sim,
    c.genome,
    c.task,
    {
      directions: a.directions,
      phases: a.phases,
      from: 0,
      to: a.sweepMax,
      tolerance: a.sweepTolerance,
      seconds: SWEEP_DEFAULTS.seconds,
      surviveSeconds: a.surviveSeconds,
      settleSeconds: a.settleSeconds,
    },
    c.progress,
  );
  return { report: { pushSweep: s }, lines: formatPushSweep(s) };
}

/** --stand SECONDS and --stand-pushes. */
async function standsSection(c: Context): Promise<Section<'stands'>> {
  const [held, pushed] = await Promise.all([
    c.args.stand !== null ? heldStand(c.sim, c.genome, c.task, c.args.stand) : undefined,
    c.args.standPushes ? pushedStands(c.sim, c.genome, c.task, c.args.directions, c.progress) : undefined,
  ]);
  const stands: NonNullable<JudgeReport['stands']> = {};
  const lines: string[] = [];
  if (held) {
    stands.held = held;
    lines.push(formatHeldStand(held));
  }
  if (pushed) {
    stands.pushed = pushed;
    lines.push(...formatStandPushes(pushed));
  }
  return { report: { stands }, lines };
}

/** --gait-lab: the candidate's flat episode recorded and analysed (core/gait/judged.ts). */
async function gaitLabSection(c: Context): Promise<Section<'gaitLab'>> {
  const sim = { recorded: async (t: TaskConfig, g: Float32Array) => (await c.sim.recorded(t, g)) as EvalRecording };
  const lab = await judgedGaitLab(sim, c.genome, c.task);
  return { report: { gaitLab: lab }, lines: [`gait lab, flat ${LAB_SECONDS} s:`, ...formatLabTable(lab).split('\n')] };
}

function progressLine(): (done: number, total: number, what: string) => void {
  return (done, total, what) => {
    process.stderr.write(`judge: ${what} ${done}/${total}\n`);
  };
}

async function main(): Promise<number> {
  const args = parseJudgeArgs(process.argv.slice(2), availableParallelism());
  if (args.help) {
    process.stdout.write(`${JUDGE_USAGE}\n`);
    return 0;
  }
  for (const n of args.notes) process.stderr.write(`judge: ${n}\n`);
  const run = loadRun(args.file);
  const pool = createNodePool(args.workers, { engine: run.engine });
  try {
    const checked = await checkCandidate(args, run, pool);
    const sim: JudgeSimulator = {
      episode: async (task, genome) => (await pool.evaluate(task, [genome]))[0],
      recorded: async (task, genome) => (await pool.evaluate(task, [genome], { record: true }))[0] as EvalRecording,
    };
    const c: Context = {
      args,
      run,
      genome: checked.genome,
      task: run.config.task,
      pool,
      sim,
      progress: progressLine(),
    };
    if (args.pushSweep) {
      const cells = args.directions * args.phases;
      process.stderr.write(
        `judge: push sweep of ${cells} cells, up to ${cells * bisectionEpisodes(0, args.sweepMax, args.sweepTolerance)} episodes of about ${(args.settleSeconds + args.surviveSeconds + 2).toFixed(0)} s on ${pool.size} workers\n`,
      );
    }
    const [episodes, sweep, stands] = await Promise.all([
      episodesSection(c),
      args.pushSweep ? pushSweepSection(c) : undefined,
      args.stand !== null || args.standPushes ? standsSection(c) : undefined,
    ]);
    const lab = args.gaitLab ? await gaitLabSection(c) : undefined;
    const draft: Omit<JudgeReport, 'verdict'> = {
      format: JUDGE_FORMAT,
      version: JUDGE_VERSION,
      app: { name: APP_NAME, version: APP_VERSION },
      engine: run.engine,
      run: checked.run,
      consistency: checked.consistency,
      ...episodes.report,
      ...(sweep?.report ?? {}),
      ...(stands?.report ?? {}),
      ...(lab?.report ?? {}),
    };
    const problems = verdictProblems(draft);
    const report: JudgeReport = JudgeReportSchema.parse({
      ...draft,
      verdict: { pass: problems.length === 0, problems },
    });
    if (args.json) process.stdout.write(JSON.stringify(report, null, 2) + '\n');
    else {
      const lines = [
        ...checked.lines,
        ...episodes.lines,
        ...(sweep?.lines ?? []),
        ...(stands?.lines ?? []),
        ...(lab?.lines ?? []),
        problems.length === 0
          ? 'verdict: meets every judged target'
          : `verdict: misses ${problems.length} target${problems.length === 1 ? '' : 's'}: ${problems.join('; ')}`,
      ];
      process.stdout.write(lines.join('\n') + '\n');
    }
    return problems.length === 0 ? 0 : 1;
  } finally {
    await pool.close();
  }
}

// A reader that stops early (`| head`) is not an error of the judge's: the figures were made.
for (const stream of [process.stdout, process.stderr])
  stream.on('error', (e: NodeJS.ErrnoException) => {
    if (e.code !== 'EPIPE') throw e;
  });

main().then(
  (code) => {
    process.exitCode = code;
  },
  (e: unknown) => {
    process.stderr.write(`error: ${e instanceof Error ? e.message : String(e)}\n`);
    process.exitCode = e instanceof JudgeUsageError ? 2 : 1;
  },
);
