/**
 * `npm run bench:evolve`: what each search strategy finds on each task, under the same budget.
 * A fixed suite, {reach, walk-thesis, walk, robust-walk} × {ga, cma-es} × seeds {1, 2, 3}, each
 * run on the same driver and worker pool as `npm run headless`, with a fixed number of evaluations
 * (the generation count follows from it: the GA's elites are not re-simulated, so it gets more
 * generations out of the same budget). Tasks are read by name from TASK_PRESETS, so a preset's
 * changes (encoding, fitness, early termination) are picked up as they land. robust-walk's
 * candidates simulate up to 70 s each (its scenarios), so it has its own small budget and the GA
 * only (TASK_BUDGETS) unless --budget or --population set one for every task, and its rows add what
 * `npm run judge` measures of the best (src/core/scenario/judging.ts): the judged episodes
 * passed and the unseen pushed episodes survived. With --push-sweep, --stand S or --stand-pushes every
 * row adds that balance figure of its best (bench/judge-figures.ts: the judge's sections on the
 * bench's pool): off by default, since a push sweep alone is about 200 episodes.
 *
 * Writes under bench/out/: evolve.csv (per run per generation: evaluations, best, mean),
 * evolve.svg (one panel per task), evolve.md (the table, for docs/results.md) and every run
 * file in runs/ (so any candidate can be replayed with `npm run headless -- --replay`). Prints
 * per run: best fitness, the gait report of the best (distance, steps, upright, flight),
 * evaluations, CPU minutes. A script, not a test: nothing here is asserted.
 * Gait report (core/fitness/gait-report.ts): distance along the start-target direction, alternating
 * steps, upright through the extra judging second (or when it fell), share of flight.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { resolveRunConfig, STRATEGY_NAMES, type RunConfig } from '../src/core/search/config.ts';
import { runEvolution } from '../src/core/search/driver.ts';
import { newRunFile, serializeRunFile, type RunFile } from '../src/core/runfile/index.ts';
import type { GaitReport } from '../src/core/fitness/gait-report.ts';
import { eliteCount } from '../src/core/search/strategies.ts';
import { PRESET_NAMES } from '../src/core/task.ts';
import { decodeGenome } from '../src/core/runfile/index.ts';
import { emptyGaitQuality } from '../src/core/fitness/gait-quality.ts';
import { judgeEpisodes, judgeProblems } from '../src/core/scenario/judging.ts';
import { evaluate, type EvalRecording } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool, defaultPoolSize } from '../src/workers/node-pool.ts';
import type { SimPool } from '../src/workers/pool.ts';
import { driverEvaluate } from '../src/workers/evaluator.ts';
import { plotSvg, type Series } from './evolve-plot.ts';
import { balanceFigures, NO_BALANCE_FIGURES, type BalanceFigureOptions, type BalanceFigures } from './judge-figures.ts';
import { judgedGaitLab, type LabSimulator } from '../src/core/gait/judged.ts';
import { labCell } from '../src/core/gait/format.ts';

let engine: Engine;

interface Options {
  tasks: string[];
  strategies: string[];
  seeds: number[];
  /** Evaluations (simulated episodes) per run. */
  budget: number;
  population: number;
  /** Overrides the presets' episode length (null: the preset's own). */
  episodeSeconds: number | null;
  /** Whether --budget / --population were given (then every task uses them, TASK_BUDGETS none). */
  budgetGiven: boolean;
  populationGiven: boolean;
  /** Judge robust-walk's best after its run (off with --quick: 30 s episodes are not a smoke test). */
  judge: boolean;
  /** The balance figures every row adds (bench/judge-figures.ts); all off by default. */
  balance: BalanceFigureOptions;
  /** Every row adds its best's gait lab figures (core/gait: npm run judge -- --gait-lab); off by default. */
  gaitLab: boolean;
  workers: number;
  out: string;
}

const DEFAULTS: Options = {
  tasks: ['reach', 'walk-thesis', 'walk', 'robust-walk'],
  strategies: ['ga', 'cma-es'],
  seeds: [1, 2, 3],
  budget: 320,
  population: 32,
  episodeSeconds: null,
  budgetGiven: false,
  populationGiven: false,
  judge: true,
  balance: { pushSweep: false, stand: null, standPushes: false },
  gaitLab: false,
  workers: defaultPoolSize(),
  out: 'bench/out',
};
/**
 * A task's own budget and population where the flags set none, and the strategies it runs:
 * robust-walk's candidates simulate up to 70 s each (30 s pushed, 20 s uphill, 20 s over bumps),
 * 7 times the others' 10 s, so 16 evaluations at population 8 (8, then 6 new a generation beside
 * the elites), and the GA only: the preset starts from a walker (ga.init), which CMA-ES does not
 * take, and from random genomes nothing walks within such a budget (the preset's note: 80
 * generations of 24 gave 0.038).
 */
const TASK_BUDGETS: Readonly<Record<string, { budget: number; population: number; strategies?: readonly string[] }>> = {
  'robust-walk': { budget: 16, population: 8, strategies: ['ga'] },
};
/** Push seeds the bench judges robust-walk's best on: none of the preset's (1-4) nor the judge's default (101-103). */
const BENCH_PUSH_SEEDS = [201, 202, 203, 204, 205];

/** --quick: the whole suite in a few minutes, to check the script, not to compare strategies. */
const QUICK: Partial<Options> = { budget: 24, population: 8, episodeSeconds: 2 };

const HELP = `Usage: npm run bench:evolve -- [flags]

Runs {tasks} x {strategies} x {seeds} with a fixed budget of evaluations per run and writes
bench/out/evolve.csv, evolve.svg, evolve.md and runs/*.json.

  --tasks a,b         task presets (default: ${DEFAULTS.tasks.join(',')}; known: ${PRESET_NAMES.join(', ')})
  --strategies a,b    search strategies (default: ${DEFAULTS.strategies.join(',')})
  --seeds 1,2,3       seeds (default: ${DEFAULTS.seeds.join(',')})
  --budget n          evaluations per run, every task (default: ${DEFAULTS.budget}; ${Object.entries(TASK_BUDGETS)
    .map(([t, b]) => `${t} ${b.budget}`)
    .join(', ')})
  --population n      candidates per generation, every task (default: ${DEFAULTS.population}; ${Object.entries(
    TASK_BUDGETS,
  )
    .map(([t, b]) => `${t} ${b.population}`)
    .join(', ')})
  --episode-seconds s override the presets' episode length (default: the preset's)
  --workers n         simulation worker threads (default: ${DEFAULTS.workers})
  --push-sweep        every row adds its best's push sweep (npm run judge -- --push-sweep: the weakest
                      of 8 directions x 4 phases, N, and the cells that survive 250 N); ~200 episodes a row
  --stand s           every row adds whether its best holds a stand of s seconds (npm run judge -- --stand)
  --stand-pushes      every row adds its best's pushed stands passed (npm run judge -- --stand-pushes)
  --gait-lab          every row adds its best's gait lab figures on 30 s flat (npm run judge -- --gait-lab: speed,
                      cadence, step length, RMS of hip / knee / ankle from the human means, cost of transport)
  --out dir           output directory (default: ${DEFAULTS.out})
  --quick             budget ${QUICK.budget}, population ${QUICK.population}, ${QUICK.episodeSeconds} s episodes (a scenario's own length kept), no judging: a smoke run of the suite
`;

class UsageError extends Error {}

function parseArgs(argv: readonly string[]): Options | null {
  const o: Options = { ...DEFAULTS, balance: { ...DEFAULTS.balance } };
  const given = new Set<string>();
  const int = (flag: string, v: string, min: number) => {
    const n = Number(v);
    if (!Number.isSafeInteger(n) || n < min)
      throw new UsageError(`${flag}: expected a whole number >= ${min}, got ${JSON.stringify(v)}`);
    return n;
  };
  const list = (flag: string, v: string, known: readonly string[]) => {
    const xs = v
      .split(',')
      .map((x) => x.trim())
      .filter(Boolean);
    const bad = xs.filter((x) => !known.includes(x));
    if (!xs.length || bad.length)
      throw new UsageError(`${flag}: unknown ${bad.join(', ') || '(empty)'} (known: ${known.join(', ')})`);
    return xs;
  };
  for (let i = 0; i < argv.length; i++) {
    const flag = argv[i];
    if (flag === '--help' || flag === '-h') return null;
    if (flag === '--quick') {
      given.add('quick');
      continue;
    }
    if (flag === '--gait-lab') {
      o.gaitLab = true;
      continue;
    }
    if (flag === '--push-sweep' || flag === '--stand-pushes') {
      if (flag === '--push-sweep') o.balance.pushSweep = true;
      else o.balance.standPushes = true;
      continue;
    }
    const v = argv[++i];
    if (v === undefined) throw new UsageError(`${flag} needs a value (see --help)`);
    given.add(flag);
    switch (flag) {
      case '--tasks':
        o.tasks = list(flag, v, PRESET_NAMES);
        break;
      case '--strategies':
        o.strategies = list(flag, v, STRATEGY_NAMES);
        break;
      case '--seeds':
        o.seeds = v.split(',').map((s) => int(flag, s, 0));
        break;
      case '--budget':
        o.budget = int(flag, v, 2);
        break;
      case '--population':
        o.population = int(flag, v, 2);
        break;
      case '--episode-seconds': {
        const s = Number(v);
        if (!(s > 0)) throw new UsageError(`--episode-seconds: expected a number > 0, got ${JSON.stringify(v)}`);
        o.episodeSeconds = s;
        break;
      }
      case '--workers':
        o.workers = int(flag, v, 1);
        break;
      case '--stand': {
        const s = Number(v);
        if (!(s >= 0.25 && s <= 120))
          throw new UsageError(`--stand: expected seconds from 0.25 to 120, got ${JSON.stringify(v)}`);
        o.balance.stand = s;
        break;
      }
      case '--out':
        o.out = v;
        break;
      default:
        throw new UsageError(`unknown flag ${flag} (see --help)`);
    }
  }
  o.budgetGiven = given.has('--budget');
  o.populationGiven = given.has('--population');
  if (given.has('quick')) {
    o.judge = false;
    if (!given.has('--budget')) o.budget = QUICK.budget!;
    if (!given.has('--population')) o.population = QUICK.population!;
    if (!given.has('--episode-seconds')) o.episodeSeconds = QUICK.episodeSeconds!;
  }
  for (const t of o.tasks) {
    const { budget, population } = taskBudget(o, t);
    if (budget < population)
      throw new UsageError(
        `--budget ${budget}: must be at least the population (${population}) of ${t}, one generation`,
      );
  }
  return o;
}

/** A task's budget and population: the flags' when given (or --quick), else TASK_BUDGETS', else the suite's. */
function taskBudget(o: Options, task: string): { budget: number; population: number } {
  const own = TASK_BUDGETS[task];
  return {
    budget: o.budgetGiven || !own ? o.budget : own.budget,
    population: o.populationGiven || !own ? o.population : own.population,
  };
}

/** The run config of one suite entry: generations are what the budget pays for. */
function suiteConfig(o: Options, task: string, strategy: string): RunConfig {
  const { budget, population } = taskBudget(o, task);
  const overrides = (generations: number) => ({
    task: { preset: task, ...(o.episodeSeconds !== null ? { episodeSeconds: o.episodeSeconds } : {}) },
    ga: { strategy, population, generations },
  });
  const probe = resolveRunConfig(overrides(1));
  const P = population,
    E = eliteCount(probe);
  // Generation 0 simulates P episodes, each later one P - E (elites are reused).
  const generations = 1 + Math.floor((budget - P) / (P - E));
  return resolveRunConfig(overrides(generations));
}

/**
 * The gait report of the run's best candidate: every generation records its best's report
 * (GenerationRecord.bestGait), and the run's best is one generation's best.
 */
function gaitReportOfBest(run: RunFile): GaitReport | null {
  const b = run.best[0];
  const g = b ? run.generations[b.generation] : undefined;
  return g && g.stats.bestIndex === b!.candidate ? (g.bestGait ?? null) : null;
}

interface RunRow {
  task: string;
  strategy: string;
  seed: number;
  best: number;
  gait: GaitReport | null;
  generations: number;
  evaluations: number;
  cpuMinutes: number;
  wallMinutes: number;
  /** robust-walk: the judged episodes the best passed, and the unseen pushed ones it survived ("-" for other tasks). */
  judged: string;
  pushes: string;
  /** The asked balance figures of the best ("-" where not asked). */
  balance: BalanceFigures;
  /** The best's gait lab figures (core/gait/format.ts labCell; "-" when not asked). */
  gaitLab: string;
}

/**
 * The best of a robust-walk run judged as `npm run judge` does, on BENCH_PUSH_SEEDS: "passed/all"
 * episodes and "survived/pushed" (main thread, after the run: its minutes are not the run's).
 */
function judgeBest(run: RunFile): { judged: string; pushes: string } {
  const b = run.best[0];
  if (!b) return { judged: '-', pushes: '-' };
  const genome = decodeGenome(b.genome);
  let passed = 0,
    all = 0,
    survived = 0,
    pushed = 0;
  for (const e of judgeEpisodes(run.config.task, BENCH_PUSH_SEEDS)) {
    const r = evaluate(genome, e.task, engine);
    all++;
    if (judgeProblems(e.kind, r.gait, r.quality ?? emptyGaitQuality()).length === 0) passed++;
    if (e.kind === 'pushed') {
      pushed++;
      if (r.gait.upright) survived++;
    }
  }
  return { judged: `${passed}/${all}`, pushes: `${survived}/${pushed}` };
}

/** Recordings from the bench's pool, for the gait lab. */
function labSimulator(pool: SimPool): LabSimulator {
  return {
    recorded: async (task, genome) => (await pool.evaluate(task, [genome], { record: true }))[0] as EvalRecording,
  };
}

const COLUMNS = [
  'task',
  'strategy',
  'seed',
  'best',
  'distance (m)',
  'steps',
  'upright',
  'flight',
  'generations',
  'evaluations',
  'CPU min',
  'wall min',
  'judged',
  'unseen pushes',
  'push sweep',
  'stand held',
  'pushed stands',
  'gait lab',
];

function cells(r: RunRow): string[] {
  const g = r.gait;
  return [
    r.task,
    r.strategy,
    String(r.seed),
    r.best.toFixed(4),
    g ? g.distance.toFixed(2) : '-',
    g ? String(g.steps) : '-',
    g ? (g.upright ? 'yes' : `fell ${(g.fallSeconds ?? g.seconds).toFixed(2)} s`) : '-',
    g ? `${(g.flight * 100).toFixed(1)} %` : '-',
    String(r.generations),
    String(r.evaluations),
    r.cpuMinutes.toFixed(2),
    r.wallMinutes.toFixed(2),
    r.judged,
    r.pushes,
    r.balance.sweep,
    r.balance.stand,
    r.balance.standPushes,
    r.gaitLab,
  ];
}

function textTable(rows: readonly RunRow[]): string {
  const all = [COLUMNS, ...rows.map(cells)];
  const w = COLUMNS.map((_, j) => Math.max(...all.map((r) => r[j].length)));
  return all.map((r) => r.map((c, j) => (j < 2 ? c.padEnd(w[j]) : c.padStart(w[j]))).join('  ')).join('\n') + '\n';
}

function markdownTable(rows: readonly RunRow[]): string {
  return (
    [
      `| ${COLUMNS.join(' | ')} |`,
      `|${COLUMNS.map((_, j) => (j < 2 ? '---' : '---:')).join('|')}|`,
      ...rows.map((r) => `| ${cells(r).join(' | ')} |`),
    ].join('\n') + '\n'
  );
}

async function main(argv: readonly string[]): Promise<number> {
  let o: Options | null;
  try {
    o = parseArgs(argv);
  } catch (e) {
    if (!(e instanceof UsageError)) throw e;
    process.stderr.write(`error: ${e.message}\n`);
    return 2;
  }
  if (!o) {
    process.stdout.write(HELP);
    return 0;
  }
  const runsDir = join(o.out, 'runs');
  mkdirSync(runsDir, { recursive: true });
  engine = await loadEngine();
  const pool = createNodePool(o.workers);
  const rows: RunRow[] = [];
  const series: Series[] = [];
  const csv = ['task,strategy,seed,generation,evaluations,best,mean'];
  try {
    await pool.warmUp();
    const budgets = o.tasks
      .map((t) => {
        const b = taskBudget(o, t);
        return `${t} ${b.budget} at population ${b.population}`;
      })
      .join(', ');
    process.stderr.write(
      `bench:evolve: ${o.tasks.length} tasks x ${o.strategies.length} strategies x ${o.seeds.length} seeds, evaluations per run: ${budgets}; ${o.workers} workers\n`,
    );
    for (const task of o.tasks) {
      for (const strategy of o.strategies.filter((x) => TASK_BUDGETS[task]?.strategies?.includes(x) ?? true)) {
        for (const seed of o.seeds) {
          const config = suiteConfig(o, task, strategy);
          const run = newRunFile(config, seed, { engine: engine.id, createdAt: new Date().toISOString() });
          const s: Series = { task, strategy, seed, points: [] };
          let evaluations = 0;
          const cpu0 = process.cpuUsage(),
            wall0 = performance.now();
          await runEvolution({
            run,
            evaluate: driverEvaluate(pool),
            onGeneration: (rec) => {
              evaluations += rec.evaluated;
              s.points.push({ evaluations, best: rec.stats.best, mean: rec.stats.mean });
              csv.push(`${task},${strategy},${seed},${rec.index},${evaluations},${rec.stats.best},${rec.stats.mean}`);
              process.stderr.write(
                `  ${task} ${strategy} seed ${seed}: generation ${rec.index + 1}/${config.ga.generations} best ${rec.stats.best.toFixed(4)} mean ${rec.stats.mean.toFixed(4)}\n`,
              );
            },
          });
          const cpu = process.cpuUsage(cpu0);
          const file = join(runsDir, `${task}-${strategy}-${seed}.json`);
          writeFileSync(file, serializeRunFile(run));
          series.push(s);
          rows.push({
            task,
            strategy,
            seed,
            best: run.best[0]?.fitness ?? 0,
            gait: gaitReportOfBest(run),
            generations: run.generations.length,
            evaluations,
            // Process CPU time: the pool's worker threads are part of this process.
            cpuMinutes: (cpu.user + cpu.system) / 60e6,
            wallMinutes: (performance.now() - wall0) / 60e3,
            ...(task === 'robust-walk' && o.judge ? judgeBest(run) : { judged: '-', pushes: '-' }),
            balance:
              o.balance.pushSweep || o.balance.stand !== null || o.balance.standPushes
                ? await balanceFigures(pool, run, o.balance)
                : NO_BALANCE_FIGURES,
            gaitLab:
              o.gaitLab && run.best[0]
                ? labCell(await judgedGaitLab(labSimulator(pool), decodeGenome(run.best[0].genome), run.config.task))
                : '-',
          });
          process.stderr.write(`done ${task} ${strategy} seed ${seed}: best ${rows[rows.length - 1].best} (${file})\n`);
        }
      }
    }
  } finally {
    await pool.close();
  }
  writeFileSync(join(o.out, 'evolve.csv'), csv.join('\n') + '\n');
  const sizes = [
    ...new Set(
      o.tasks.map((t) => {
        const b = taskBudget(o, t);
        return `${b.budget} evaluations at population ${b.population}`;
      }),
    ),
  ];
  writeFileSync(
    join(o.out, 'evolve.svg'),
    plotSvg(series, `best (solid) and mean (dashed) fitness per generation, ${sizes.join(' or ')} per run`),
  );
  writeFileSync(join(o.out, 'evolve.md'), markdownTable(rows));
  process.stdout.write(textTable(rows));
  process.stdout.write(
    `wrote ${join(o.out, 'evolve.csv')}, evolve.svg, evolve.md and ${rows.length} run files in ${runsDir}\n`,
  );
  return 0;
}

process.exitCode = await main(process.argv.slice(2));
