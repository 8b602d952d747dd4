/**
 * `npm run bench [physics|pool|browser|cma-es|farm [overhead|kill|throughput]] [-- --rounds N]`:
 * prints physics (every engine build side by side with MuJoCo; --rounds sets its interleaved
 * rounds, default 9), pool, browser-pool (per engine build) and CMA-ES convergence figures (farm
 * ones only when asked: they start a redis-server). A script, not a test: speed is measured here
 * and reported, never asserted in the test suite.
 */
import { benchBrowser } from './browser.ts';
import { benchCmaEs } from './cma-es.ts';
import { benchControl } from './control.ts';
import { benchFarm } from './farm.ts';
import { DEFAULT_ROUNDS, benchPhysics, printPhysics } from './physics.ts';
import { benchPool } from './pool.ts';

const SECTIONS = ['physics', 'control', 'pool', 'browser', 'cma-es', 'farm'];
// --rounds N anywhere after the section; the rest are positional.
const args = process.argv.slice(2);
const at = args.indexOf('--rounds');
const roundsArg = at >= 0 ? args.splice(at, 2)[1] : String(DEFAULT_ROUNDS);
const rounds = Number(roundsArg);
if (!Number.isInteger(rounds) || rounds < 1) {
  console.error(`error: --rounds needs a whole number above 0, got "${roundsArg ?? ''}"`);
  process.exit(2);
}
const only = args[0];
if (only && !SECTIONS.includes(only)) {
  console.error(`error: unknown benchmark "${only}" (${SECTIONS.join(', ')}, or none for all but farm)`);
  process.exit(2);
}
if (only === 'farm') {
  await benchFarm(args[1]);
  process.exit(0);
}
if (!only || only === 'physics') printPhysics(await benchPhysics({ rounds, log: (s) => console.log(`  ${s}`) }));
if (!only || only === 'control') await benchControl();
if (!only || only === 'pool') await benchPool();
if (!only || only === 'browser') await benchBrowser();
if (!only || only === 'cma-es') benchCmaEs();
