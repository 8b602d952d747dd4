/**
 * The keep-or-drop figure for the Jolt family alone: bench/physics.ts on the two setups the
 * rule names (the walk preset's balance controller, the reach preset with the torque encoding),
 * every engine build and MuJoCo native interleaved round by round, full evaluate() in CPU time per
 * simulated second, 10 s episodes run to their end; no raw floor. `npm run bench physics` gives
 * the same figures with every setup. Run it twice (two processes) for the rule's ">= 2 processes".
 *
 *   nice -n 5 npx tsx bench/jolt-evaluate.ts [--rounds 9]
 */
import { DEFAULT_ROUNDS, benchPhysics, printPhysics } from './physics.ts';

const at = process.argv.indexOf('--rounds');
const rounds = at > 0 ? Number(process.argv[at + 1]) : DEFAULT_ROUNDS;
if (!Number.isInteger(rounds) || rounds < 1) throw new Error(`bench/jolt-evaluate.ts: --rounds needs a whole number above 0, got "${process.argv[at + 1]}"`);

printPhysics(await benchPhysics({ rounds, setups: ['walking', 'torque'], raw: false, log: (s) => console.log(s) }));
