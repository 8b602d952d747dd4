/**
 * What checking the farm's workers costs: the same farm run (two real farm worker processes on
 * a real redis-server) with `--verify-share 0` and with the default share, in alternating
 * pairs; prints each pair's wall times, the re-simulations the checked run did, and the
 * median overhead.
 *
 *   node --import tsx scripts/farm-verify-cost.ts [pairs=3] [generations=8] [population=32]
 *
 * Not part of the test suite; quote its figures with the machine's load.
 */
import { join } from 'node:path';
import { loadavg } from 'node:os';
import { cli, tempDir } from '../tests/cli-helper.ts';
import { kill, startWorkerProcess } from '../tests/farm-helper.ts';
import { startRedis } from '../tests/redis-helper.ts';

const pairs = Number(process.argv[2] ?? 3);
const generations = process.argv[3] ?? '8';
const population = process.argv[4] ?? '32';
const RUN = [
  '--encoding',
  'torque',
  '--population',
  population,
  '--episode-seconds',
  '2',
  '--generations',
  generations,
  '--quiet',
];
const dir = tempDir();

const redis = await startRedis();
const workers = [await startWorkerProcess(redis.url, 1), await startWorkerProcess(redis.url, 1)];
const overheads: number[] = [];
try {
  for (let i = 0; i < pairs; i++) {
    const seed = String(500 + i);
    const times: number[] = [];
    let checked = '';
    for (const share of ['0', 'default']) {
      const t = performance.now();
      const r = await cli(
        ...RUN,
        '--seed',
        seed,
        '--farm',
        redis.url,
        ...(share === 'default' ? [] : ['--verify-share', share]),
        '--out',
        join(dir, `${share}-${i}.json`),
      );
      times.push((performance.now() - t) / 1000);
      if (r.code !== 0) throw new Error(`run failed (${r.code}): ${r.stderr}`);
      if (share === 'default') checked = /(\d+) results re-simulated/.exec(r.stdout)?.[1] ?? '?';
    }
    const o = (times[1] - times[0]) / times[0];
    overheads.push(o);
    process.stdout.write(
      `pair ${i + 1}: unchecked ${times[0].toFixed(1)} s, checked ${times[1].toFixed(1)} s (${checked} of ${Number(population) * Number(generations)} results re-simulated): ${(o * 100).toFixed(1)} %; load ${loadavg()[0].toFixed(1)}\n`,
    );
  }
} finally {
  await Promise.all(workers.map((w) => kill(w)));
  await redis.stop();
}
overheads.sort((a, b) => a - b);
process.stdout.write(
  `median overhead of the default check: ${(overheads[overheads.length >> 1] * 100).toFixed(1)} % of wall time\n`,
);
