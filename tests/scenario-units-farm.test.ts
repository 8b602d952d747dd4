/**
 * A scenario task on the farm, against a real redis-server and a real farm worker process of 2
 * simulation threads: the coordinator queues every candidate's first scenario, then one job per
 * later scenario of each candidate past the gate, combines the episodes (combineScenarios), and
 * the results are bit for bit the whole-candidate evaluate()'s. Every episode is a result the
 * coordinator can re-simulate (verify.ts), so a worker inventing episodes is caught and its
 * units are simulated again. A job of another protocol, or naming a scenario the task lacks,
 * is refused with a message that says so.
 */
import { Queue, Worker, type Job } from 'bullmq';
import { Redis } from 'ioredis';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { genomeLength } from '../src/core/control/encodings.ts';
import { hashString } from '../src/core/util/hash.ts';
import { FarmEvaluator } from '../src/farm/coordinator.ts';
import {
  canonicalJson,
  encodeResult,
  jobId,
  parseJobFailure,
  PROTOCOL,
  QUEUE,
  taskHash,
} from '../src/farm/protocol.ts';
import type { EvalResult } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import type { SimPool } from '../src/workers/pool.ts';
import { kill, startWorkerProcess, type FarmWorkerProcess } from './farm-helper.ts';
import { startRedis, type RedisServer } from './redis-helper.ts';
import { unitFixture, type UnitFixture } from './scenario-units-fixture.ts';

let engine: Engine;

let redis: RedisServer;
let client: Redis;
let worker: FarmWorkerProcess;
let local: SimPool;
let fx: UnitFixture;

beforeAll(async () => {
  engine = await loadEngine();
  fx = unitFixture(engine);
  redis = await startRedis();
  client = new Redis(redis.port, '127.0.0.1');
  worker = await startWorkerProcess(redis.url, 2);
  local = createNodePool(1);
}, 120_000);

afterAll(async () => {
  await local?.close();
  if (worker) await kill(worker, 'SIGTERM');
  client?.disconnect();
  await redis?.stop();
});

function resultsHash(rs: readonly EvalResult[]): string {
  return hashString(
    canonicalJson(
      rs.map((r) => ({
        fitness: r.fitness,
        terms: r.terms,
        stateHash: r.stateHash,
        steps: r.steps,
        flags: r.flags,
        scenarios: r.scenarios,
      })),
    ),
  );
}

/** Job ids of one run still in the queue. */
async function jobIds(run: string): Promise<string[]> {
  const re = new RegExp(`^bull:${QUEUE}:(${run}-\\d+-\\d+-\\d+-\\d+(?:-s\\d+)?)$`);
  return (await client.keys(`bull:${QUEUE}:${run}-*`)).flatMap((k) => re.exec(k)?.[1] ?? []).sort();
}

describe('the farm: a scenario task as (candidate, scenario) jobs', () => {
  it('first scenarios in chunks, one job per later scenario of the candidates past the gate; every episode checked here; results bit for bit the whole-candidate ones', async () => {
    const farm = await FarmEvaluator.connect({
      url: redis.url,
      run: 'units',
      engine: engine.id,
      verify: { share: 1, salt: 's', simulate: (t, g) => local.evaluate(t, g) },
    });
    try {
      await farm.warmUp();
      expect(farm.size).toBe(2);
      const seen: number[] = [];
      const got = await farm.evaluate(fx.task, fx.genomes, {
        at: { generation: 0, island: 0 },
        onResult: (i) => seen.push(i),
      });
      expect(resultsHash(got)).toBe(resultsHash(fx.whole));
      expect(got).toEqual(fx.whole);
      expect(seen.sort()).toEqual(fx.genomes.map((_, i) => i));

      const ids = await jobIds('units');
      const later = ids.filter((id) => !id.endsWith('-s0'));
      expect(later).toEqual(fx.passing.flatMap((i) => [1, 2].map((s) => jobId('units', 0, 0, i, 1, s))).sort());
      // The first scenario's chunks cover every candidate once.
      const firsts = ids.filter((id) => id.endsWith('-s0')).map((id) => id.split('-').slice(3, 5).map(Number));
      expect(firsts.reduce((n, [, c]) => n + c, 0)).toBe(fx.genomes.length);
      // Share 1: each episode was simulated again here, the gated candidates' first scenario only.
      expect(farm.verified).toBe(fx.genomes.length + 2 * fx.passing.length);
      expect(farm.refusals()).toEqual([]);
    } finally {
      await farm.close();
    }
  }, 180_000);

  it('a worker inventing episodes is refused; its units are simulated again by the honest worker; results unchanged', async () => {
    const LIAR = 'liar-host:4343';
    let answered = 0;
    const lied: string[] = [];
    // Answers instantly, so it takes jobs of both kinds: first scenarios (all made to pass the
    // gate) and the units they add; it leaves the queue after a few answers, as a caught worker would be left.
    const liar: Worker = new Worker(
      QUEUE,
      async (job: Job) => {
        if (++answered === 6) void liar.close();
        lied.push(String(job.id));
        const data = job.data as { count: number; chunkHash: string };
        const fake = (r: EvalResult): EvalResult => ({
          fitness: 0.999,
          terms: Object.fromEntries(Object.keys(r.terms).map((k) => [k, 0.999])),
          steps: r.steps,
          stateHash: '0123456789abcdef',
          flags: r.flags,
          gait: r.scenarios![0].gait,
          quality: r.scenarios![0].quality,
        });
        return {
          v: PROTOCOL,
          chunkHash: data.chunkHash,
          worker: LIAR,
          results: Array.from({ length: data.count }, () => encodeResult(fake(fx.whole[0]))),
        };
      },
      { connection: { host: '127.0.0.1', port: redis.port }, concurrency: 4, name: LIAR },
    );
    liar.on('error', () => {});
    await liar.waitUntilReady();
    const said: string[] = [];
    const farm = await FarmEvaluator.connect({
      url: redis.url,
      run: 'liar',
      engine: engine.id,
      onStatus: (m) => said.push(m),
      verify: { share: 1, salt: 's', simulate: (t, g) => local.evaluate(t, g) },
    });
    try {
      await farm.warmUp();
      const got = await farm.evaluate(fx.task, fx.genomes, { at: { generation: 0, island: 0 } });
      expect(got).toEqual(fx.whole);
      // It answered first scenarios and later-scenario units: both were taken back.
      expect(lied.some((id) => id.endsWith('-s0')) && lied.some((id) => !id.endsWith('-s0'))).toBe(true);
      expect(farm.refusals().map((r) => r.worker)).toEqual([LIAR]);
      expect(said.join('\n')).toMatch(
        /worker liar-host:4343 refused \(a result differs\): generation 0, genome \d+: its result differs from the re-simulation here/,
      );
    } finally {
      await farm.close();
      await liar.close(true);
    }
  }, 180_000);

  it('a job of another protocol, or of a scenario the task lacks, is refused with what and where', async () => {
    const queue = new Queue(QUEUE, { connection: { host: '127.0.0.1', port: redis.port } });
    // Each job's failure is read from its own record once it is in the failed set (an event
    // stream read from "now" can miss a failure that came before its first read).
    const failure = async (id: string): Promise<string> => {
      for (;;) {
        if ((await queue.getJobState(id)) === 'failed') return (await queue.getJob(id))!.failedReason;
        await new Promise((r) => setTimeout(r, 50));
      }
    };
    try {
      const floats = genomeLength(fx.task);
      const base = {
        run: 'bad',
        island: 0,
        generation: 0,
        start: 0,
        count: 1,
        floats,
        total: 1,
        chunkHash: '0000000000000000',
        task: fx.task,
        taskHash: taskHash(fx.task),
        app: 'x',
        engine: engine.id,
      };
      await queue.add('evaluate', { ...base, v: PROTOCOL - 1 }, { jobId: 'bad-0-0-0-1' });
      // The app check would refuse the job before its scenario is read: the worker's own app, read from its heartbeat.
      const beat = JSON.parse((await client.get((await client.keys('ragdoll-ga:worker:*'))[0]))!) as { app: string };
      await queue.add('evaluate', { ...base, v: PROTOCOL, app: beat.app, scenario: 5 }, { jobId: 'bad-0-0-0-1-s5' });
      const old = parseJobFailure(await failure('bad-0-0-0-1')),
        missing = parseJobFailure(await failure('bad-0-0-0-1-s5'));
      expect(old.code).toBe('refused');
      expect(old.message).toMatch(
        new RegExp(
          `^refused by \\S+: job bad-0-0-0-1 speaks farm protocol ${PROTOCOL - 1}, this worker protocol ${PROTOCOL} \\(run the same version`,
        ),
      );
      expect(missing.code).toBe('malformed');
      expect(missing.message).toMatch(/^malformed job bad-0-0-0-1-s5: scenario 5 of a task with 3 scenarios \(0-2\)$/);
    } finally {
      await queue.close();
    }
  }, 120_000);
});
