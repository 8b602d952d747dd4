/**
 * New runs and resumed runs: both end in `evolve`, which drives runEvolution on a worker pool
 * and writes the run file after every generation. Everything that can be wrong with the input
 * (flags, config, an existing --out, an unusable --resume file) is found before a worker starts
 * or a byte is written.
 */
import { existsSync, statSync } from 'node:fs';
import { dirname } from 'node:path';
import { randomBytes } from 'node:crypto';
import { runEvolution } from '../core/search/driver.ts';
import { eliteCount } from '../core/search/strategies.ts';
import {
  checkContinuable,
  newRunFile,
  prepareResume,
  ResumeError,
  serializeRunFile,
  type RefusedWorker,
  type RunFile,
  type RunSink,
} from '../core/runfile/index.ts';
import { safeLine, safeText } from '../core/text.ts';
import { DEFAULT_VERIFY_SHARE } from '../farm/verify.ts';
import { APP_NAME, APP_VERSION } from '../core/version.ts';
import { formatGaitReport } from '../core/fitness/gait-report.ts';
import { formatGaitQuality } from '../core/fitness/gait-quality.ts';
import { loadEngine } from '../sim/engines.ts';
import { createNodePool, defaultPoolSize } from '../workers/node-pool.ts';
import { driverEvaluate, type Evaluator } from '../workers/evaluator.ts';
import { FarmUrlError } from '../farm/connection.ts';
import { FarmError, FarmEvaluator, farmRunId } from '../farm/coordinator.ts';
import { UsageError, type ResumeCommand, type RunCommand } from './args.ts';
import { ProgressDisplay } from './progress.ts';
import { newRunSettings } from './run-config.ts';
import { createFileExclusive, defaultRunPath, readRunFile, writeFileAtomic, WriteError } from './store.ts';

export interface Io {
  stdout: { write(s: string): unknown };
  stderr: { write(s: string): unknown; isTTY?: boolean; columns?: number };
}

export async function startRun(cmd: RunCommand, io: Io): Promise<number> {
  const { config, seed } = newRunSettings(cmd);
  const file = cmd.out ?? defaultRunPath();
  checkOutFolder(file);
  if (existsSync(file))
    throw new UsageError(
      `--out ${file}: the file already exists; choose another path, or continue it with --resume ${file}`,
    );
  const engine = await loadEngine(cmd.engine ?? undefined);
  const run = newRunFile(config, seed ?? randomBytes(4).readUInt32LE(0), {
    engine: engine.id,
    createdAt: new Date().toISOString(),
  });
  try {
    createFileExclusive(file, serializeRunFile(run));
  } catch (e) {
    const code = (e as NodeJS.ErrnoException).code;
    if (e instanceof WriteError) throw e;
    if (code === 'EEXIST')
      throw new UsageError(
        `--out ${file}: the file already exists; choose another path, or continue it with --resume ${file}`,
      );
    throw new UsageError(`--out ${file}: cannot write the file (${code ?? (e as Error).message})`);
  }
  return evolve(run, file, cmd, io);
}

/** A file where --out needs a folder (runs/x.json/y.json) is named as such, not as "the file already exists". */
function checkOutFolder(file: string): void {
  for (let dir = dirname(file); ; dir = dirname(dir)) {
    let st;
    try {
      st = statSync(dir);
    } catch {
      st = null;
    }
    if (st && !st.isDirectory())
      throw new UsageError(`--out ${file}: ${dir} is a file, not a folder; choose a path in a folder`);
    if (st || dirname(dir) === dir) return;
  }
}

export async function resumeRun(cmd: ResumeCommand, io: Io): Promise<number> {
  const file = cmd.file;
  const stored = readRunFile(file, 'resume');
  // A fitness is a function of the app version too (as the farm's workers insist): another
  // version's run is never continued, and never relabelled as this one's.
  if (stored.app.name !== APP_NAME || stored.app.version !== APP_VERSION) {
    throw new UsageError(
      `--resume ${file}: app: the run was made by ${safeText(stored.app.name, 60)} ${safeText(stored.app.version, 60)}, this is ${APP_NAME} ${APP_VERSION}; results of two versions must not mix, so continue it with the version that made it`,
    );
  }
  const refused = (e: ResumeError) => {
    if (e.problem === 'generations') return new UsageError(`--generations ${cmd.generations}: ${e.message} (${file})`);
    const hint =
      e.problem === 'complete' && cmd.generations === null
        ? `; pass --generations N with N > ${stored.generations.length} to extend it`
        : '';
    return new UsageError(`--resume ${file}: ${e.message}${hint}`);
  };
  try {
    checkContinuable(stored, { generations: cmd.generations });
  } catch (e) {
    throw e instanceof ResumeError ? refused(e) : e;
  }
  // The run continues on the engine build it was made with (results of two builds never mix).
  let engineId: string;
  try {
    engineId = (await loadEngine(stored.engine)).id;
  } catch (e) {
    throw new UsageError(`--resume ${file}: ${(e as Error).message}`);
  }
  let run: RunFile;
  try {
    // Rebuilds (no physics) and hash-checks every generation before anything is written.
    run = prepareResume(stored, engineId, { generations: cmd.generations });
  } catch (e) {
    throw e instanceof ResumeError ? refused(e) : e;
  }
  io.stderr.write(`resuming ${file} after generation ${run.generations.length} of ${run.config.ga.generations}\n`);
  return evolve(run, file, cmd, io);
}

/**
 * The run file as a RunSink: rewritten atomically after every generation, and once more with how
 * the run ended. A failure to record the end is kept (`endError`) for the caller to report: the
 * last finished generation is on disk either way.
 */
function fileSink(file: string, refused: () => RefusedWorker[]): RunSink & { endError: Error | null } {
  // Refused farm workers go into the file with the generation that saw them caught.
  const note = (run: RunFile) => {
    const r = refused();
    if (r.length) run.refusedWorkers = r.map((x) => ({ ...x }));
  };
  return {
    endError: null,
    begin() {},
    generation(_record, run) {
      note(run);
      writeFileAtomic(file, serializeRunFile(run));
    },
    end(run) {
      note(run);
      try {
        writeFileAtomic(file, serializeRunFile(run));
      } catch (e) {
        this.endError = e as Error;
      }
    },
  };
}

/** Where the episodes run: the local pool, or a farm on Redis (the same evaluator contract). */
interface RunEvaluator extends Evaluator {
  /** Farm only: machines and workers, for the progress line. */
  describe?(): string;
  /** Farm only: workers refused because a result of theirs differed from its re-simulation. */
  refusals?(): RefusedWorker[];
  /** Farm only: results re-simulated to check the workers. */
  readonly verified?: number;
}

async function evolve(
  run: RunFile,
  file: string,
  cmd: Pick<RunCommand, 'workers' | 'quiet' | 'farm' | 'farmChunk' | 'verifyShare'>,
  io: Io,
): Promise<number> {
  const { ga } = run.config;
  const { quiet } = cmd;
  let progress: ProgressDisplay | null = null;
  const pool: RunEvaluator =
    cmd.farm === null
      ? createNodePool(cmd.workers ?? defaultPoolSize(), { engine: run.engine })
      : await connectFarm(cmd.farm, cmd, run, (m) => {
          progress?.end();
          io.stderr.write(`${safeLine(m)}\n`);
        });
  const controller = new AbortController();
  let interrupted = false;
  const onSigint = () => {
    if (interrupted) {
      io.stderr.write('\ninterrupted twice: exiting now\n');
      process.exit(130);
    }
    interrupted = true;
    io.stderr.write('\ninterrupted: stopping (finished generations are kept; Ctrl-C again to quit at once)\n');
    // The run's signal retires its simulations, whichever evaluator runs them.
    controller.abort();
  };
  process.on('SIGINT', onSigint);
  const startedAt = performance.now();
  const first = run.generations.length;
  const sink = fileSink(file, () => pool.refusals?.() ?? []);
  try {
    await pool.warmUp();
    progress = new ProgressDisplay(io.stderr, {
      live: !quiet && io.stderr.isTTY === true,
      generations: ga.generations,
      perGeneration: ga.population - eliteCount(run.config),
      firstGeneration: first,
      population: ga.population,
      runBest: run.best[0]?.fitness,
      extra: pool.describe ? () => pool.describe!() : undefined,
    });
    const display = progress;
    await runEvolution({
      run,
      evaluate: driverEvaluate(pool, controller.signal),
      signal: controller.signal,
      sink,
      onProgress: (p) => display.update(p),
      onGeneration: (record) => display.generation(record),
    });
    progress.end();
    if (sink.endError) io.stderr.write(`could not write the finished run to ${file} again: ${sink.endError.message}\n`);
    const workers = pool.describe
      ? `${pool.describe()}${pool.verified !== undefined ? `, ${pool.verified} results re-simulated here to check them` : ''}`
      : `${pool.size} worker${pool.size === 1 ? '' : 's'}`;
    io.stdout.write(summary(run, file, first, workers, (performance.now() - startedAt) / 1000));
    return 0;
  } catch (e) {
    progress?.end();
    const aborted = interrupted || (e instanceof Error && e.name === 'AbortError');
    // The driver has recorded why the run stopped and the sink has written it (the last finished generation was on disk already).
    if (sink.endError) {
      if (aborted) throw sink.endError;
      // A failed generation write has said all there is to say (the last good file is intact) in its own line.
      if (!(e instanceof WriteError))
        io.stderr.write(`could not record the stop in ${file}: ${sink.endError.message}\n`);
    }
    if (!aborted) throw e;
    io.stdout.write(
      `stopped after ${run.generations.length} of ${ga.generations} generations\nfile: ${file}\nresume: npm run headless -- --resume ${file}\n`,
    );
    return 130;
  } finally {
    process.off('SIGINT', onSigint);
    await pool.close();
  }
}

/**
 * The farm, with a one-thread local pool on the run's engine build that re-simulates the share
 * of results --verify-share asks for (verify.ts); closed with the farm.
 */
async function connectFarm(
  url: string,
  cmd: Pick<RunCommand, 'farmChunk' | 'verifyShare'>,
  run: RunFile,
  onStatus: (message: string) => void,
): Promise<RunEvaluator> {
  const share = cmd.verifyShare ?? DEFAULT_VERIFY_SHARE;
  const local = share > 0 ? createNodePool(1, { engine: run.engine }) : null;
  let farm: FarmEvaluator;
  try {
    farm = await FarmEvaluator.connect({
      url,
      run: farmRunId(run),
      engine: run.engine,
      onStatus,
      minChunk: cmd.farmChunk ?? undefined,
      verify: local
        ? { share, salt: randomBytes(8).toString('hex'), simulate: (task, genomes) => local.evaluate(task, genomes) }
        : undefined,
      refused: run.refusedWorkers,
    });
  } catch (e) {
    await local?.close();
    if (e instanceof FarmUrlError || e instanceof FarmError) throw new UsageError(`--farm: ${e.message}`);
    throw e;
  }
  return {
    evaluate: farm.evaluate.bind(farm),
    // The checking thread starts beside the first generation instead of before it: its engine
    // load would otherwise add to every run's wall time (a failure shows at the first check).
    warmUp: async () => {
      void local?.warmUp().catch(() => {});
      return farm.warmUp();
    },
    close: async () => {
      await Promise.allSettled([farm.close(), local?.close()]);
    },
    get size() {
      return farm.size;
    },
    describe: () => farm.describe(),
    refusals: () => farm.refusals(),
    get verified() {
      return farm.verified;
    },
  };
}

function summary(run: RunFile, file: string, first: number, workers: string, seconds: number): string {
  const gens = run.generations;
  const simulated = gens.slice(first).reduce((n, g) => n + g.evaluated, 0);
  const reused = gens.slice(first).reduce((n, g) => n + g.reused, 0);
  const best = run.best[0];
  const lines = [
    `run ${run.status}: ${gens.length} generation${gens.length === 1 ? '' : 's'} (stop: ${run.stopReason === null ? 'none' : safeText(run.stopReason, 60)}), seed ${run.seed}`,
    best
      ? `best fitness ${best.fitness} (generation ${best.generation}, candidate ${best.candidate})`
      : 'no generations recorded',
    ...(best && gens[best.generation]?.bestGait
      ? [`best gait: ${formatGaitReport(gens[best.generation].bestGait!)}`]
      : []),
    ...(best && gens[best.generation]?.bestQuality
      ? [`best gait quality: ${formatGaitQuality(gens[best.generation].bestQuality!)}`]
      : []),
    ...(best
      ? (gens[best.generation]?.bestScenarios ?? []).map(
          (x) =>
            `  scenario ${safeText(x.name, 64)}: fitness ${x.fitness.toFixed(4)}${x.skipped ? ' (not simulated: below the gate)' : `, ${formatGaitReport(x.gait)}; ${formatGaitQuality(x.quality)}`}`,
        )
      : []),
    `episodes: ${simulated} simulated, ${reused} reused; ${seconds.toFixed(1)} s, ${(simulated / Math.max(seconds, 1e-9)).toFixed(1)} episodes/s on ${workers}`,
    `file: ${file}`,
  ];
  if (best)
    lines.push(
      `replay: npm run headless -- --replay ${file} --generation ${best.generation} --candidate ${best.candidate}`,
    );
  return lines.join('\n') + '\n';
}
