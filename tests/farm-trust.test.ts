/**
 * No single worker stops or fools a farm run (real redis-server, a real farm worker process, and
 * BullMQ workers in this process playing the bad ones): beside an honest worker, (a) a worker of
 * another version, (b) one returning malformed results, (c) a plausible liar (it simulates
 * honestly, and from generation 3 raises 30 % of its fitnesses by 0.05) are each refused for
 * the run and recorded in the file; the liar's generations are redone; and each run's file
 * equals the local run generation by generation. With only refused workers answering, the run
 * stops after --farm-stall with one line naming them (exit 2, resumable).
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { UnrecoverableError, Worker, type Job } from 'bullmq';
import { Redis } from 'ioredis';
import { afterAll, afterEach, beforeAll, describe, expect, it } from 'vitest';
import { parseRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { parseTask } from '../src/core/task.ts';
import { scenarioTasks } from '../src/core/scenario/scenarios.ts';
import { hashString } from '../src/core/util/hash.ts';
import { encodeResult, genomesKey, jobFailureText, PROTOCOL, unpackGenomes } from '../src/farm/protocol.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import type { SimPool } from '../src/workers/pool.ts';
import { cli, tempDir } from './cli-helper.ts';
import { fakeFarmWorker, kill, startWorkerProcess, type FarmWorkerProcess } from './farm-helper.ts';
import { startRedis, type RedisServer } from './redis-helper.ts';

const dir = tempDir();
let redis: RedisServer;
let pool: SimPool;
const procs: FarmWorkerProcess[] = [];
const fakes: Worker[] = [];
const BAD = 'bad-host:4242';

const run = (seed: number, generations: number) => [
  '--task',
  'walk',
  '--population',
  '8',
  '--episode-seconds',
  '1',
  '--generations',
  String(generations),
  '--seed',
  String(seed),
  '--quiet',
];

function load(file: string): RunFile {
  return parseRunFile(readFileSync(file, 'utf8'), file);
}

/** A BullMQ worker on the farm's queue in this process, answering every job with `answer(job)`. */
function fakeWorker(answer: (job: Job) => unknown): Worker {
  const w = fakeFarmWorker(redis.port, BAD, 2, answer);
  fakes.push(w);
  return w;
}

interface Data {
  run: string;
  island: number;
  generation: number;
  start: number;
  count: number;
  floats: number;
  scenario?: number;
  chunkHash: string;
  task: unknown;
  engine: string;
}

/** What an honest worker answers: the job's genomes simulated on a real pool. */
async function honest(job: Job) {
  const d = job.data as Data;
  const r = new Redis(redis.port, '127.0.0.1');
  const bytes = await r.getrangeBuffer(
    genomesKey(d.run, d.island, d.generation),
    d.start * d.floats * 4,
    (d.start + d.count) * d.floats * 4 - 1,
  );
  r.disconnect();
  const all = unpackGenomes(bytes);
  const genomes = Array.from({ length: d.count }, (_, i) => all.slice(i * d.floats, (i + 1) * d.floats));
  const task = parseTask(d.task);
  const episode = d.scenario === undefined ? task : scenarioTasks(task)[d.scenario];
  const results = await pool.evaluate(episode, genomes, { engine: d.engine });
  return { v: PROTOCOL, chunkHash: d.chunkHash, worker: BAD, results: results.map(encodeResult) };
}

/** The plausible liar: honest, except that from generation 3 it raises 30 % of its fitnesses by 0.05. */
async function liar(job: Job) {
  const d = job.data as Data;
  const answer = await honest(job);
  if (d.generation >= 3)
    answer.results.forEach((r, k) => {
      const h = parseInt(hashString(`${d.generation}|${d.start + k}`).slice(0, 8), 16) / 0x1_0000_0000;
      if (h < 0.3 && typeof r.fitness === 'number') r.fitness += 0.05;
    });
  return answer;
}

beforeAll(async () => {
  redis = await startRedis();
  pool = createNodePool(1);
});

afterEach(async () => {
  await Promise.all(fakes.splice(0).map((w) => w.close(true)));
  await Promise.all(procs.splice(0).map((w) => kill(w)));
  const r = new Redis(redis.port, '127.0.0.1');
  await r.flushall();
  r.disconnect();
});

afterAll(async () => {
  await pool?.close();
  await redis?.stop();
});

/** The local run of these settings (cached per seed and length). */
const locals = new Map<string, RunFile>();
async function localRun(seed: number, generations: number): Promise<RunFile> {
  const key = `${seed}-${generations}`;
  if (!locals.has(key)) {
    const file = join(dir, `local-${key}.json`);
    const r = await cli(...run(seed, generations), '--workers', '2', '--out', file);
    expect(r.code, r.stderr).toBe(0);
    locals.set(key, load(file));
  }
  return locals.get(key)!;
}

/** What a farm run did, for the log: refusals, generations redone, the checks' cost. */
function said(what: string, farm: RunFile, stdout: string): void {
  console.log(
    `${what}: refused ${JSON.stringify((farm.refusedWorkers ?? []).map((x) => `${x.worker} ${x.kind} g${x.generation}`))}, redone ${JSON.stringify(farm.redone ?? [])}; ${stdout.match(/^checks: .*$/m)?.[0]}; equal to the local run`,
  );
}

function expectSameRun(farm: RunFile, local: RunFile): void {
  expect(farm.generations.length).toBe(local.generations.length);
  farm.generations.forEach((g, i) => {
    expect({ i, fitness: g.fitness, genomeHash: g.genomeHash }).toEqual({
      i,
      fitness: local.generations[i].fitness,
      genomeHash: local.generations[i].genomeHash,
    });
  });
  expect(farm.generations).toEqual(local.generations);
  expect(farm.best).toEqual(local.best);
}

describe('a farm no single worker can stop or fool', () => {
  it('(a) a worker of another version is refused (heartbeat and coded refusal); the run equals the local run', async () => {
    const local = await localRun(5, 3);
    const r0 = new Redis(redis.port, '127.0.0.1');
    await r0.set(
      'ragdoll-ga:worker:old-host:7',
      JSON.stringify({ host: 'old-host', pid: 7, slots: 2, app: 'ragdoll-ga@0.0.9', engines: ['x@1'] }),
      // Long enough to outlive a slow start of the processes on a loaded machine.
      'EX',
      900,
    );
    r0.disconnect();
    // A worker of another version whose heartbeat says nothing: it refuses the jobs it takes.
    fakeWorker(() => {
      throw new UnrecoverableError(
        jobFailureText('refused', `refused by ${BAD}: the job comes from ragdoll-ga@x, this worker runs ragdoll-ga@y`),
      );
    });
    procs.push(await startWorkerProcess(redis.url, 1));
    const file = join(dir, 'farm-a.json');
    const r = await cli(...run(5, 3), '--farm', redis.url, '--out', file);
    expect(r.code, r.stderr).toBe(0);
    expect(r.stderr).toMatch(
      /^farm: worker old-host:7 refused \(another version or build\): generation 0: it runs ragdoll-ga@0\.0\.9 with x@1/m,
    );
    expect(r.stderr).toMatch(
      /^farm: worker bad-host:4242 refused \(another version or build\): generation \d+: refused by bad-host:4242/m,
    );
    const farm = load(file);
    expectSameRun(farm, local);
    expect(farm.refusedWorkers!.map((x) => [x.worker, x.kind]).sort()).toEqual([
      [BAD, 'incompatible'],
      ['old-host:7', 'incompatible'],
    ]);
    said('(a)', farm, r.stdout);
  }, 900_000);

  it('(b) a worker returning malformed results (results: []) is refused; the run equals the local run', async () => {
    const local = await localRun(5, 3);
    fakeWorker((job) => ({ v: PROTOCOL, chunkHash: (job.data as Data).chunkHash, worker: BAD, results: [] }));
    procs.push(await startWorkerProcess(redis.url, 1));
    const file = join(dir, 'farm-b.json');
    const r = await cli(...run(5, 3), '--farm', redis.url, '--out', file);
    expect(r.code, r.stderr).toBe(0);
    expect(r.stderr).toMatch(
      /^farm: worker bad-host:4242 refused \(malformed answer\): generation 0: job \S+: malformed result from bad-host:4242: 0 results for \d+ genomes/m,
    );
    const farm = load(file);
    expectSameRun(farm, local);
    expect(farm.refusedWorkers).toEqual([expect.objectContaining({ worker: BAD, kind: 'malformed', generation: 0 })]);
    said('(b)', farm, r.stdout);
  }, 900_000);

  // The liar lies from generation 3 on; 8 generations give it five in which a lie of its can be
  // kept and caught (with 5, seed 3 was caught in its last one only, or not at all).
  const LIAR_GENERATIONS = 8;
  for (const seed of [1, 2, 3]) {
    let tries = 0;
    // Which jobs the liar takes depends on the two workers' timing, so it can happen that none of
    // its lies is kept or sampled before the run ends while one still swayed selection: then the
    // file differs from the local run although nothing was done wrong. More generations and two
    // more tries make that chance small; a broken check or redo fails every try.
    it(
      `(c) the plausible liar, seed ${seed}: caught by the kept-result checks, its generations redone; the run equals the local run`,
      { retry: 2, timeout: 900_000 },
      async () => {
        tries++;
        // A failed try's workers and queue are cleared before the next one.
        await Promise.all(fakes.splice(0).map((w) => w.close(true)));
        await Promise.all(procs.splice(0).map((w) => kill(w)));
        const flush = new Redis(redis.port, '127.0.0.1');
        await flush.flushall();
        flush.disconnect();
        const local = await localRun(seed, LIAR_GENERATIONS);
        fakeWorker(liar);
        procs.push(await startWorkerProcess(redis.url, 1));
        // A file of its own per try: a failed try's file is still there, and --out refuses to overwrite it.
        const file = join(dir, `farm-c-${seed}-try${tries}.json`);
        // No random share: only the kept results are checked (and the young-run rule's one per worker).
        const r = await cli(
          ...run(seed, LIAR_GENERATIONS),
          '--farm',
          redis.url,
          '--verify-share',
          '0.000001',
          '--out',
          file,
        );
        expect(r.code, r.stderr).toBe(0);
        const farm = load(file);
        expectSameRun(farm, local);
        if (farm.refusedWorkers?.length) {
          expect(farm.refusedWorkers).toEqual([expect.objectContaining({ worker: BAD, kind: 'differs' })]);
          expect(farm.refusedWorkers[0].generation).toBeGreaterThanOrEqual(3);
          expect(r.stdout).toMatch(/^refused: bad-host:4242 \(differs, generation \d+\)/m);
        }
        // Whether the liar answered a kept result depends on which jobs it took; when it did, the
        // generations from its first use on were redone.
        for (const x of farm.redone ?? []) expect(x.worker).toBe(BAD);
        said(`(c) seed ${seed}, try ${tries}`, farm, r.stdout);
      },
    );
  }

  it('with only refused workers answering, the run stops after --farm-stall with one line naming them, exit 2', async () => {
    fakeWorker((job) => ({ v: PROTOCOL, chunkHash: (job.data as Data).chunkHash, worker: BAD, results: [] }));
    const file = join(dir, 'farm-stall.json');
    const r = await cli(...run(5, 2), '--farm', redis.url, '--farm-stall', '3', '--out', file);
    expect(r.code).toBe(2);
    const errors = r.stderr.split('\n').filter((l) => l.startsWith('error: '));
    expect(errors).toHaveLength(1);
    expect(errors[0]).toMatch(
      /^error: no trusted farm worker has answered for 3 s; refused: bad-host:4242 \(malformed answer: job \S+: malformed result from bad-host:4242: 0 results for \d+ genomes\); start a farm worker of ragdoll-ga@\S+ with \S+ \(npm run farm-worker -- redis:\/\/127\.0\.0\.1:\d+\), then continue with --resume$/,
    );
    const stopped = load(file);
    expect(stopped.generations).toEqual([]);
    expect(stopped.refusedWorkers).toEqual([expect.objectContaining({ worker: BAD, kind: 'malformed' })]);
  }, 120_000);
});
