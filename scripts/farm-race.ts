/**
 * The farm race, by hand: N farm runs in a row (default 20) on a real redis-server with two
 * real farm worker processes and short episodes, each compared with a local run of the same
 * seed. Before the coordinator read a job's state before the job, 2 of 8 such runs stopped
 * with "malformed result: ... received null" (a job completing between two reads).
 *
 *   node --import tsx scripts/farm-race.ts [runs=20] [verify-share]
 *
 * Prints one line per run and "N of N finished and equal to the local run"; exit 1 otherwise.
 * Not part of the test suite: it takes a few minutes on two cores.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseRunFile } from '../src/core/runfile/index.ts';
import { cli, tempDir } from '../tests/cli-helper.ts';
import { kill, startWorkerProcess } from '../tests/farm-helper.ts';
import { startRedis } from '../tests/redis-helper.ts';

const runs = Number(process.argv[2] ?? 20);
const share = process.argv[3];
// Balance episodes that end at a fall: jobs finish within milliseconds of each other, which is when the race bit.
const RUN = ['--population', '8', '--episode-seconds', '1', '--generations', '3', '--quiet'];
const dir = tempDir();
const load = (f: string) => parseRunFile(readFileSync(f, 'utf8'), f);

const redis = await startRedis();
const workers = [await startWorkerProcess(redis.url, 1), await startWorkerProcess(redis.url, 1)];
let ok = 0;
let farmSeconds = 0;
try {
  for (let i = 0; i < runs; i++) {
    const seed = String(9000 + i);
    const localFile = join(dir, `local-${i}.json`),
      farmFile = join(dir, `farm-${i}.json`);
    const l = await cli(...RUN, '--seed', seed, '--workers', '2', '--out', localFile);
    const t = performance.now();
    const f = await cli(
      ...RUN,
      '--seed',
      seed,
      '--farm',
      redis.url,
      ...(share !== undefined ? ['--verify-share', share] : []),
      '--out',
      farmFile,
    );
    farmSeconds += (performance.now() - t) / 1000;
    let verdict: string;
    if (l.code !== 0) verdict = `local run failed (${l.code}): ${l.stderr.trim().split('\n').pop()}`;
    else if (f.code !== 0) verdict = `FARM RUN FAILED (exit ${f.code}): ${f.stderr.trim().split('\n').pop()}`;
    else {
      const a = load(localFile),
        b = load(farmFile);
      const same =
        JSON.stringify(a.generations) === JSON.stringify(b.generations) &&
        JSON.stringify(a.best) === JSON.stringify(b.best);
      verdict = same ? 'finished, equal to the local run' : 'FINISHED BUT DIFFERENT from the local run';
      if (same) ok++;
    }
    process.stdout.write(`run ${i + 1}/${runs} (seed ${seed}): ${verdict}\n`);
  }
} finally {
  await Promise.all(workers.map((w) => kill(w)));
  await redis.stop();
}
process.stdout.write(
  `${ok} of ${runs} farm runs finished and equal to the local run (farm runs: ${farmSeconds.toFixed(1)} s in all)\n`,
);
process.exitCode = ok === runs ? 0 : 1;
