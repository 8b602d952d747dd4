/**
 * Where a farm generation's time goes that a local pool does not spend: one run on a real
 * redis-server with real farm worker processes, every generation timed on the farm's own
 * clock (bench/farm-trace.ts), then the same run on the local pool for the generations and
 * the ratio.
 *
 *   npx tsx scripts/farm-latency.ts [--population 48] [--generations 8] [--seed 77]
 *     [--workers 2] [--threads 1] [--episode-seconds s] [--no-local] [--redis url]
 *
 * Prints each generation's submit, pickup, compute, collect and breed times and the dispatch
 * latency (pickup + collect; bench/farm-trace.ts defines them). CPU seconds of the
 * coordinator, the farm worker processes (their main threads apart) and redis-server come from
 * the processes' own accounting. Not a test: figures only; exit 1 if the generations differ.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { Redis } from 'ioredis';
import { runEvolution } from '../src/core/search/driver.ts';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { newRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { FarmEvaluator, farmRunId } from '../src/farm/coordinator.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import { driverEvaluate, type Evaluator } from '../src/workers/evaluator.ts';
import { FarmTrace, latencySummary, timingTable } from '../bench/farm-trace.ts';
import { kill, startRedis, startWorkerProcess } from './lib/processes.ts';

let engine: Engine;

const argv = process.argv.slice(2);
if (argv.includes('--help') || argv.includes('-h')) {
  console.log(`usage: npx tsx scripts/farm-latency.ts [--population 48] [--generations 8] [--seed 77]
  [--workers 2] [--threads 1] [--episode-seconds s] [--no-local] [--redis url]

One run of the default task on a redis-server (started here unless --redis names one) with
farm worker processes, each generation timed on the farm's own clock (submit, pickup,
compute, collect, breed), then the same run on the local pool (--no-local: not); exit 1 if
the generations differ.`);
  process.exit(0);
}
const arg = (name: string, dflt: number): number => {
  const i = argv.indexOf(`--${name}`);
  if (i < 0) return dflt;
  const n = Number(argv[i + 1]);
  if (!Number.isFinite(n) || n <= 0)
    throw new Error(`--${name}: expected a number > 0, got ${JSON.stringify(argv[i + 1] ?? '')}`);
  return n;
};
const population = arg('population', 48),
  generations = arg('generations', 8),
  seed = arg('seed', 77);
const farmWorkers = arg('workers', 2),
  threads = arg('threads', 1);
const episode = argv.includes('--episode-seconds') ? arg('episode-seconds', 1) : undefined;
const withLocal = !argv.includes('--no-local');
const redisArg = argv.includes('--redis') ? argv[argv.indexOf('--redis') + 1] : null;

// The default task (the CLI's: the reach preset) at a population the farm splits into several jobs per worker.
const cfg = resolveRunConfig({ task: episode ? { episodeSeconds: episode } : {}, ga: { population, generations } });
engine = await loadEngine();
const fresh = (createdAt: string, gens = generations): RunFile =>
  newRunFile({ ...cfg, ga: { ...cfg.ga, generations: gens } }, seed, { engine: engine.id, createdAt });

/** CPU seconds (user + system) of each thread of a process, from /proc: the first is the main thread. */
function threadCpu(pid: number): number[] {
  return readdirSync(`/proc/${pid}/task`)
    .sort((a, b) => Number(a) - Number(b))
    .map((t) => {
      const f = readFileSync(`/proc/${pid}/task/${t}/stat`, 'utf8');
      const parts = f.slice(f.lastIndexOf(')') + 2).split(' ');
      return (Number(parts[11]) + Number(parts[12])) / 100;
    });
}
const sum = (xs: number[]) => xs.reduce((a, b) => a + b, 0);
const selfCpu = () => {
  const u = process.cpuUsage();
  return (u.user + u.system) / 1e6;
};

async function connect(url: string, run: RunFile): Promise<FarmEvaluator> {
  const farm = await FarmEvaluator.connect({ url, run: farmRunId(run), engine: run.engine });
  while (farm.size < farmWorkers * threads) await new Promise((r) => setTimeout(r, 50));
  return farm;
}

const redis = redisArg ? null : await startRedis();
const url = redisArg ?? redis!.url;
const workers = await Promise.all(Array.from({ length: farmWorkers }, () => startWorkerProcess(url, threads)));
const probe = new Redis(url, { maxRetriesPerRequest: null });
const trace = await FarmTrace.start(probe.options.port!, probe.options.host);
const redisCpu = async () => {
  const info = await probe.info('cpu');
  return Number(/used_cpu_user:([\d.]+)/.exec(info)![1]) + Number(/used_cpu_sys:([\d.]+)/.exec(info)![1]);
};

try {
  // A warm-up generation (JIT, engine load, connections), not counted.
  const warm = fresh('warm-up', 1);
  const wf = await connect(url, warm);
  await runEvolution({ run: warm, evaluate: driverEvaluate(wf) });
  await wf.close();

  const run = fresh('farm-latency');
  const farm = await connect(url, run);
  trace.forget();
  // Main thread vs the rest (the simulation threads and V8's own) of every farm worker process.
  const before = { self: selfCpu(), workers: workers.map((w) => threadCpu(w.pid)), redis: await redisCpu() };
  const t0 = Date.now();
  await runEvolution({ run, evaluate: trace.wrap(driverEvaluate(farm)) });
  const wall = (Date.now() - t0) / 1000;
  const after = workers.map((w) => threadCpu(w.pid));
  const main = sum(after.map((a, i) => a[0] - before.workers[i][0]));
  const all = sum(after.map((a, i) => sum(a) - sum(before.workers[i])));
  const cpu = { self: selfCpu() - before.self, redis: (await redisCpu()) - before.redis };
  await farm.close();
  const rows = trace.timings();
  console.log(
    `farm: ${population} x ${generations} generations of the ${cfg.task.preset} task (${cfg.task.episodeSeconds} s episodes, endOnFall ${cfg.task.endOnFall}), seed ${seed}, ${farmWorkers} farm worker processes x ${threads} thread`,
  );
  for (const line of timingTable(rows)) console.log(line);
  console.log(`  dispatch latency (pickup + collect) per generation: ${latencySummary(rows).text}`);
  console.log(
    `  wall ${wall.toFixed(2)} s; CPU s: coordinator ${cpu.self.toFixed(2)}, farm workers ${all.toFixed(2)} (main threads ${main.toFixed(2)}), redis-server ${cpu.redis.toFixed(2)}`,
  );

  if (withLocal) {
    const pool = createNodePool(farmWorkers * threads);
    await pool.warmUp();
    await runEvolution({ run: fresh('warm-up', 1), evaluate: driverEvaluate(pool) });
    const local = fresh('farm-latency');
    const c0 = selfCpu(),
      l0 = Date.now();
    await runEvolution({ run: local, evaluate: driverEvaluate(pool) });
    const lw = (Date.now() - l0) / 1000,
      lc = selfCpu() - c0;
    await pool.close();
    const same = JSON.stringify(local.generations) === JSON.stringify(run.generations);
    console.log(
      `local pool, ${farmWorkers * threads} threads: wall ${lw.toFixed(2)} s, CPU ${lc.toFixed(2)} s; farm / local wall ${(wall / lw).toFixed(3)}; generations identical: ${same}`,
    );
    if (!same) process.exitCode = 1;
  }
} finally {
  await trace.close();
  probe.disconnect();
  await Promise.all(workers.map((w) => kill(w, 'SIGTERM')));
  await redis?.stop();
}
