/**
 * `node --import tsx --cpu-prof --cpu-prof-dir DIR bench/profile.ts [setup] [episodes]`: runs
 * episodes of one setup under V8's CPU profiler (which names WASM functions), for
 * bench/profile-report.ts to break down. Setups as bench/physics.ts's.
 */
import { initPhysics } from '../src/sim/rapier.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { resolveTask } from '../src/core/task.ts';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';

const SETUPS: Record<string, object> = {
  walk: { preset: 'walk', endOnFall: false },
  torque: { preset: 'reach', encoding: { name: 'torque' } },
  motor: { preset: 'reach', encoding: { name: 'motor', holdSteps: 6 } },
};
const name = process.argv[2] ?? 'walk';
const episodes = Number(process.argv[3] ?? 10);
const extra = process.argv[4] ? JSON.parse(process.argv[4]) : {};
if (!SETUPS[name]) throw new Error(`unknown setup "${name}" (${Object.keys(SETUPS).join(', ')})`);
await initPhysics(process.env.ENGINE || undefined);
const task = resolveTask({ ...SETUPS[name], ...extra, episodeSeconds: 10 });
const rng = Rng.from(1, 'bench');
const genomes = Array.from({ length: episodes }, () => randomGenome(task, rng));
evaluate(genomes[0], task);
const t0 = performance.now();
let steps = 0;
for (const g of genomes) steps += evaluate(g, task).steps;
const ms = performance.now() - t0;
console.log(`${name}: ${(ms / (steps / task.stepHz)).toFixed(2)} ms per simulated second over ${episodes} episodes (${steps} steps)`);
