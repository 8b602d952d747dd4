/**
 * `npm run bench [physics|pool|browser|farm [overhead|kill|throughput]]`: prints physics (side by
 * side with MuJoCo), pool and browser-pool figures (farm ones only when asked: they start a
 * redis-server). A script, not a test: speed is measured here and reported, never asserted in
 * the test suite.
 */
import { benchBrowser } from './browser.ts';
import { benchFarm } from './farm.ts';
import { benchPhysics, printPhysics } from './physics.ts';
import { benchPool } from './pool.ts';

const only = process.argv[2];
if (only && only !== 'physics' && only !== 'pool' && only !== 'browser' && only !== 'farm') {
  console.error(`error: unknown benchmark "${only}" (physics, pool, browser, farm, or none for physics, pool and browser)`);
  process.exit(2);
}
if (only === 'farm') {
  await benchFarm(process.argv[3]);
  process.exit(0);
}
if (!only || only === 'physics') printPhysics(await benchPhysics());
if (!only || only === 'pool') await benchPool();
if (!only || only === 'browser') await benchBrowser();
