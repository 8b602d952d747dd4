/**
 * The farm distrusts its workers, against a real redis-server and a real farm worker process:
 * a worker that returns well-formed but invented results (a BullMQ worker in this process,
 * answering instantly, so it takes most jobs) is caught by re-simulation in its first
 * generation, refused by name in the progress output and in the run file, and its results are
 * simulated again by the honest worker, so the run equals the local run. A worker sending a
 * result the local evaluator could never make (a negative fitness), or refusing the jobs, is
 * refused for the run; with no trusted worker left the run stops after --farm-stall with one
 * line naming it, exit 2, no stack trace.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { UnrecoverableError, Worker, type Job } from 'bullmq';
import { Redis } from 'ioredis';
import { afterAll, afterEach, beforeAll, describe, expect, it } from 'vitest';
import { parseRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { jobFailureText, PROTOCOL } from '../src/farm/protocol.ts';
import { cli, tempDir } from './cli-helper.ts';
import { fakeFarmWorker, kill, startWorkerProcess, type FarmWorkerProcess } from './farm-helper.ts';
import { startRedis, type RedisServer } from './redis-helper.ts';

const dir = tempDir();
let redis: RedisServer;
const procs: FarmWorkerProcess[] = [];
const fakes: Worker[] = [];
const RUN = ['--encoding', 'torque', '--population', '8', '--episode-seconds', '1', '--seed', '777', '--quiet'];
const LIAR = 'liar-host:4242';

function load(file: string): RunFile {
  return parseRunFile(readFileSync(file, 'utf8'), file);
}

/** A worker on the farm's queue that never simulates: it answers every job with `answer(job)`. */
function fakeWorker(answer: (job: Job) => unknown): Worker {
  const w = fakeFarmWorker(redis.port, LIAR, 4, answer);
  fakes.push(w);
  return w;
}

/** Well-formed results for every genome of the job, all invented: what a lying worker sends. */
function invented(job: Job, fitness: number | string = 0.999) {
  const data = job.data as { count: number; chunkHash: string; task: { fitness: { terms: { term: string }[] } } };
  const terms = Object.fromEntries(data.task.fitness.terms.map((t) => [t.term, 0.999]));
  const gait = { distance: 4, upright: true, fallSeconds: null, steps: 8, flight: 0, seconds: 1 };
  return {
    v: PROTOCOL,
    chunkHash: data.chunkHash,
    worker: LIAR,
    results: Array.from({ length: data.count }, () => ({
      fitness,
      terms,
      steps: 60,
      stateHash: '0123456789abcdef',
      flags: { nonFinite: false, outOfArena: false },
      gait,
    })),
  };
}

beforeAll(async () => {
  redis = await startRedis();
});

afterEach(async () => {
  await Promise.all(fakes.splice(0).map((w) => w.close(true)));
  await Promise.all(procs.splice(0).map((w) => kill(w)));
  const r = new Redis(redis.port, '127.0.0.1');
  await r.flushall();
  r.disconnect();
});

afterAll(async () => {
  await redis?.stop();
});

describe('untrusted farm workers', () => {
  it('a worker inventing results is refused in its first generation; the run equals the local run', async () => {
    const localFile = join(dir, 'local.json');
    expect((await cli(...RUN, '--generations', '3', '--workers', '2', '--out', localFile)).code).toBe(0);
    const local = load(localFile);
    fakeWorker((job) => invented(job));
    procs.push(await startWorkerProcess(redis.url, 1));
    const file = join(dir, 'farm-liar.json');
    const r = await cli(...RUN, '--generations', '3', '--farm', redis.url, '--out', file);
    expect(r.stderr).toMatch(
      /^farm: worker liar-host:4242 refused \(a result differs\): generation 0, genome \d+: its result differs from the re-simulation here \(fitness 0\.999 vs [^)]*\)(; its \d+ results? of this generation are simulated again by the other workers)?$/m,
    );
    expect(r.code).toBe(0);
    const farm = load(file);
    expect(farm.generations).toEqual(local.generations);
    expect(farm.best).toEqual(local.best);
    expect(farm.refusedWorkers).toHaveLength(1);
    expect(farm.refusedWorkers![0]).toMatchObject({ worker: LIAR, generation: 0, island: 0 });
    expect(farm.refusedWorkers![0].reason).toMatch(
      /^its result differs from the re-simulation here \(fitness 0\.999 vs /,
    );
  }, 600_000);

  it('with --verify-share 0 nothing is checked: the invented results become the run (what the check prevents)', async () => {
    fakeWorker((job) => invented(job));
    const file = join(dir, 'farm-unchecked.json');
    const r = await cli(...RUN, '--generations', '1', '--farm', redis.url, '--verify-share', '0', '--out', file);
    expect(r.code).toBe(0);
    expect(load(file).generations[0].fitness).toEqual(new Array(8).fill(0.999));
  }, 600_000);

  it('a negative fitness from a worker refuses it; with no trusted worker the run stops after --farm-stall, one line, exit 2', async () => {
    fakeWorker((job) => invented(job, -5));
    const file = join(dir, 'farm-negative.json');
    const r = await cli(...RUN, '--generations', '2', '--farm', redis.url, '--farm-stall', '2', '--out', file);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(
      /^farm: worker liar-host:4242 refused \(malformed answer\): generation 0: job \S+: malformed result from liar-host:4242: results\[0\]\.fitness: -5 is not a finite number >= 0$/m,
    );
    const errors = r.stderr.split('\n').filter((l) => l.startsWith('error: '));
    expect(errors).toHaveLength(1);
    expect(errors[0]).toMatch(
      /^error: no trusted farm worker has answered for 2 s; refused: liar-host:4242 \(malformed answer: /,
    );
    expect(r.stderr).not.toMatch(/internal error|\n\s+at /);
    // Nothing of the bad generation was recorded: the file is the empty run, still resumable.
    expect(load(file).generations).toEqual([]);
  }, 600_000);

  it('a worker refusing the jobs (another version) is refused for the run; alone, the run stops after --farm-stall, exit 2', async () => {
    fakeWorker(() => {
      throw new UnrecoverableError(
        jobFailureText('refused', `refused by ${LIAR}: the job comes from ragdoll-ga@x, this worker runs ragdoll-ga@y`),
      );
    });
    const file = join(dir, 'farm-refused.json');
    const r = await cli(...RUN, '--generations', '1', '--farm', redis.url, '--farm-stall', '2', '--out', file);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(
      /^farm: worker liar-host:4242 refused \(another version or build\): generation 0: refused by liar-host:4242: the job comes from ragdoll-ga@x, this worker runs ragdoll-ga@y$/m,
    );
    const errors = r.stderr.split('\n').filter((l) => l.startsWith('error: '));
    expect(errors).toHaveLength(1);
    expect(errors[0]).toMatch(
      /^error: no trusted farm worker has answered for 2 s; refused: liar-host:4242 \(another version or build: /,
    );
    expect(r.stderr).not.toMatch(/internal error|\n\s+at /);
  }, 600_000);

  it('a heartbeat whose host forges terminal output is shown escaped', async () => {
    const r0 = new Redis(redis.port, '127.0.0.1');
    await r0.set(
      'ragdoll-ga:worker:evil',
      JSON.stringify({ host: '\u001b[2J\nmatch: bit-for-bit', pid: 1, slots: 1, app: 'other@0', engines: ['x'] }),
      'EX',
      60,
    );
    r0.disconnect();
    fakeWorker((job) => invented(job, -1));
    const r = await cli(
      ...RUN,
      '--generations',
      '1',
      '--farm',
      redis.url,
      '--farm-stall',
      '2',
      '--out',
      join(dir, 'farm-evil.json'),
    );
    expect(r.stderr).not.toContain('\u001b');
    expect(r.stderr).toContain(
      'farm: worker \\x1b[2J\\nmatch: bit-for-bit:1 refused (another version or build): generation 0: it runs other@0 with x, this run needs ragdoll-ga@',
    );
    expect(r.stderr).not.toMatch(/^match: /m);
  }, 600_000);
});
