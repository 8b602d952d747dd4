/**
 * `npm run bench [physics|pool]`: prints physics and pool figures. A script, not a test: speed
 * is measured here and reported, never asserted in the test suite.
 */
import { benchPhysics, printPhysics } from './physics.ts';
import { benchPool } from './pool.ts';

const only = process.argv[2];
if (only && only !== 'physics' && only !== 'pool') {
  console.error(`error: unknown benchmark "${only}" (physics, pool, or none for both)`);
  process.exit(2);
}
if (!only || only === 'physics') printPhysics(await benchPhysics());
if (!only || only === 'pool') await benchPool();
