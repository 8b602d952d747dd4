/**
 * New runs and resumed runs: both end in `evolve`, which drives runEvolution on a worker pool
 * (or a farm) and writes the run file after every generation. Everything that can be wrong with
 * the input (flags, config, an existing --out, an unusable --resume file, a farm that cannot be
 * reached, a file another process writes) is found before a byte is written: the run file is
 * created only once every flag is valid and the evaluator is up.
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
  truncateRun,
  type RedoneGenerations,
  type RefusedWorker,
  type RunFile,
  type RunSink,
} from '../core/runfile/index.ts';
import { checkKeptSources } from '../core/runfile/resume-check.ts';
import { safeText } from '../core/text.ts';
import { APP_NAME, APP_VERSION } from '../core/version.ts';
import { loadEngine } from '../sim/engines.ts';
import { createNodePool } from '../workers/node-pool.ts';
import { driverEvaluate } from '../workers/evaluator.ts';
import { FarmRedo } from '../farm/trust.ts';
import { UsageError, type ResumeCommand, type RunCommand } from './args.ts';
import { ProgressDisplay } from './progress.ts';
import { newRunSettings } from './run-config.ts';
import { createFileExclusive, defaultRunPath, readRunFile, writeFileAtomic, WriteError } from './store.ts';
import { notAFile, quotePath } from './files.ts';
import { lockRunFile, type RunLock } from './lock.ts';
import { localPool, openEvaluator, type RunEvaluator } from './run-evaluator.ts';
import { onStopSignals, type Io } from './signals.ts';
import { summary } from './summary.ts';

export type { Io } from './signals.ts';

type EvolveFlags = Pick<RunCommand, 'workers' | 'quiet' | 'farm' | 'farmChunk' | 'verifyShare' | 'farmStall'>;

export async function startRun(cmd: RunCommand, io: Io): Promise<number> {
  const { config, seed } = newRunSettings(cmd);
  const file = cmd.out ?? defaultRunPath();
  checkOutFolder(file);
  const kind = notAFile(file);
  if (kind)
    throw new UsageError(`--out ${quotePath(file)}: ${kind}, not a run file; give the path of a new file to write`);
  if (existsSync(file))
    throw new UsageError(
      `--out ${quotePath(file)}: the file already exists; choose another path, or continue it with --resume ${quotePath(file)}`,
    );
  const engine = await loadEngine(cmd.engine ?? undefined);
  const run = newRunFile(config, seed ?? randomBytes(4).readUInt32LE(0), {
    engine: engine.id,
    createdAt: new Date().toISOString(),
  });
  const say = (m: string) => io.stderr.write(`${m}\n`);
  const lock = lockRunFile(file, 'out', say);
  let pool: RunEvaluator | null = null;
  try {
    pool = await openEvaluator(cmd, run, io);
    try {
      createFileExclusive(lock.target, serializeRunFile(run));
    } catch (e) {
      const code = (e as NodeJS.ErrnoException).code;
      if (e instanceof WriteError) throw e;
      if (code === 'EEXIST')
        throw new UsageError(
          `--out ${quotePath(file)}: the file already exists; choose another path, or continue it with --resume ${quotePath(file)}`,
        );
      throw new UsageError(`--out ${quotePath(file)}: cannot write the file (${code ?? (e as Error).message})`);
    }
  } catch (e) {
    await pool?.close();
    lock.release();
    throw e;
  }
  return evolve(run, file, lock, pool, cmd, io);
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
      throw new UsageError(
        `--out ${quotePath(file)}: ${quotePath(dir)} is a file, not a folder; choose a path in a folder`,
      );
    if (st || dirname(dir) === dir) return;
  }
}

export async function resumeRun(cmd: ResumeCommand, io: Io): Promise<number> {
  const file = cmd.file;
  // The lock first: a file another process is writing is not even read (it changes under us).
  const lock = lockRunFile(file, 'resume', (m) => io.stderr.write(`${m}\n`));
  try {
    return await resumeLocked(cmd, lock, io);
  } catch (e) {
    lock.release();
    throw e;
  }
}

async function resumeLocked(cmd: ResumeCommand, lock: RunLock, io: Io): Promise<number> {
  const file = cmd.file;
  const stored = readRunFile(file, 'resume');
  // A fitness is a function of the app version too (as the farm's workers insist): another
  // version's run is never continued, and never relabelled as this one's.
  if (stored.app.name !== APP_NAME || stored.app.version !== APP_VERSION) {
    throw new UsageError(
      `--resume ${quotePath(file)}: app: the run was made by ${safeText(stored.app.name, 60)} ${safeText(stored.app.version, 60)}, this is ${APP_NAME} ${APP_VERSION}; results of two versions must not mix, so continue it with the version that made it`,
    );
  }
  const refused = (e: ResumeError) => {
    if (e.problem === 'generations')
      return new UsageError(`--generations ${cmd.generations}: ${e.message} (${quotePath(file)})`);
    const hint =
      e.problem === 'complete' && cmd.generations === null
        ? `; pass --generations N with N > ${stored.generations.length} to extend it`
        : '';
    return new UsageError(`--resume ${quotePath(file)}: ${e.message}${hint}`);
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
    throw new UsageError(`--resume ${quotePath(file)}: ${(e as Error).message}`);
  }
  let run: RunFile;
  try {
    // Rebuilds (no physics) and hash-checks every generation before anything is written.
    run = prepareResume(stored, engineId, { generations: cmd.generations });
  } catch (e) {
    throw e instanceof ResumeError ? refused(e) : e;
  }
  let pool: RunEvaluator | null = null;
  try {
    // What the run breeds from (the next elites, the best genomes) must reproduce: a consistent
    // but edited file would otherwise carry a forged result on unsimulated.
    const check = localPool(Math.min(cmd.workers ?? 2, 2), run.engine);
    try {
      await checkKeptSources(run, (task, genomes) => check.evaluate(task, genomes));
    } catch (e) {
      throw e instanceof ResumeError ? refused(e) : e;
    } finally {
      await check.close();
    }
    pool = await openEvaluator(cmd, run, io);
  } catch (e) {
    await pool?.close();
    throw e;
  }
  io.stderr.write(
    `resuming ${quotePath(file)} after generation ${run.generations.length} of ${run.config.ga.generations}\n`,
  );
  return evolve(run, file, lock, pool, cmd, io);
}

/**
 * The run file as a RunSink: rewritten atomically after every generation, and once more with how
 * the run ended. A failure to record the end is kept (`endError`) for the caller to report: the
 * last finished generation is on disk either way. Generations a farm redo sends back are not
 * written as an end (the run goes on from the generation before them).
 */
function fileSink(
  file: string,
  farm: () => { refused: RefusedWorker[]; redone: RedoneGenerations[] } | null,
  redoing: () => boolean,
): RunSink & { endError: Error | null } {
  // Refused farm workers and redone generations go into the file with the generation that follows them.
  const note = (run: RunFile) => {
    const f = farm();
    if (!f) return;
    if (f.refused.length) run.refusedWorkers = f.refused;
    if (f.redone.length) run.redone = f.redone;
  };
  return {
    endError: null,
    begin() {},
    generation(_record, run) {
      note(run);
      writeFileAtomic(file, serializeRunFile(run));
    },
    end(run) {
      if (redoing()) return;
      note(run);
      try {
        writeFileAtomic(file, serializeRunFile(run));
      } catch (e) {
        this.endError = e as Error;
      }
    },
  };
}

async function evolve(
  run: RunFile,
  file: string,
  lock: RunLock,
  pool: RunEvaluator,
  cmd: EvolveFlags,
  io: Io,
): Promise<number> {
  const { ga } = run.config;
  let progress: ProgressDisplay | null = null;
  const controller = new AbortController();
  const stop = onStopSignals(io, () => controller.abort());
  const startedAt = performance.now();
  let first = run.generations.length;
  let redo: FarmRedo | null = null;
  const sink = fileSink(
    lock.target,
    () => (pool.refusals ? { refused: pool.refusals(), redone: pool.redone?.() ?? [] } : null),
    () => redo !== null,
  );
  try {
    await pool.warmUp();
    const display = (progress = new ProgressDisplay(io.stderr, {
      live: !cmd.quiet && io.stderr.isTTY === true,
      generations: ga.generations,
      perGeneration: ga.population - eliteCount(run.config),
      firstGeneration: first,
      population: ga.population,
      runBest: run.best[0]?.fitness,
      extra: pool.describe ? () => pool.describe!() : undefined,
    }));
    const simulate = driverEvaluate(pool, controller.signal);
    for (;;) {
      redo = null;
      try {
        await runEvolution({
          run,
          // A redo is known before the driver ends the run, so the sink does not record that end.
          evaluate: (...a) =>
            simulate(...a).catch((e: unknown) => {
              if (e instanceof FarmRedo) redo = e;
              throw e;
            }),
          signal: controller.signal,
          sink,
          onProgress: (p) => display.update(p),
          onGeneration: (record) => display.generation(record),
        });
        break;
      } catch (e) {
        if (!(e instanceof FarmRedo) || stop.signal !== null) throw e;
        // Every generation from the first that used the refused worker's results is made again:
        // the same genomes up to the first forged result, so the run ends as an honest farm's.
        truncateRun(run, e.redo.from);
        first = Math.min(first, e.redo.from);
        writeFileAtomic(lock.target, serializeRunFile(run));
      }
    }
    progress.end();
    if (sink.endError)
      io.stderr.write(`could not write the finished run to ${quotePath(file)} again: ${sink.endError.message}\n`);
    io.stdout.write(summary(run, file, first, pool, (performance.now() - startedAt) / 1000));
    return 0;
  } catch (e) {
    progress?.end();
    const aborted = stop.signal !== null || (e instanceof Error && e.name === 'AbortError');
    // The driver has recorded why the run stopped and the sink has written it (the last finished generation was on disk already).
    if (sink.endError) {
      if (aborted) throw sink.endError;
      // A failed generation write has said all there is to say (the last good file is intact) in its own line.
      if (!(e instanceof WriteError))
        io.stderr.write(`could not record the stop in ${quotePath(file)}: ${sink.endError.message}\n`);
    }
    if (!aborted) throw e;
    io.stdout.write(
      `stopped after ${run.generations.length} of ${ga.generations} generations\nfile: ${quotePath(file)}\nresume: npm run headless -- --resume ${quotePath(file)}\n`,
    );
    return stop.exitCode();
  } finally {
    stop.dispose();
    await pool.close();
    lock.release();
  }
}
