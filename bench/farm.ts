/**
 * `npm run bench farm [overhead|kill|throughput]`: the evaluation farm on a real redis-server
 * (started here on a free port, stopped by pid) with real farm worker processes.
 *
 * - overhead [generations] [pairs]: the same run of the default task (the reach preset: 10 s
 *   episodes that end at a fall), 48 candidates for 32 generations (over 30 s on a quiet 2-core
 *   machine), on the local pool (2 threads) and on the farm (2 worker processes of 1 thread
 *   each), wall time of runEvolution after warm-up, alternating, medians; the generations must
 *   be identical. Every farm generation is timed on Redis's clock (farm-trace.ts): its
 *   dispatch latency (genomes ready -> first job active, plus last job completed -> results
 *   back). Targets: dispatch latency <= 20 ms per generation, farm / local <= 1.05.
 * - kill: a long farm run; 10 times, kill -9 the worker processing a job and time until that
 *   job is active again on another worker; count jobs lost (never completed) and duplicated
 *   (completed twice); the recorded generations must equal a local run's. Target: <= 6 s.
 * - throughput: what Redis and one coordinator can carry without physics: jobs/s through a
 *   worker that answers at once, per-job cost, and bytes per generation: the scaling model.
 */
import { emptyGaitReport } from '../src/core/fitness/gait-report.ts';
import { hostname } from 'node:os';
import { Queue, QueueEvents, Worker } from 'bullmq';
import { Redis } from 'ioredis';
import { runEvolution } from '../src/core/search/driver.ts';
import { resolveRunConfig, type RunConfig } from '../src/core/search/config.ts';
import { genomeLength } from '../src/core/control/encodings.ts';
import { newRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { FarmEvaluator, farmRunId } from '../src/farm/coordinator.ts';
import { encodeResult, QUEUE } from '../src/farm/protocol.ts';
import { APP_NAME, APP_VERSION } from '../src/core/version.ts';
import { LOCK_DURATION_MS, STALLED_INTERVAL_MS } from '../src/farm/worker.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import { driverEvaluate } from '../src/workers/evaluator.ts';
import {
  kill,
  startRedis,
  startWorkerProcess,
  type FarmWorkerProcess,
  type RedisServer,
} from '../scripts/lib/processes.ts';
import { median, now } from './stats.ts';
import { FarmTrace, latencySummary, type GenerationTiming } from './farm-trace.ts';

let engine: Engine;

const print = (s: string) => console.log(s);

function config(population: number, generations: number, episodeSeconds: number): RunConfig {
  return resolveRunConfig({ task: { episodeSeconds, encoding: { name: 'torque' } }, ga: { population, generations } });
}

function freshRun(cfg: RunConfig, seed: number): RunFile {
  return newRunFile(cfg, seed, { engine: engine.id, createdAt: '2026-01-01T00:00:00.000Z' });
}

async function farmWith(redis: RedisServer, run: RunFile, slots: number): Promise<FarmEvaluator> {
  const farm = await FarmEvaluator.connect({ url: redis.url, run: farmRunId(run), engine: run.engine, tickMs: 200 });
  while (farm.size < slots) await new Promise((r) => setTimeout(r, 100));
  return farm;
}

/** A count from the command line after the section's name (npm run bench farm overhead 32 3), or the default. */
function argCount(index: number, dflt: number): number {
  const raw = process.argv[4 + index];
  if (raw === undefined) return dflt;
  const n = Number(raw);
  if (!Number.isSafeInteger(n) || n < 1)
    throw new Error(
      `npm run bench farm overhead [generations] [pairs]: expected whole numbers >= 1, got ${JSON.stringify(raw)}`,
    );
  return n;
}

async function benchOverhead(redis: RedisServer): Promise<void> {
  const generations = argCount(0, 32),
    pairs = argCount(1, 3);
  // The CLI's default task, episodes ending at a fall: what a run spends per generation.
  const cfg = resolveRunConfig({ task: {}, ga: { population: 48, generations } });
  const seed = 77;
  const pool = createNodePool(2);
  await pool.warmUp();
  const workers = await Promise.all([startWorkerProcess(redis.url, 1), startWorkerProcess(redis.url, 1)]);
  const local: number[] = [],
    farm: number[] = [];
  const timings: GenerationTiming[] = [];
  const trace = await FarmTrace.start(redis.port);
  let coordinatorCpu = 0;
  let same = true;
  let reference: string | null = null;
  try {
    // Pair 0 warms both paths up (JIT, engine load, Redis connections) and is not counted.
    for (let rep = 0; rep <= pairs; rep++) {
      for (const kind of rep % 2 ? ['farm', 'local'] : ['local', 'farm']) {
        const run = freshRun(rep ? cfg : { ...cfg, ga: { ...cfg.ga, generations: 2 } }, seed);
        const f = kind === 'farm' ? await farmWith(redis, { ...run, createdAt: `rep ${rep}` }, 2) : null;
        trace.forget();
        const cpu0 = process.cpuUsage();
        const t0 = now();
        await runEvolution({ run, evaluate: f ? trace.wrap(driverEvaluate(f)) : driverEvaluate(pool) });
        if (rep > 0) (f ? farm : local).push((now() - t0) / 1000);
        if (rep > 0 && f) {
          timings.push(...trace.timings());
          const c = process.cpuUsage(cpu0);
          coordinatorCpu += (c.user + c.system) / 1e6;
        }
        await f?.close();
        if (!rep) continue;
        const text = JSON.stringify(run.generations);
        reference ??= text;
        same &&= text === reference;
      }
    }
  } finally {
    await trace.close();
    await pool.close();
    await Promise.all(workers.map((w) => kill(w, 'SIGTERM')));
  }
  const l = median(local),
    fm = median(farm);
  const best = Math.min(...farm) / Math.min(...local);
  print(
    `overhead: the ${cfg.task.preset} task, ${cfg.ga.population} x ${cfg.ga.generations} generations, ${cfg.task.episodeSeconds} s episodes ending at a fall, ${pairs} alternating pairs`,
  );
  print(`  local pool, 2 threads:          ${local.map((x) => x.toFixed(2)).join(' ')} s (median ${l.toFixed(2)})`);
  print(`  farm, 2 processes x 1 thread:   ${farm.map((x) => x.toFixed(2)).join(' ')} s (median ${fm.toFixed(2)})`);
  print(
    `  farm / local: medians ${(fm / l).toFixed(3)} (${((fm / l - 1) * 100).toFixed(1)} %), fastest runs ${best.toFixed(3)} (${((best - 1) * 100).toFixed(1)} %); generations identical in every run: ${same}`,
  );
  print(
    `  farm dispatch latency per generation: ${latencySummary(timings).text}; coordinator CPU ${((coordinatorCpu * 1000) / timings.length).toFixed(1)} ms per generation`,
  );
}

async function benchKill(redis: RedisServer, kills = 10): Promise<void> {
  const cfg = config(16, 1000, 2);
  const seed = 5;
  const run = freshRun(cfg, seed);
  const workers: FarmWorkerProcess[] = await Promise.all([
    startWorkerProcess(redis.url, 1),
    startWorkerProcess(redis.url, 1),
  ]);
  const conn = { host: '127.0.0.1', port: redis.port };
  const queue = new Queue(QUEUE, { connection: conn });
  const events = new QueueEvents(QUEUE, { connection: conn });
  await events.waitUntilReady();
  const completions = new Map<string, number>();
  events.on('completed', ({ jobId }) => completions.set(jobId, (completions.get(jobId) ?? 0) + 1));
  const activeWaiters = new Map<string, (t: number) => void>();
  let onActive: ((jobId: string) => void) | null = null;
  events.on('active', ({ jobId }) => {
    activeWaiters.get(jobId)?.(now());
    onActive?.(jobId);
  });
  const farm = await farmWith(redis, run, 2);
  const controller = new AbortController();
  const evolution = runEvolution({
    run,
    evaluate: driverEvaluate(farm, controller.signal),
    signal: controller.signal,
  }).catch((e) => {
    if ((e as Error).name !== 'AbortError') throw e;
  });
  const delays: number[] = [];
  try {
    for (let k = 0; k < kills; k++) {
      const jobId = await new Promise<string>((resolve) => {
        onActive = resolve;
      });
      onActive = null;
      const job = await queue.getJob(jobId);
      const pid = Number(job?.processedBy?.split(':').pop());
      const victim = workers.find((w) => w.pid === pid);
      if (!victim) {
        k--;
        continue;
      }
      const again = new Promise<number>((resolve) => activeWaiters.set(jobId, resolve));
      const t0 = now();
      await kill(victim);
      workers.splice(workers.indexOf(victim), 1);
      // A replacement joins while the killed job waits out its lock.
      workers.push(await startWorkerProcess(redis.url, 1));
      delays.push(((await again) - t0) / 1000);
      activeWaiters.delete(jobId);
    }
    // Let the generation in flight finish, then stop.
    const recorded = run.generations.length;
    while (run.generations.length === recorded) await new Promise((r) => setTimeout(r, 50));
    controller.abort();
    await evolution;
  } finally {
    await farm.close();
    await Promise.all(workers.map((w) => kill(w, 'SIGTERM')));
    await events.close();
    await queue.close();
  }
  const duplicated = [...completions.values()].filter((n) => n > 1).length;
  const gens = run.generations.length;
  const pool = createNodePool(2);
  const local = freshRun({ ...cfg, ga: { ...cfg.ga, generations: gens } }, seed);
  await runEvolution({ run: local, evaluate: driverEvaluate(pool) });
  await pool.close();
  const same = JSON.stringify(local.generations) === JSON.stringify(run.generations);
  print(
    `kill -9 of the worker holding a job, ${delays.length} times (lockDuration ${LOCK_DURATION_MS} ms, stalledInterval ${STALLED_INTERVAL_MS} ms):`,
  );
  print(
    `  kill -> job active again: ${delays.map((d) => d.toFixed(2)).join(' ')} s (max ${Math.max(...delays).toFixed(2)}, median ${median(delays).toFixed(2)})`,
  );
  print(
    `  ${gens} generations recorded: identical to a local run: ${same}; 0 lost (every generation complete); duplicated completions: ${duplicated}`,
  );
}

async function benchThroughput(redis: RedisServer): Promise<void> {
  const cfg = config(2000, 1, 2);
  const floats = genomeLength(cfg.task);
  const run = freshRun(cfg, 1);
  // A stand-in worker that answers at once: only the queue's own cost is left.
  const answer = encodeResult({
    fitness: 0.5,
    terms: {},
    steps: 120,
    stateHash: '0123456789abcdef',
    flags: { nonFinite: false, outOfArena: false },
    gait: emptyGaitReport(),
  });
  const worker = new Worker(
    QUEUE,
    async (job) => ({
      v: 1,
      chunkHash: job.data.chunkHash,
      worker: `${hostname()}:bench`,
      results: Array.from({ length: job.data.count }, () => answer),
    }),
    { connection: { host: '127.0.0.1', port: redis.port }, concurrency: 64 },
  );
  const client = new Redis(redis.port, '127.0.0.1');
  await client.set(
    'ragdoll-ga:worker:bench',
    JSON.stringify({ host: 'bench', pid: 1, slots: 500, app: `${APP_NAME}@${APP_VERSION}`, engines: [engine.id] }),
    'EX',
    600,
  );
  const farm = await farmWith(redis, run, 500);
  const genomes = Array.from({ length: 2000 }, (_, i) => new Float32Array(floats).fill(i / 4000));
  const cpu0 = process.cpuUsage();
  const t0 = now();
  await farm.evaluate(cfg.task, genomes, { at: { generation: 0, island: 0 } });
  const seconds = (now() - t0) / 1000;
  const cpu = process.cpuUsage(cpu0);
  await farm.close();
  await worker.close();
  const jobs = 2000; // 500 slots x 4 chunks per slot -> one genome per job
  const info = await client.info('commandstats');
  client.disconnect();
  const redisUsec = [...info.matchAll(/usec=(\d+)/g)].reduce((s, m) => s + Number(m[1]), 0);
  print(
    `throughput: ${jobs} one-genome jobs through Redis with an instant worker: ${(jobs / seconds).toFixed(0)} jobs/s, ${((seconds * 1000) / jobs).toFixed(2)} ms wall per job`,
  );
  print(
    `  coordinator + in-process worker CPU ${((cpu.user + cpu.system) / 1000 / jobs).toFixed(2)} ms per job; redis-server CPU ${(redisUsec / 1000 / jobs).toFixed(2)} ms per job`,
  );
  print(
    `  bytes per generation: genomes ${floats * 4} B each (default task, ${cfg.task.episodeSeconds} s episodes), job data ~${JSON.stringify({ task: cfg.task }).length + 300} B per job, one result ~${JSON.stringify(answer).length} B per genome`,
  );
}

export async function benchFarm(which?: string): Promise<void> {
  engine = await loadEngine();
  const redis = await startRedis();
  try {
    if (!which || which === 'overhead') await benchOverhead(redis);
    if (!which || which === 'kill') await benchKill(redis);
    if (!which || which === 'throughput') await benchThroughput(redis);
  } finally {
    await redis.stop();
  }
}
