/**
 * `npx tsx bench/profile.ts [setup] [episodes] [task overrides as JSON]`: where a setup's episode
 * time goes. Runs 10 s episodes (bench/physics.ts's setups and genomes) with Rapier's own pipeline
 * profiler on (a measurement hook on the pipeline's step; the trajectory is untouched) and prints
 * per physics step: the whole evaluate() step, the pipeline step and its phases (broad phase,
 * narrow phase, island construction, solver: constraint assembly, velocity resolution, velocity
 * update, writeback), and what is left outside the pipeline (the controller, sensors, contact
 * queries, JS<->WASM crossings). For the function-level view run it under
 * `node --import tsx --cpu-prof bench/profile.ts ...`, which names the WASM functions by index.
 */
import { loadEngine, type Engine, rapierModule } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { resolveTask } from '../src/core/task.ts';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';

let engine: Engine;

export const PROFILE_SETUPS: Record<string, object> = {
  walk: { preset: 'walk', endOnFall: false },
  torque: { preset: 'reach', encoding: { name: 'torque' } },
  motor: { preset: 'reach', encoding: { name: 'motor', holdSteps: 6 } },
};

const PHASES = [
  'step',
  'collision_detection',
  'broad_phase',
  'narrow_phase',
  'island_construction',
  'solver',
  'velocity_assembly',
  'velocity_resolution',
  'velocity_update',
  'velocity_writeback',
  'user_changes',
] as const;
type Phase = (typeof PHASES)[number];

/** Wraps the raw pipeline's step to turn its profiler on and add up its phase timings (ms). */
function hookPipeline(): Record<Phase, number> & { calls: number } {
  const sums = Object.fromEntries(PHASES.map((p) => [p, 0])) as Record<Phase, number> & { calls: number };
  sums.calls = 0;
  const w = new (rapierModule(engine).World)({ x: 0, y: -9.81, z: 0 });
  const proto = Object.getPrototypeOf(w.physicsPipeline.raw) as Record<string, (...a: unknown[]) => unknown>;
  w.free();
  const step = proto.step;
  proto.step = function (this: Record<string, (...a: unknown[]) => number>, ...args: unknown[]) {
    this.set_profiler_enabled(true as unknown as never);
    const r = step.apply(this, args);
    for (const p of PHASES) sums[p] += this[`timing_${p}`]();
    sums.calls++;
    return r;
  };
  return sums;
}

const name = process.argv[2] ?? 'walk';
const episodes = Number(process.argv[3] ?? 10);
const extra = process.argv[4] ? JSON.parse(process.argv[4]) : {};
if (!PROFILE_SETUPS[name]) throw new Error(`unknown setup "${name}" (${Object.keys(PROFILE_SETUPS).join(', ')})`);
engine = await loadEngine(process.env.ENGINE || undefined);
const task = resolveTask({ ...PROFILE_SETUPS[name], ...extra, episodeSeconds: 10 });
const rng = Rng.from(1, 'bench');
const genomes = Array.from({ length: episodes }, () => randomGenome(task, rng));
evaluate(genomes[0], task, engine);
const sums = process.env.NO_HOOK ? null : hookPipeline();
const t0 = performance.now();
let steps = 0;
for (const g of genomes) steps += evaluate(g, task, engine).steps;
const ms = performance.now() - t0;
console.log(
  `${name} ${JSON.stringify(extra)}: ${(ms / (steps / task.stepHz)).toFixed(2)} ms per simulated second, ${((ms * 1000) / steps).toFixed(1)} µs per step over ${episodes} episodes`,
);
if (sums) {
  const us = (p: Phase) => ((sums[p] * 1000) / sums.calls).toFixed(1).padStart(6);
  const outside = (ms * 1000) / steps - (sums.step * 1000) / sums.calls;
  console.log(
    `  pipeline step ${us('step')} µs: collision detection ${us('collision_detection')} (broad ${us('broad_phase')}, narrow ${us('narrow_phase')}), islands ${us('island_construction')}, solver ${us('solver')} (assembly ${us('velocity_assembly')}, resolution ${us('velocity_resolution')}, update ${us('velocity_update')}, writeback ${us('velocity_writeback')}), user changes ${us('user_changes')}`,
  );
  console.log(
    `  outside the pipeline (controller, sensors, contact queries, crossings; profiler's own cost included): ${outside.toFixed(1)} µs per step`,
  );
}
