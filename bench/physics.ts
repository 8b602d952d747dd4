/**
 * Physics benchmarks: the raw floor (building a world and stepping it, with zero and with random
 * torques applied by direct calls) against the full evaluate() episode (decode, impulses, samples,
 * hashes, fitness). Reports medians; the machine is shared and noisy, so compare ratios.
 */
import { initPhysics } from '../src/sim/rapier.ts';
import { buildWorld } from '../src/sim/world.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { episodeSteps, randomGenome } from '../src/core/encodings.ts';
import { Rng } from '../src/core/rng.ts';
import { median, now } from './stats.ts';

/** µs per step of a bare world: no evaluate() bookkeeping, torques applied straight from a table. */
function rawStepUs(task: TaskConfig, torques: Float32Array | null): number {
  const rw = buildWorld(task);
  const steps = episodeSteps(task);
  const v = { x: 0, y: 0, z: 0 };
  const t0 = now();
  for (let s = 0; s < steps; s++) {
    if (torques) {
      for (let i = 0; i < rw.bodies.length; i++) {
        const o = (s * rw.bodies.length + i) * 3;
        v.x = torques[o]; v.y = torques[o + 1]; v.z = torques[o + 2];
        rw.bodies[i].applyTorqueImpulse(v, true);
      }
    }
    rw.world.step();
  }
  const us = ((now() - t0) * 1000) / steps;
  rw.world.free();
  return us;
}

export interface PhysicsBench { rawZeroUs: number; rawRandomUs: number; evaluateMs: number; evaluateUsPerStep: number; ratio: number; steps: number }

export async function benchPhysics(reps = 7): Promise<PhysicsBench> {
  await initPhysics();
  const task = resolveTask({ preset: 'walk-thesis' });
  const steps = episodeSteps(task);
  const rng = Rng.from(1, 'bench');
  const genomes = Array.from({ length: reps }, () => randomGenome(task, rng));
  // Random impulses of the same size the torque encoding applies (up to ~0.5 N·m·s per step).
  const torques = new Float32Array(steps * 17 * 3);
  for (let i = 0; i < torques.length; i++) torques[i] = rng.range(-0.3, 0.3);
  // Warm-up: the first episodes in a process run several times slower while WASM code is tiered up.
  for (let i = 0; i < 3; i++) { evaluate(genomes[0], task); rawStepUs(task, torques); }

  const zero = [], rand = [], evalMs = [];
  for (let r = 0; r < reps; r++) {
    zero.push(rawStepUs(task, null));
    rand.push(rawStepUs(task, torques));
    const t0 = now();
    evaluate(genomes[r], task);
    evalMs.push(now() - t0);
  }
  const rawRandomUs = median(rand), evaluateMs = median(evalMs);
  return { rawZeroUs: median(zero), rawRandomUs, evaluateMs, evaluateUsPerStep: (evaluateMs * 1000) / steps, ratio: (evaluateMs * 1000) / steps / rawRandomUs, steps };
}

export function printPhysics(b: PhysicsBench): void {
  console.log(`\nPhysics (one ragdoll, ${b.steps} steps of 1/60 s = one 10 s episode, medians)`);
  console.table({
    'raw step, zero actions': { value: b.rawZeroUs.toFixed(1), unit: 'µs/step' },
    'raw step, random torques': { value: b.rawRandomUs.toFixed(1), unit: 'µs/step' },
    'evaluate() episode': { value: b.evaluateMs.toFixed(1), unit: 'ms/episode' },
    'evaluate() per step': { value: b.evaluateUsPerStep.toFixed(1), unit: 'µs/step' },
    'evaluate / raw stepping': { value: b.ratio.toFixed(2), unit: 'x' },
    'simulated time / wall time': { value: (10_000 / b.evaluateMs).toFixed(0), unit: 'x real time' },
  });
}
