/**
 * The engine contract (src/sim/engine.ts) on every engine build, and the task.solver options that
 * act on what Rapier computes (selfContacts). Real Rapier, short episodes.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { PART, PART_COUNT } from '../src/core/body/model.ts';
import { randomGenome } from '../src/core/control/encodings.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { Rng } from '../src/core/util/rng.ts';
import { Hasher } from '../src/core/util/hash.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { ENGINE_BUILDS, loadEngine, rapierModule, type Engine } from '../src/sim/engines.ts';
import { buildWorld, type RagdollWorld } from '../src/sim/world.ts';

const walk = resolveTask({ preset: 'walk', episodeSeconds: 2, endOnFall: false });
const withContacts = (t: TaskConfig, selfContacts: 'all' | 'lowerLegs'): TaskConfig => ({
  ...t,
  solver: { ...t.solver!, selfContacts },
});

/** Every body's pose after each of `steps` steps, hashed. */
function trajectoryHash(engine: Engine, step: (rw: RagdollWorld) => void, task: TaskConfig, steps: number): string {
  const rw = buildWorld(rapierModule(engine), task);
  const h = new Hasher();
  try {
    for (let s = 0; s < steps; s++) {
      // Some torque so the bodies move and collide.
      rw.bodies[PART.upperArmL].applyTorqueImpulse({ x: 0.4, y: 0, z: 0.2 }, true);
      rw.bodies[PART.thighR].applyTorqueImpulse({ x: -0.5, y: 0, z: 0.3 }, true);
      step(rw);
      for (const b of rw.bodies) {
        const p = b.translation(),
          q = b.rotation();
        h.f32bits(p.x).f32bits(p.y).f32bits(p.z).f32bits(q.x).f32bits(q.y).f32bits(q.z).f32bits(q.w);
      }
    }
  } finally {
    rw.free();
  }
  return h.hex();
}

/** Part pairs (i < j) with a contact manifold after `steps` steps of a stand with no actions. */
function contactPairs(engine: Engine, task: TaskConfig, steps: number): Set<string> {
  const rw = buildWorld(rapierModule(engine), task);
  try {
    for (let s = 0; s < steps; s++) rw.step();
    const pairs = new Set<string>();
    for (let i = 0; i < PART_COUNT; i++) {
      for (let j = i + 1; j < PART_COUNT; j++) {
        let any = false;
        rw.world.contactPair(rw.colliders[i], rw.colliders[j], (m) => {
          if (m.numContacts() > 0) any = true;
        });
        if (any) pairs.add(`${i}-${j}`);
      }
    }
    return pairs;
  } finally {
    rw.free();
  }
}

describe.each(ENGINE_BUILDS.map((b) => b.package))('engine contract: %s', (pkg) => {
  let engine: Engine;
  beforeAll(async () => {
    engine = await loadEngine(pkg);
  });

  it('the build names its family and builds a ragdoll of every part that steps, reads and frees', () => {
    const build = ENGINE_BUILDS.find((b) => b.package === pkg)!;
    expect(build.family).toBe('rapier');
    expect(engine.family).toBe('rapier');
    expect(engine.id.startsWith(`${pkg}@`)).toBe(true);
    const sim = engine.buildRagdoll(walk);
    try {
      expect(sim.bodies).toHaveLength(PART_COUNT);
      expect(sim.motorGains).not.toBeNull();
      const y0 = sim.bodies[PART.head].translation().y;
      const target = new Float32Array(PART_COUNT * 3);
      target[PART.thighL * 3 + 2] = 1.2;
      sim.setMotorTargets(target);
      for (let s = 0; s < 30; s++) sim.step();
      // The motor lifted the left thigh forward; the feet stand on the ground.
      const knee = sim.bodies[PART.shinL].translation();
      expect(knee.x).toBeGreaterThan(0.05);
      expect(sim.touchesGround(PART.footR)).toBe(true);
      expect(sim.touchesGround(PART.head)).toBe(false);
      expect(sim.bodies[PART.head].translation().y).not.toBe(y0);
    } finally {
      sim.free();
    }
  });

  it("the contract's step is World.step bit for bit (the same pipeline call, without the handle re-mapping)", () => {
    for (const contacts of ['all', 'lowerLegs'] as const) {
      const task = withContacts(walk, contacts);
      expect(trajectoryHash(engine, (rw) => rw.step(), task, 90)).toBe(
        trajectoryHash(engine, (rw) => rw.world.step(), task, 90),
      );
    }
  });
});

describe('task.solver.selfContacts', () => {
  let engine: Engine;
  beforeAll(async () => {
    engine = await loadEngine();
  });

  it("'all' and absent are the same physics: every stored task replays unchanged", () => {
    const g = randomGenome(walk, Rng.from(3));
    const { selfContacts: _, ...solver } = withContacts(walk, 'all').solver!;
    expect(evaluate(g, withContacts(walk, 'all'), engine)).toEqual(evaluate(g, { ...walk, solver }, engine));
  });

  it("'lowerLegs' drops the arm-torso and thigh-thigh pairs that 'all' keeps in contact all along, and changes the trajectory", () => {
    const all = contactPairs(engine, withContacts(walk, 'all'), 20);
    const lower = contactPairs(engine, withContacts(walk, 'lowerLegs'), 20);
    const pair = (a: number, b: number) => `${Math.min(a, b)}-${Math.max(a, b)}`;
    // Within the 0.1 m prediction distance from the first step: an upper arm and the abdomen, the
    // thighs (jointed neighbours such as an upper arm and the chest never collide).
    expect(all.has(pair(PART.upperArmL, PART.abdomen)), [...all].join(' ')).toBe(true);
    expect(all.has(pair(PART.thighL, PART.thighR))).toBe(true);
    expect(lower.has(pair(PART.upperArmL, PART.abdomen))).toBe(false);
    expect(lower.has(pair(PART.thighL, PART.thighR))).toBe(false);
    // What it keeps: the lower legs against each other.
    expect(lower.has(pair(PART.shinL, PART.shinR))).toBe(all.has(pair(PART.shinL, PART.shinR)));
    expect(all.has(pair(PART.shinL, PART.shinR))).toBe(true);
    for (const p of lower) {
      const [a, b] = p.split('-').map(Number);
      const lowerLeg = (x: number) => [PART.shinL, PART.footL, PART.shinR, PART.footR].indexOf(x);
      expect(lowerLeg(a) >= 0 && lowerLeg(b) >= 0 && lowerLeg(a) < 2 !== lowerLeg(b) < 2, `pair ${p}`).toBe(true);
    }
    const g = randomGenome(walk, Rng.from(3));
    expect(evaluate(g, withContacts(walk, 'lowerLegs'), engine).stateHash).not.toBe(
      evaluate(g, withContacts(walk, 'all'), engine).stateHash,
    );
  });

  it('a bad value is refused with the field named', () => {
    expect(() => resolveTask({ preset: 'walk', solver: { ...walk.solver, selfContacts: 'arms' } })).toThrow(
      /solver\.selfContacts/,
    );
  });
});
