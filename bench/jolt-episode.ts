/**
 * One seeded Jolt episode of the lab (bench/jolt-lab.ts's episode: the motor task, new targets
 * within the joint ranges every 0.1 s, 60 Hz) and the hash of its final state, with no Node
 * APIs, so bench/jolt-browsers.ts runs the very same code in Node, Chromium and Firefox.
 */
import { JOINT_RANGES } from '../src/core/body/joints.ts';
import { PART_COUNT } from '../src/core/body/model.ts';
import { resolveTask } from '../src/core/task.ts';
import { Hasher } from '../src/core/util/hash.ts';
import { Rng } from '../src/core/util/rng.ts';
import { buildJoltRagdoll, loadJolt, type JoltSolver } from '../src/sim/jolt/ragdoll.ts';

export const SOLVERS: Array<[string, JoltSolver]> = [
  ['10 velocity / 2 position steps', { velocitySteps: 10, positionSteps: 2 }],
  ['4 velocity / 1 position steps', { velocitySteps: 4, positionSteps: 1 }],
  ['20 velocity / 4 position steps', { velocitySteps: 20, positionSteps: 4 }],
];

/** Per solver setting, per seed: the final state's hash (13 float32 per part, by bit pattern). */
export async function joltHashes(seeds: number[], seconds: number): Promise<string[][]> {
  const J = await loadJolt();
  const task = resolveTask({ preset: 'reach', encoding: { name: 'motor', holdSteps: 6 } });
  const steps = Math.round(seconds * task.stepHz);
  return SOLVERS.map(([, solver]) => seeds.map((seed) => {
    const rd = buildJoltRagdoll(J, task, solver);
    const rng = Rng.from(seed, 'jolt-lab-targets');
    const target = new Float32Array(PART_COUNT * 3);
    for (let s = 0; s < steps; s++) {
      if (s % 6 === 0) {
        for (let k = 0; k < PART_COUNT * 3; k++) target[k] = rng.range(JOINT_RANGES[k * 2], JOINT_RANGES[k * 2 + 1]);
        rd.setMotorTargets(target);
      }
      rd.step();
    }
    const h = new Hasher();
    for (const b of rd.bodies) {
      const t = b.translation(), q = b.rotation(), v = b.linvel(), w = b.angvel();
      for (const x of [t.x, t.y, t.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z]) h.f32bits(x);
    }
    rd.free();
    return h.hex();
  }));
}
