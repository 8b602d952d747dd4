/**
 * `npm run bench`: prints physics and pool figures. A script, not a test: speed is measured
 * here and reported, never asserted in the test suite.
 */
import { existsSync } from 'node:fs';
import { benchPhysics, printPhysics } from './physics.ts';

const only = process.argv[2];
if (!only || only === 'physics') printPhysics(await benchPhysics());
if ((!only || only === 'pool') && existsSync(new URL('./pool.ts', import.meta.url))) {
  const { benchPool } = await import('./pool.ts');
  await benchPool();
}
