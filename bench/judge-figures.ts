/**
 * The balance figures `npm run bench:evolve` adds to a row when asked (`--push-sweep`, `--stand S`,
 * `--stand-pushes`): what `npm run judge` measures of a run's best (src/core/judge/sections.ts),
 * on the bench's own worker pool, as short cells for its table. Off by default: a push sweep is
 * about 200 episodes, so a row stays cheap unless its flag is given.
 */
import { decodeGenome, type RunFile } from '../src/core/runfile/index.ts';
import { heldStand, pushedStands, pushSweep, type JudgeSimulator } from '../src/core/judge/sections.ts';
import { SWEEP_DEFAULTS } from '../src/core/judge/push-sweep.ts';
import type { EvalRecording } from '../src/sim/evaluate.ts';
import type { SimPool } from '../src/workers/pool.ts';

export interface BalanceFigureOptions {
  pushSweep: boolean;
  /** Seconds of the held stand (null: not judged). */
  stand: number | null;
  standPushes: boolean;
}

/** The table's cells: "-" where not asked. */
export interface BalanceFigures {
  /** The push sweep's weakest cell (N) and the cells that survive 250 N: "94 N, 17/32". */
  sweep: string;
  /** The held stand: "yes", or how it missed ("fell 17.3 s", "1.26 m off"). */
  stand: string;
  /** Pushed stands passed: "2/8". */
  standPushes: string;
}

export const NO_BALANCE_FIGURES: BalanceFigures = { sweep: '-', stand: '-', standPushes: '-' };

export function poolSimulator(pool: SimPool): JudgeSimulator {
  return {
    episode: async (task, genome) => (await pool.evaluate(task, [genome]))[0],
    recorded: async (task, genome) => (await pool.evaluate(task, [genome], { record: true }))[0] as EvalRecording,
  };
}

/** The asked figures of the run's best (none without a best). */
export async function balanceFigures(pool: SimPool, run: RunFile, o: BalanceFigureOptions): Promise<BalanceFigures> {
  const b = run.best[0];
  if (!b) return NO_BALANCE_FIGURES;
  const genome = decodeGenome(b.genome);
  const sim = poolSimulator(pool);
  const task = run.config.task;
  const [sweep, held, pushed] = await Promise.all([
    o.pushSweep ? pushSweep(sim, genome, task, { ...SWEEP_DEFAULTS }) : null,
    o.stand !== null ? heldStand(sim, genome, task, o.stand) : null,
    o.standPushes ? pushedStands(sim, genome, task) : null,
  ]);
  return {
    sweep: sweep ? `${sweep.weakest.newtons.toFixed(0)} N, ${sweep.cellsAt250}/${sweep.cells.length}` : '-',
    stand: held
      ? held.held
        ? 'yes'
        : held.upright
          ? `${held.distance.toFixed(2)} m off`
          : `fell ${(held.fallSeconds ?? 0).toFixed(1)} s`
      : '-',
    standPushes: pushed ? `${pushed.passed}/${pushed.of}` : '-',
  };
}
