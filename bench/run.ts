/**
 * `npm run bench [physics|pool|browser|cma-es|farm [overhead|kill|throughput]]`: prints physics
 * (side by side with MuJoCo), pool, browser-pool and CMA-ES convergence figures (farm ones only
 * when asked: they start a redis-server). A script, not a test: speed is measured here and
 * reported, never asserted in the test suite.
 */
import { benchBrowser } from './browser.ts';
import { benchCmaEs } from './cma-es.ts';
import { benchControl } from './control.ts';
import { benchFarm } from './farm.ts';
import { benchPhysics, printPhysics } from './physics.ts';
import { benchPool } from './pool.ts';

const SECTIONS = ['physics', 'control', 'pool', 'browser', 'cma-es', 'farm'];
const only = process.argv[2];
if (only && !SECTIONS.includes(only)) {
  console.error(`error: unknown benchmark "${only}" (${SECTIONS.join(', ')}, or none for all but farm)`);
  process.exit(2);
}
if (only === 'farm') {
  await benchFarm(process.argv[3]);
  process.exit(0);
}
if (!only || only === 'physics') printPhysics(await benchPhysics());
if (!only || only === 'control') await benchControl();
if (!only || only === 'pool') await benchPool();
if (!only || only === 'browser') await benchBrowser();
if (!only || only === 'cma-es') benchCmaEs();
