/**
 * `npm run bench [physics|pool|farm [overhead|kill|throughput]]`: prints physics and pool
 * figures (farm ones only when asked: they start a redis-server). A script, not a test: speed
 * is measured here and reported, never asserted in the test suite.
 */
import { benchFarm } from './farm.ts';
import { benchPhysics, printPhysics } from './physics.ts';
import { benchPool } from './pool.ts';

const only = process.argv[2];
if (only && only !== 'physics' && only !== 'pool' && only !== 'farm') {
  console.error(`error: unknown benchmark "${only}" (physics, pool, farm, or none for physics and pool)`);
  process.exit(2);
}
if (only === 'farm') {
  await benchFarm(process.argv[3]);
  process.exit(0);
}
if (!only || only === 'physics') printPhysics(await benchPhysics());
if (!only || only === 'pool') await benchPool();
