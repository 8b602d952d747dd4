/**
 * The ragdoll in the vendored Jolt build (src/sim/jolt/ragdoll.ts, vendor/jolt/): the artefact is
 * the one its build record names, episodes repeat bit for bit, joints hold together, motors reach
 * their targets with the model's sign conventions and the asymmetric limits hold. Real Jolt WASM,
 * short episodes.
 */
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { JOINTS, PART, PART_COUNT, PARTS } from '../src/core/body/model.ts';
import { JOINT_RANGES } from '../src/core/body/joints.ts';
import { resolveTask } from '../src/core/task.ts';
import { groundHeight, groundModel } from '../src/core/scenario/ground.ts';
import { Rng } from '../src/core/util/rng.ts';
import { Hasher } from '../src/core/util/hash.ts';
import { buildJoltRagdoll, loadJolt, quatFromRotationVector, type JoltModule, type JoltRagdoll } from '../src/sim/jolt/ragdoll.ts';
import { JOLT_VERSION, loadJoltEngine } from '../src/sim/jolt/engine.ts';
import { initPhysics } from '../src/sim/engines.ts';
import { buildWorld } from '../src/sim/world.ts';
import { rotate } from './fixtures/pose-math.ts';

const task = resolveTask({ preset: 'reach', encoding: { name: 'motor', holdSteps: 6 } });
const SOLVER = { velocitySteps: 10, positionSteps: 2 };
let J: JoltModule;
beforeAll(async () => { J = await loadJolt(); });

type Q = [number, number, number, number];
const q4 = (r: { x: number; y: number; z: number; w: number }): Q => [r.x, r.y, r.z, r.w];

/** Distance (m) between a joint's anchor as carried by its parent and by its child. */
function anchorGap(rd: JoltRagdoll, k: number): number {
  const j = JOINTS[k];
  const end = (i: number) => {
    const b = rd.bodies[i], p = b.translation(), c = PARTS[i].center;
    const w = rotate(q4(b.rotation()), [j.anchor[0] - c[0], j.anchor[1] - c[1], j.anchor[2] - c[2]]);
    return [p.x + w[0], p.y + w[1], p.z + w[2]];
  };
  const a = end(j.parent), b = end(j.child);
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/** The child's rotation relative to its parent (world frame = model frame at rest). */
function relative(rd: JoltRagdoll, parent: number, child: number): Q {
  const [ax, ay, az, aw] = q4(rd.bodies[parent].rotation()), [bx, by, bz, bw] = q4(rd.bodies[child].rotation());
  // conj(a) * b
  return [aw * bx - ax * bw - ay * bz + az * by, aw * by + ax * bz - ay * bw - az * bx, aw * bz - ax * by + ay * bx - az * bw, aw * bw + ax * bx + ay * by + az * bz];
}

/** A random-target episode; per step the hash of every part's pose, and the worst anchor gap. */
function episode(seed: number, steps: number): { hash: string; worstGap: number } {
  const rd = buildJoltRagdoll(J, task, SOLVER);
  const rng = Rng.from(seed, 'jolt-test-targets');
  const target = new Float32Array(PART_COUNT * 3);
  const h = new Hasher();
  let worstGap = 0;
  try {
    for (let s = 0; s < steps; s++) {
      if (s % 6 === 0) {
        for (let k = 0; k < PART_COUNT * 3; k++) target[k] = rng.range(JOINT_RANGES[k * 2], JOINT_RANGES[k * 2 + 1]);
        rd.setMotorTargets(target);
      }
      rd.bodies[PART.chest].applyTorqueImpulse({ x: 0.3, y: 0, z: -0.2 }, true);
      rd.step();
      for (const b of rd.bodies) {
        const p = b.translation(), q = b.rotation();
        h.f32bits(p.x).f32bits(p.y).f32bits(p.z).f32bits(q.x).f32bits(q.y).f32bits(q.z).f32bits(q.w);
      }
      for (let k = 0; k < JOINTS.length; k++) worstGap = Math.max(worstGap, anchorGap(rd, k));
    }
  } finally {
    rd.free();
  }
  return { hash: h.hex(), worstGap };
}

/** Holds one set of targets for `steps` steps and returns the ragdoll (caller frees it). */
function hold(targets: Record<number, [number, number, number]>, steps: number): JoltRagdoll {
  const rd = buildJoltRagdoll(J, task, SOLVER);
  const t = new Float32Array(PART_COUNT * 3);
  for (const [part, v] of Object.entries(targets)) t.set(v, Number(part) * 3);
  rd.setMotorTargets(t);
  for (let s = 0; s < steps; s++) rd.step();
  return rd;
}

describe('vendored Jolt build', () => {
  it('is the file its build record and README name', () => {
    const dir = new URL('../vendor/jolt/', import.meta.url);
    const record = JSON.parse(readFileSync(new URL('build.json', dir), 'utf8')) as { artefact: string; sha256: string; bytes: number };
    const bytes = readFileSync(new URL(record.artefact, dir));
    expect(bytes.length).toBe(record.bytes);
    expect(createHash('sha256').update(bytes).digest('hex')).toBe(record.sha256);
    expect(readFileSync(new URL('README.md', dir), 'utf8')).toContain(record.sha256);
  });
});

describe('Jolt ragdoll', () => {
  it('repeats an episode bit for bit, and another seed gives another trajectory', () => {
    const a = episode(1, 90), b = episode(1, 90), c = episode(2, 90);
    expect(b.hash).toBe(a.hash);
    expect(c.hash).not.toBe(a.hash);
  });

  it('keeps every joint together while random targets throw it about', () => {
    // Measured 4.4 cm worst here (the chest's impulses on top of full-strength targets; Rapier's
    // worst in tests/joint-integrity.test.ts is 3.5 cm); a misplaced anchor or frame gives
    // decimetres.
    expect(episode(3, 120).worstGap).toBeLessThan(0.08);
  });

  it('drives an elbow hinge to its target about +z (forearm folds forward)', () => {
    const rd = hold({ [PART.forearmL]: [0, 0, 1.2] }, 30);
    try {
      const r = relative(rd, PART.upperArmL, PART.forearmL);
      expect(2 * Math.atan2(r[2], r[3])).toBeGreaterThan(0.9);
      expect(2 * Math.atan2(r[2], r[3])).toBeLessThan(1.35);
    } finally { rd.free(); }
  });

  it('drives a shoulder about the model axes: z swings the arm forward, x raises the left arm outward', () => {
    for (const [axis, angle] of [[2, 1.0], [0, 0.8]] as const) {
      const t: [number, number, number] = [0, 0, 0];
      t[axis] = angle;
      const rd = hold({ [PART.upperArmL]: t }, 30);
      try {
        const r = relative(rd, PART.chest, PART.upperArmL);
        const about = 2 * Math.atan2(r[axis], r[3]); // the rotation's component about that axis
        expect(about).toBeGreaterThan(angle - 0.3);
        expect(about).toBeLessThan(angle + 0.3);
      } finally { rd.free(); }
    }
  });

  it('holds the knee within its one-sided limit when driven past it', () => {
    // The knee folds backward only ([-2.4, 0] about +z): a forward target leaves it straight.
    const rd = hold({ [PART.shinL]: [0, 0, 1.0] }, 30);
    try {
      const r = relative(rd, PART.thighL, PART.shinL);
      expect(2 * Math.atan2(r[2], r[3])).toBeLessThan(0.05);
    } finally { rd.free(); }
  });

  it('reports ground contacts: the standing feet touch, the head and hands do not', () => {
    const rd = hold({}, 10);
    try {
      const touching = PARTS.map((_, i) => rd.touchesGround(i));
      expect(touching[PART.footL] && touching[PART.footR]).toBe(true);
      expect(touching.filter(Boolean).length).toBe(2);
    } finally { rd.free(); }
    // Lying down after a fall, more than the feet touch.
    const fallen = hold({ [PART.shinL]: [0, 0, -2.4], [PART.shinR]: [0, 0, -2.4] }, 180);
    try {
      expect(PARTS.filter((_, i) => fallen.touchesGround(i)).length).toBeGreaterThan(2);
    } finally { fallen.free(); }
  });

  // The ground's surface, probed by rays straight down, is groundHeight's (the model the fall
  // test, the gait report and the page read): a slope and bumps, away from the ragdoll.
  it.each([
    ['slope 8 deg', { kind: 'slope', degrees: 8 }],
    ['slope -5 deg', { kind: 'slope', degrees: -5 }],
    ['bumps 5 cm', { kind: 'bumps', amplitude: 0.05, wavelength: 1.5, seed: 3 }],
  ] as const)('builds the ground groundHeight describes: %s', (_label, ground) => {
    const t = resolveTask({ preset: 'reach', encoding: { name: 'motor' }, ground, start: { x: 1, z: -2 }, target: { x: 7, z: 4 } });
    const model = groundModel(t);
    const rd = buildJoltRagdoll(J, t, SOLVER);
    const q = rd.jolt.GetPhysicsSystem().GetNarrowPhaseQuery();
    const keep = [new J.RayCastSettings(), new J.CastRayClosestHitCollisionCollector(), new J.BroadPhaseLayerFilter(), new J.ObjectLayerFilter(), new J.BodyFilter(), new J.ShapeFilter()];
    const [settings, hit, ...filters] = keep;
    let worst = 0, probes = 0;
    try {
      const dx = Math.SQRT1_2, dz = Math.SQRT1_2;
      for (let along = 1.5; along < 30; along += 0.37) {
        for (let across = -3.5; across <= 3.5; across += 0.61) {
          const x = 1 + along * dx - across * dz, z = -2 + along * dz + across * dx;
          const h = groundHeight(model, x, z);
          const ray = new J.RRayCast(new J.RVec3(x, h + 1, z), new J.Vec3(0, -2, 0));
          hit.Reset();
          q.CastRay(ray, settings, hit, ...filters);
          J.destroy(ray);
          expect(hit.HadHit()).toBe(true);
          worst = Math.max(worst, Math.abs(h + 1 - 2 * hit.mHit.mFraction - h));
          probes++;
        }
      }
    } finally {
      for (const o of keep) J.destroy(o);
      rd.free();
    }
    expect(probes).toBeGreaterThan(700);
    // float32 vertices and ray fractions: a few micrometres.
    expect(worst).toBeLessThan(2e-5);
  });
});

describe('Jolt engine (the contract)', () => {
  it('names the vendored build it loads', async () => {
    const record = JSON.parse(readFileSync(new URL('../vendor/jolt/build.json', import.meta.url), 'utf8')) as { joltPhysicsJs: { version: string }; joltPhysics: { version: string } };
    const engine = await loadJoltEngine();
    expect(engine.family).toBe('jolt');
    expect(JOLT_VERSION.startsWith(`${record.joltPhysicsJs.version}+jolt-${record.joltPhysics.version}+`)).toBe(true);
    // The version names the steps table too (a task does not record Jolt's steps): a run made
    // at other steps, or before the table, is refused rather than replayed on other physics.
    expect(engine.version).toMatch(new RegExp(`^${JOLT_VERSION.replace(/[.+]/g, '\\$&')}\\+steps-[0-9a-f]{8}$`));
    await expect(initPhysics(`jolt-physics-simd-det@${JOLT_VERSION}`)).rejects.toThrow(/is not installed/);
    engine.buildRagdoll(task).free();
  });

  it('gives the motors the stiffness, damping and caps world.ts gives Rapier', async () => {
    await initPhysics('@dimforge/rapier3d-simd-compat');
    const rw = buildWorld(task), rd = buildJoltRagdoll(J, task, SOLVER);
    try {
      expect(rd.motorGains).not.toBeNull();
      expect(rd.motorGains).toEqual(rw.motorGains);
    } finally { rw.free(); rd.free(); }
  });

  it('refuses a second live world of one module instance, and builds again once it is freed', () => {
    const first = buildJoltRagdoll(J, task, SOLVER);
    expect(() => buildJoltRagdoll(J, task, SOLVER)).toThrow(/still alive: free\(\) it/);
    first.free();
    buildJoltRagdoll(J, task, SOLVER).free();
  });
});

describe('quatFromRotationVector', () => {
  it('matches the closed form within float64 rounding, with no Math.sin on the sim path', () => {
    for (const [x, y, z] of [[0.3, 0, 0], [0, -1.2, 0], [1.6, 0.9, 2.4], [-0.01, 0.02, 0.005], [2.9, -1.1, 0.4]]) {
      const q = quatFromRotationVector(x, y, z);
      const a = Math.hypot(x, y, z), s = Math.sin(a / 2) / a;
      expect(q.x).toBeCloseTo(x * s, 12);
      expect(q.y).toBeCloseTo(y * s, 12);
      expect(q.z).toBeCloseTo(z * s, 12);
      expect(q.w).toBeCloseTo(Math.cos(a / 2), 12);
    }
    expect(quatFromRotationVector(0, 0, 0)).toEqual({ x: 0, y: 0, z: 0, w: 1 });
  });
});
