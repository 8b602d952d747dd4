/**
 * The farm's per-generation round trips, against a real redis-server and a real farm worker
 * process: a generation's genomes are read once per worker, not once per job; only the first
 * generation of a session asks Redis for the state of every job (later ones are watched through
 * the events); the previous generation's jobs go once the next generation is queued, and
 * nothing is left behind; results stay the local pool's, bit for bit.
 */
import type { Queue } from 'bullmq';
import { Redis } from 'ioredis';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { genomeLength } from '../src/core/control/encodings.ts';
import { resolveTask } from '../src/core/task.ts';
import { FarmEvaluator } from '../src/farm/coordinator.ts';
import { QUEUE } from '../src/farm/protocol.ts';
import { GENOMES_CACHE_BYTES, GenomesCache } from '../src/farm/worker.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import { kill, startWorkerProcess } from './farm-helper.ts';
import { startRedis, type RedisServer } from './redis-helper.ts';

let engine: Engine;

let redis: RedisServer;
let client: Redis;

beforeAll(async () => {
  redis = await startRedis();
  client = new Redis(redis.port, '127.0.0.1');
});

afterAll(async () => {
  client?.disconnect();
  await redis?.stop();
});

/** Calls of one Redis command so far (INFO commandstats). */
async function calls(command: string): Promise<number> {
  const m = new RegExp(`cmdstat_${command}:calls=(\\d+)`).exec(await client.info('commandstats'));
  return m ? Number(m[1]) : 0;
}

describe('farm dispatch round trips', () => {
  it('a worker reads a small generation whole once and slices its copy; a missing key is not kept; a large one is read by slice', async () => {
    const cache = new GenomesCache(client);
    const bytes = Buffer.from(Array.from({ length: 48 }, (_, i) => i));
    await client.set('g:1', bytes);
    const get0 = await calls('get'),
      range0 = await calls('getrange');
    const parts = await Promise.all([
      cache.slice('g:1', 48, 0, 16),
      cache.slice('g:1', 48, 16, 32),
      cache.slice('g:1', 48, 32, 48),
    ]);
    expect(Buffer.concat(parts)).toEqual(bytes);
    expect(await calls('get')).toBe(get0 + 1);
    expect(await calls('getrange')).toBe(range0);

    // Missing (Redis restarted before the coordinator re-wrote it): short, and read again next time.
    expect((await cache.slice('g:2', 48, 0, 16)).length).toBe(0);
    await client.set('g:2', bytes);
    expect(await cache.slice('g:2', 48, 16, 32)).toEqual(bytes.subarray(16, 32));

    // A fresh read replaces the copy (the worker's answer to a copy that fails the job's hash).
    const changed = Buffer.from(bytes).fill(7, 0, 16);
    await client.set('g:2', changed);
    expect(await cache.slice('g:2', 48, 0, 16)).toEqual(bytes.subarray(0, 16));
    expect(await cache.slice('g:2', 48, 0, 16, true)).toEqual(changed.subarray(0, 16));

    // Above the cache's size, every job reads its own slice.
    const big = GENOMES_CACHE_BYTES + 8;
    await client.setrange('g:big', big - 1, 'x');
    const r0 = await calls('getrange');
    expect((await cache.slice('g:big', big, big - 8, big)).length).toBe(8);
    expect(await calls('getrange')).toBe(r0 + 1);
  });

  it("generations after a session's first ask for no job states; nothing is left behind; results equal the local pool's", async () => {
    engine = await loadEngine();
    const task = resolveTask({ encoding: { name: 'torque' }, episodeSeconds: 1 });
    const L = genomeLength(task);
    // Fixed genomes (no randomness): three generations of 8.
    const gens = [0, 1, 2].map((g) =>
      Array.from({ length: 8 }, (_, i) =>
        Float32Array.from({ length: L }, (_, k) => ((g * 31 + i * 7 + k) % 17) / 17 - 0.5),
      ),
    );
    const w = await startWorkerProcess(redis.url, 1);
    const farm = await FarmEvaluator.connect({ url: redis.url, run: 'dispatch', engine: engine.id });
    const pool = createNodePool(1);
    try {
      await farm.warmUp();
      expect(farm.size).toBe(1);
      const queue = (farm as unknown as { jobs: { queue: Queue } }).jobs.queue;
      let states = 0;
      const getJobState = queue.getJobState.bind(queue);
      queue.getJobState = (id: string) => {
        states++;
        return getJobState(id);
      };
      const perGeneration: number[] = [];
      for (let g = 0; g < 3; g++) {
        const before = states;
        const results = await farm.evaluate(task, gens[g], { at: { generation: g, island: 0 } });
        perGeneration.push(states - before);
        const key = (r: { fitness: number; stateHash: string; steps: number; terms: object }) => ({
          fitness: r.fitness,
          stateHash: r.stateHash,
          steps: r.steps,
          terms: r.terms,
        });
        expect(results.map(key)).toEqual((await pool.evaluate(task, gens[g])).map(key));
      }
      // One job state per job in the first generation (a resume's jobs may exist), none after.
      expect(perGeneration).toEqual([4, 0, 0]);
    } finally {
      await farm.close();
      await pool.close();
      await kill(w, 'SIGTERM');
    }
    // Closed: no generation's jobs or genomes are left (each went when the next was queued, the last at close).
    const probe = new Redis(redis.port, '127.0.0.1');
    const keys = await probe.keys(`bull:${QUEUE}:dispatch-*`);
    const genomes = await probe.keys('ragdoll-ga:genomes:dispatch:*');
    probe.disconnect();
    expect({ keys, genomes }).toEqual({ keys: [], genomes: [] });
  }, 120_000);
});
