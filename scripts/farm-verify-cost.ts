/**
 * What checking the farm's workers costs: the same farm run (two real farm worker processes on
 * a real redis-server, started here and stopped by pid) with `--verify-share 0` and with the
 * default share, in alternating pairs; prints each pair's wall times, the re-simulations the
 * checked run did, and the median overhead. Listed in docs/farm.md; quote its figures with the
 * machine's load. Not part of the test suite.
 */
import { join } from 'node:path';
import { loadavg } from 'node:os';
import { cli, kill, startRedis, startWorkerProcess, tempDir } from './lib/processes.ts';

const USAGE = `usage: npx tsx scripts/farm-verify-cost.ts [pairs=3] [generations=8] [population=32]

Runs the same torque farm run (2 s episodes) unchecked (--verify-share 0) and checked (the
default share), pairs times, alternating, on a redis-server and two farm worker processes it
starts itself; prints each pair's wall times and the median overhead of the check.`;

const argv = process.argv.slice(2);
if (argv.includes('--help') || argv.includes('-h')) {
  console.log(USAGE);
  process.exit(0);
}
const whole = (i: number, fallback: number, what: string): number => {
  const v = Number(argv[i] ?? fallback);
  if (!Number.isInteger(v) || v < 1) {
    console.error(`error: ${what} must be a whole number above 0, got "${argv[i]}"\n${USAGE}`);
    process.exit(2);
  }
  return v;
};
const pairs = whole(0, 3, 'pairs');
const generations = String(whole(1, 8, 'generations'));
const population = String(whole(2, 32, 'population'));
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
