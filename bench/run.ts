/**
 * `npm run bench [physics|pool|browser|cma-es|farm [overhead|kill|throughput]] [-- --rounds N]`:
 * prints physics (every engine build side by side with MuJoCo; --rounds sets its interleaved
 * rounds, default 9), pool, browser-pool (per engine build) and CMA-ES convergence figures (farm
 * ones only when asked: they start a redis-server). The longer measurements run only when named,
 * with their own arguments after the name (each file's header says them): `evolve` (what each
 * search strategy finds; also `npm run bench:evolve`), `page` (the page's first-minute figures),
 * `profile` (where an episode's time goes), `scenario-units` (whole candidates against
 * (candidate, scenario) units), `solver-options` (what each solver option costs). A script, not
 * a test: speed is measured here and reported, never asserted in the test suite.
 */
import { benchBrowser } from './browser.ts';
import { benchCmaEs } from './cma-es.ts';
import { benchControl } from './control.ts';
import { benchFarm } from './farm.ts';
import { DEFAULT_ROUNDS, benchPhysics, printPhysics } from './physics.ts';
import { benchPool } from './pool.ts';

/** Measurements run only when named: their own scripts, given the arguments after the name. */
const NAMED: Record<string, string> = {
  evolve: './evolve.ts',
  page: './page.ts',
  profile: './profile.ts',
  'scenario-units': './scenario-units.ts',
  'solver-options': './solver-options.ts',
};
const named = NAMED[process.argv[2] ?? ''];
if (named) {
  // The script reads its arguments from process.argv as when run on its own.
  process.argv = [process.argv[0], new URL(named, import.meta.url).pathname, ...process.argv.slice(3)];
  await import(named);
} else {
  await sections();
}

async function sections(): Promise<void> {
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
    console.error(
      `error: unknown benchmark "${only}" (${[...SECTIONS, ...Object.keys(NAMED)].join(', ')}, or none for all but farm and the named ones)`,
    );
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
}
