/**
 * Where a run's episodes are simulated: the local pool (--workers, capped), or a farm on Redis
 * (--farm) with a one-thread local pool that re-simulates the results the run keeps and a share
 * of the rest (farm/trust.ts). Opened before the run file is created, so a bad URL, a wrong
 * password or an unreachable Redis leaves nothing behind.
 */
import { availableParallelism } from 'node:os';
import { randomBytes } from 'node:crypto';
import type { RedoneGenerations, RefusedWorker, RunFile } from '../core/runfile/index.ts';
import { safeLine } from '../core/text.ts';
import { createNodePool } from '../workers/node-pool.ts';
import type { Evaluator } from '../workers/evaluator.ts';
import type { SimPool } from '../workers/pool.ts';
import { FarmUrlError } from '../farm/connection.ts';
import { FarmError, FarmEvaluator, farmRunId } from '../farm/coordinator.ts';
import { FarmRedo, keptResults } from '../farm/trust.ts';
import { DEFAULT_VERIFY_SHARE } from '../farm/verify.ts';
import { UsageError, type RunCommand } from './args.ts';
import type { Io } from './signals.ts';

export interface RunEvaluator extends Evaluator {
  /** Farm only: machines and workers, for the progress line. */
  describe?(): string;
  /** Farm only: workers refused and generations redone in this run. */
  refusals?(): RefusedWorker[];
  redone?(): RedoneGenerations[];
  /** Farm only: results re-simulated to check the workers, and their physics steps. */
  readonly verified?: number;
  readonly verifiedSteps?: number;
}

/** More threads than this per core only add memory and switching (each holds an engine). */
export const THREADS_PER_CORE = 4;

/** --workers as it will be used: at most the population (more threads would have nothing to do) and THREADS_PER_CORE per core. */
export function workerCount(asked: number | null, population: number, say: (line: string) => void): number {
  const cores = availableParallelism();
  const cap = Math.max(1, Math.min(population, THREADS_PER_CORE * cores));
  const n = asked ?? Math.min(cores, cap);
  if (n <= cap) return n;
  say(
    `--workers ${n}: using ${cap} (${cap === population ? `the population is ${population}` : `${THREADS_PER_CORE} per core on ${cores} cores`}; more threads would only wait)`,
  );
  return cap;
}

export function localPool(size: number, engine: string): SimPool {
  return createNodePool(size, { engine });
}

export async function openEvaluator(
  cmd: Pick<RunCommand, 'workers' | 'farm' | 'farmChunk' | 'verifyShare' | 'farmStall'>,
  run: RunFile,
  io: Io,
): Promise<RunEvaluator> {
  if (cmd.farm === null) {
    const n = workerCount(cmd.workers, run.config.ga.population, (m) => io.stderr.write(`${m}\n`));
    return localPool(n, run.engine);
  }
  return connectFarm(cmd.farm, cmd, run, (m) => io.stderr.write(`${safeLine(m)}\n`));
}

/**
 * The farm, with a one-thread local pool on the run's engine build that re-simulates the kept
 * results and the share of the rest that --verify-share asks for; closed with the farm.
 */
async function connectFarm(
  url: string,
  cmd: Pick<RunCommand, 'farmChunk' | 'verifyShare' | 'farmStall'>,
  run: RunFile,
  onStatus: (message: string) => void,
): Promise<RunEvaluator> {
  const share = cmd.verifyShare ?? DEFAULT_VERIFY_SHARE;
  const local = share > 0 ? localPool(1, run.engine) : null;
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
      // `run` is the one the driver updates in place: the kept results follow its generations.
      kept: local ? (generation, fitness) => keptResults(run, generation, fitness) : undefined,
      refused: run.refusedWorkers,
      redone: run.redone,
      stallMs: cmd.farmStall !== null ? cmd.farmStall * 1000 : undefined,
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
    redone: () => farm.redone(),
    get verified() {
      return farm.verified;
    },
    get verifiedSteps() {
      return farm.verifiedSteps;
    },
  };
}

export { FarmRedo };
