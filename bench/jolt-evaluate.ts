/**
 * The keep-or-drop figure for the Jolt family: full evaluate() (controller, sensors, foot
 * contacts, gait trace, fitness: everything a candidate costs) in CPU time per simulated second,
 * Rapier SIMD against the vendored Jolt build (src/sim/jolt/),
 * on the walking setup (the walk preset's balance controller) and the torque setup (the reach
 * preset with the torque encoding), 10 s episodes run to their end (no early stop, so a fall on
 * one engine does not shorten its episode). Rounds interleave the engines, alternating which
 * goes first; each round draws its genomes from a seeded stream, the same for both.
 * Each engine at its own settings: Rapier the encoding's (balance 4 x 2 PGS, torque 7 x 2), Jolt
 * its provisional 20 velocity / 4 position steps (src/sim/jolt/engine.ts).
 *
 *   nice -n 10 npx tsx bench/jolt-evaluate.ts [--rounds 9]
 */
import { loadavg } from 'node:os';
import { randomGenome } from '../src/core/control/encodings.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { Rng } from '../src/core/util/rng.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { JOLT_PACKAGE } from '../src/sim/jolt/package.ts';
import { initPhysics } from '../src/sim/engines.ts';
import { median } from './stats.ts';

const at = process.argv.indexOf('--rounds');
const ROUNDS = at > 0 ? Number(process.argv[at + 1]) : 9;
if (!Number.isInteger(ROUNDS) || ROUNDS < 1) throw new Error(`bench/jolt-evaluate.ts: --rounds needs a whole number above 0, got "${process.argv[at + 1]}"`);
const SECONDS = 10;

const SETUPS: Array<[string, TaskConfig]> = [
  ['walking setup (walk: balance)', resolveTask({ preset: 'walk', endOnFall: false, episodeSeconds: SECONDS })],
  ['torque (reach)', resolveTask({ preset: 'reach', encoding: { name: 'torque' }, endOnFall: false, episodeSeconds: SECONDS })],
];

const RAPIER_PACKAGE = '@dimforge/rapier3d-simd-compat';

/** CPU ms per simulated second of one evaluate() on the active engine. */
function cpuMsPerSimSecond(genome: Float32Array, task: TaskConfig): number {
  const t0 = process.cpuUsage();
  evaluate(genome, task);
  const t = process.cpuUsage(t0);
  return (t.user + t.system) / 1000 / task.episodeSeconds;
}

async function on(engine: 'rapier' | 'jolt'): Promise<void> {
  await initPhysics(engine === 'rapier' ? RAPIER_PACKAGE : JOLT_PACKAGE);
}

const ms: Record<string, { rapier: number[]; jolt: number[] }> = Object.fromEntries(SETUPS.map(([l]) => [l, { rapier: [], jolt: [] }]));
const loads: number[] = [];
// One warm-up episode of each, so neither engine's first-episode compile is timed.
for (const engine of ['rapier', 'jolt'] as const) {
  await on(engine);
  for (const [, task] of SETUPS) evaluate(randomGenome(task, Rng.from(0, 'warm-up')), task);
}
for (let r = 0; r < ROUNDS; r++) {
  loads.push(loadavg()[0]);
  const order = r % 2 === 0 ? (['rapier', 'jolt'] as const) : (['jolt', 'rapier'] as const);
  for (const engine of order) {
    await on(engine);
    for (const [label, task] of SETUPS) ms[label][engine].push(cpuMsPerSimSecond(randomGenome(task, Rng.from(r + 1, 'jolt-evaluate')), task));
  }
}
console.log(`evaluate() CPU ms per simulated second, medians of ${ROUNDS} interleaved rounds of ${SECONDS} s episodes run to their end; load ${Math.min(...loads).toFixed(1)}-${Math.max(...loads).toFixed(1)}`);
console.table(Object.fromEntries(SETUPS.map(([label]) => {
  const a = median(ms[label].rapier), b = median(ms[label].jolt);
  return [label, { 'rapier3d-simd': a.toFixed(2), 'jolt (20/4)': b.toFixed(2), 'jolt / rapier': `${(b / a).toFixed(2)}x` }];
})));
