/**
 * The evaluation farm against a real redis-server (a child process on a free port) and real
 * farm worker processes: a farm run gives exactly a local run's generations, whatever is
 * killed on the way (a worker mid-job, the coordinator, Redis itself), and bad jobs fail alone.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Queue, QueueEvents } from 'bullmq';
import { Redis } from 'ioredis';
import { afterAll, afterEach, beforeAll, describe, expect, it } from 'vitest';
import { parseRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { FarmEvaluator } from '../src/farm/coordinator.ts';
import { parseJobFailure, PROTOCOL, QUEUE } from '../src/farm/protocol.ts';
import { resolveTask } from '../src/core/task.ts';
import { genomeLength } from '../src/core/control/encodings.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import { cli, startCli, tempDir } from './cli-helper.ts';
import { kill, startTlsRedis, startWorkerProcess, workerCli, type FarmWorkerProcess } from './farm-helper.ts';
import { freePort, startRedis, type RedisServer } from './redis-helper.ts';

let engine: Engine;

const dir = tempDir();
let redis: RedisServer;
const workers: FarmWorkerProcess[] = [];
// The torque encoding's 2 s episodes all run their full length, so a generation outlasts the
// farm's 1 s status tick (the reach preset's balance episodes end at a fall, often within 0.5 s).
const RUN = ['--encoding', 'torque', '--population', '8', '--episode-seconds', '2', '--seed', '4242', '--quiet'];
/** The same with the island model: 2 islands of 4, migrating after every generation. */
const ISLANDS = [...RUN, '--islands', '2', '--migrate-every', '1'];

function load(file: string): RunFile {
  return parseRunFile(readFileSync(file, 'utf8'), file);
}

async function worker(url = redis.url): Promise<FarmWorkerProcess> {
  const w = await startWorkerProcess(url, 1);
  workers.push(w);
  return w;
}

async function localRun(name: string, generations: number, flags = RUN): Promise<RunFile> {
  const file = join(dir, `${name}.json`);
  const r = await cli(...flags, '--generations', String(generations), '--workers', '2', '--out', file);
  expect(r.code).toBe(0);
  return load(file);
}

beforeAll(async () => {
  redis = await startRedis();
});

afterEach(async () => {
  await Promise.all(workers.splice(0).map((w) => kill(w)));
  const r = new Redis(redis.port, '127.0.0.1');
  await r.flushall();
  r.disconnect();
});

afterAll(async () => {
  await redis?.stop();
});

// Wall-time limits only as a net for a hung run (every wait in a test is on the farm's own output):
// at load 15-24 on 2 cores one pass of this file took 850-890 s, its tests up to 296 s.
describe('evaluation farm on a real Redis', { timeout: 600_000 }, () => {
  it('2 worker processes give the generations of a local run; with no worker yet it says so', async () => {
    const local = await localRun('local2', 2);
    // The queue is held until the coordinator itself reports both workers (its heartbeat scan):
    // otherwise the first worker up could finish the run before the second one joins.
    const queue = new Queue(QUEUE, { connection: { host: '127.0.0.1', port: redis.port } });
    await queue.pause();
    const file = join(dir, 'farm2.json');
    const run = startCli([...RUN, '--generations', '2', '--farm', redis.url, '--out', file]);
    await untilSaid(run, /no farm worker is connected/);
    await Promise.all([worker(), worker()]);
    await untilSaid(run, /^farm: 1 machine, 2 workers$/m);
    expect(await queue.getJobCounts('completed')).toEqual({ completed: 0 });
    await queue.resume();
    await queue.close();
    const r = await run.done;
    // Every generation's progress line names the farm that did it.
    expect(r.stderr).toMatch(/^generation 1\/2: .*farm: 1 machine, 2 workers$/m);
    expect(r.stderr).toMatch(/^generation 2\/2: .*farm: 1 machine, 2 workers$/m);
    expect(r.code).toBe(0);
    expect(load(file).generations).toEqual(local.generations);
    expect(load(file).best).toEqual(local.best);
  }, 900_000); // two whole runs and two worker processes: 226 s at load 15-24 on 2 cores

  it('kill -9 of a worker mid-job (islands, one worker at a time): the job is retried by another worker, the run is unchanged', async () => {
    const local = await localRun('local-kill', 2, ISLANDS);
    const events = new QueueEvents(QUEUE, { connection: { host: '127.0.0.1', port: redis.port } });
    await events.waitUntilReady();
    const stalled: string[] = [];
    events.on('stalled', ({ jobId }) => stalled.push(jobId));
    const first = new Promise<void>((resolve) => events.once('active', () => resolve()));
    const victim = await worker();
    const file = join(dir, 'farm-kill.json');
    const run = startCli([...ISLANDS, '--generations', '2', '--farm', redis.url, '--out', file]);
    await first;
    await kill(victim);
    await worker();
    const r = await run.done;
    await events.close();
    expect(r.code).toBe(0);
    expect(stalled.length).toBeGreaterThanOrEqual(1);
    expect(load(file).generations).toEqual(local.generations);
  }, 900_000); // a local run, a farm run and three worker processes: 261 s at load 15-24 on 2 cores

  it('kill -9 of the coordinator (islands, 2 workers): --resume with --farm carries on to the same run', async () => {
    const local = await localRun('local3', 3, ISLANDS);
    await Promise.all([worker(), worker()]);
    const file = join(dir, 'farm-resume.json');
    const run = startCli([...ISLANDS, '--generations', '3', '--farm', redis.url, '--out', file]);
    await untilSaid(run, /generation 1\/3/);
    run.child.kill('SIGKILL');
    await run.done;
    expect(load(file).generations.length).toBeLessThan(3);
    const r = await cli('--resume', file, '--farm', redis.url, '--quiet');
    expect(r.code).toBe(0);
    expect(load(file).generations).toEqual(local.generations);
  }, 900_000); // a local run and a farm run in two sessions: 296 s at load 15-24 on 2 cores

  it('a malformed job, or one from another build, fails alone; the worker goes on serving', async () => {
    await worker();
    const queue = new Queue(QUEUE, { connection: { host: '127.0.0.1', port: redis.port } });
    // Each job's failure is read from its own record once it is in the failed set (an event
    // stream read from "now" can miss a failure that came before its first read).
    const failure = async (id: string): Promise<string> => {
      for (;;) {
        if ((await queue.getJobState(id)) === 'failed') return (await queue.getJob(id))!.failedReason;
        await new Promise((r) => setTimeout(r, 50));
      }
    };
    await queue.add('evaluate', { v: PROTOCOL, run: 'x', code: 'process.exit(1)' }, { jobId: 'bad-1' });
    const task = resolveTask({ episodeSeconds: 1 });
    const other = {
      v: PROTOCOL,
      run: 'x',
      island: 0,
      generation: 0,
      start: 0,
      count: 1,
      floats: genomeLength(task),
      total: 1,
      chunkHash: '0000000000000000',
      task,
      taskHash: '0000000000000000',
      app: 'ragdoll-ga@0.0.0-other',
      engine: 'other-engine@1',
    };
    await queue.add('evaluate', other, { jobId: 'x-0-0-0-1' });
    // Coded failures: the coordinator reads the code, people the message.
    const bad = parseJobFailure(await failure('bad-1')),
      foreign = parseJobFailure(await failure('x-0-0-0-1'));
    expect(bad.code).toBe('malformed');
    expect(bad.message).toMatch(/^malformed job bad-1 .*job: Unrecognized key.*code/);
    expect(foreign.code).toBe('refused');
    expect(foreign.message).toMatch(
      /^refused by .*ragdoll-ga@0\.0\.0-other with other-engine@1, this worker runs ragdoll-ga@/,
    );
    await queue.close();

    engine = await loadEngine();
    const farm = await FarmEvaluator.connect({ url: redis.url, run: 'after.bad', engine: engine.id });
    const pool = createNodePool(1);
    try {
      const genomes = [
        new Float32Array(genomeLength(task)).fill(0.25),
        new Float32Array(genomeLength(task)).fill(-0.5),
      ];
      const got = await farm.evaluate(task, genomes, { at: { generation: 0, island: 0 } });
      expect(got).toEqual(await pool.evaluate(task, genomes));
    } finally {
      await farm.close();
      await pool.close();
    }
  });

  it('Redis lost mid-generation: the coordinator waits, re-adds what it has no result for, results unchanged', async () => {
    await worker();
    engine = await loadEngine();
    const task = resolveTask({ episodeSeconds: 1 });
    const genomes = Array.from({ length: 8 }, (_, i) => new Float32Array(genomeLength(task)).fill((i - 4) / 8));
    const pool = createNodePool(1);
    const expected = await pool.evaluate(task, genomes);
    await pool.close();
    const said: string[] = [];
    const farm = await FarmEvaluator.connect({
      url: redis.url,
      run: 'lost',
      engine: engine.id,
      onStatus: (m) => said.push(m),
    });
    let restarted: Promise<void> | null = null;
    try {
      const got = await farm.evaluate(task, genomes, {
        at: { generation: 0, island: 0 },
        onResult: () => {
          // At the first result, Redis dies with everything in it (no persistence) and comes back.
          restarted ??= redis.stop().then(async () => {
            redis = await startRedis({ port: redis.port });
          });
        },
      });
      expect(got).toEqual(expected);
      expect(said.join('\n')).toMatch(/lost: waiting for it[\s\S]*is back: checking unfinished jobs/);
    } finally {
      await restarted;
      await farm.close();
    }
  });

  it('an unreachable Redis, --workers on the coordinator, a bad farm-worker flag: exit 2 with a clear message', async () => {
    const port = await freePort();
    const a = await cli(...RUN, '--farm', `redis://127.0.0.1:${port}`, '--out', join(dir, 'never.json'));
    expect(a.stderr).toMatch(
      new RegExp(`error: --farm: cannot use Redis at redis://127\\.0\\.0\\.1:${port}: .*ECONNREFUSED`),
    );
    expect(a.code).toBe(2);
    const b = await cli(...RUN, '--farm', redis.url, '--workers', '2');
    expect(b.stderr).toMatch(/error: --workers cannot be used with --farm/);
    expect(b.code).toBe(2);
    const w = await workerCli(`redis://127.0.0.1:${port}`, '--workers', '1');
    expect(w.stderr).toMatch(new RegExp(`error: cannot use Redis at redis://127\\.0\\.0\\.1:${port}: .*ECONNREFUSED`));
    expect(w.code).toBe(2);
    const u = await workerCli('--workers', '0');
    expect(u.stderr).toBe('error: --workers: expected a whole number >= 1, got "0"\n');
    expect(u.code).toBe(2);
  });

  it('rediss:// with a private CA (NODE_EXTRA_CA_CERTS) runs over TLS; without the CA the certificate is refused by name', async () => {
    // The plain port off, TLS on a free one, with a self-signed certificate for localhost.
    const tls = await startTlsRedis(dir);
    const { port, cert } = tls;
    const url = `rediss://localhost:${port}`;
    const env = { ...process.env, NODE_EXTRA_CA_CERTS: cert };
    try {
      workers.push(await startWorkerProcess(url, 1, env));
      const ok = await startCli([...RUN, '--generations', '1', '--farm', url, '--out', join(dir, 'tls.json')], env)
        .done;
      expect(ok.stderr).toMatch(/farm: 1 machine, 1 worker/);
      expect(ok.code).toBe(0);
      expect(load(join(dir, 'tls.json')).generations).toHaveLength(1);
      const bad = await cli(...RUN, '--generations', '1', '--farm', url, '--out', join(dir, 'tls-bad.json'));
      expect(bad.stderr).toMatch(
        new RegExp(`error: --farm: cannot use Redis at rediss://localhost:${port}: self-signed certificate`),
      );
      expect(bad.code).toBe(2);
    } finally {
      await Promise.all(workers.splice(0).map((w) => kill(w)));
      await tls.stop();
    }
  });

  it('a password-protected Redis: the right password works, a wrong one is refused by name', async () => {
    const secure = await startRedis({ args: ['--requirepass', 's3cret'] });
    engine = await loadEngine();
    try {
      await expect(
        FarmEvaluator.connect({ url: `redis://:wrong@127.0.0.1:${secure.port}`, run: 'pw', engine: engine.id }),
      ).rejects.toThrow(/cannot use Redis at redis:\/\/:\*\*\*@127\.0\.0\.1:\d+: .*(WRONGPASS|invalid)/);
      const farm = await FarmEvaluator.connect({
        url: `redis://:s3cret@127.0.0.1:${secure.port}`,
        run: 'pw',
        engine: engine.id,
      });
      await farm.close();
    } finally {
      await secure.stop();
    }
  });
});

/** Waits until a running CLI has said `re` on stderr; fails at once, with what it said, if it exits first. */
async function untilSaid(run: ReturnType<typeof startCli>, re: RegExp): Promise<void> {
  let exited: { code: number | null } | null = null;
  void run.done.then((r) => {
    exited = r;
  });
  while (!re.test(run.stderrText())) {
    if (exited)
      throw new Error(
        `the run exited (${(exited as { code: number | null }).code}) before saying ${re}; it said:\n${run.stderrText()}`,
      );
    await new Promise((r) => setTimeout(r, 50));
  }
}
