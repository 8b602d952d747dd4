/**
 * The task's body setting (core/body/ranges.ts): absent it is the model, bit for bit; given, the
 * hips' sideways limits are Rapier's and the controllers' clamp both. Real Rapier.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { JOINTS, PART, PART_COUNT } from '../src/core/body/model.ts';
import { clampTargets, JOINT_RANGES } from '../src/core/body/joints.ts';
import { bodyJoints, jointRanges, MODEL_HIP_ABDUCTION, MODEL_HIP_ADDUCTION } from '../src/core/body/ranges.ts';
import { randomGenome } from '../src/core/control/encodings.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { Rng } from '../src/core/util/rng.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, rapierModule, type Engine } from '../src/sim/engines.ts';
import { buildWorld } from '../src/sim/world.ts';

let engine: Engine;
beforeAll(async () => {
  engine = await loadEngine();
});

const capture = resolveTask({ encoding: { name: 'capture' }, episodeSeconds: 2, endOnFall: false });
const withBody = (t: TaskConfig, body: TaskConfig['body']): TaskConfig => ({ ...t, body });

/**
 * The hips driven sideways toward targets about the pelvis's forward axis (rad; the left hip
 * abducts toward +, the right toward -) for 1.5 s with no gravity, so nothing but the joint (or
 * the other thigh) stops them: their angles then.
 */
function hipAngles(task: TaskConfig, left: number, right: number): { left: number; right: number } {
  const rw = buildWorld(rapierModule(engine), { ...task, gravity: 0 });
  try {
    const t = new Float32Array(PART_COUNT * 3);
    t[PART.thighL * 3] = left;
    t[PART.thighR * 3] = right;
    rw.setMotorTargets(t);
    for (let s = 0; s < 90; s++) rw.step();
    const about = (part: number) => {
      const p = rw.bodies[PART.pelvis].rotation(),
        c = rw.bodies[part].rotation();
      // conj(p) * c: the thigh's rotation in the pelvis's frame; its angle about local x.
      const x = p.w * c.x - p.x * c.w - p.y * c.z + p.z * c.y;
      const w = p.w * c.w + p.x * c.x + p.y * c.y + p.z * c.z;
      return 2 * Math.atan2(x, w);
    };
    return { left: about(PART.thighL), right: about(PART.thighR) };
  } finally {
    rw.free();
  }
}

describe('body setting absent: the model as it was', () => {
  it('gives the model joints and ranges themselves', () => {
    expect(bodyJoints(undefined)).toBe(JOINTS);
    expect(bodyJoints({})).toBe(JOINTS);
    expect(jointRanges(undefined)).toBe(JOINT_RANGES);
    expect(MODEL_HIP_ABDUCTION).toBe(0.7);
    expect(MODEL_HIP_ADDUCTION).toBe(0.3);
  });

  it('simulates bit for bit as without it, and as the model values given explicitly', () => {
    const genome = randomGenome(capture, Rng.from(7, 'joint-ranges'));
    const plain = evaluate(genome, capture, engine);
    const empty = evaluate(genome, withBody(capture, {}), engine);
    const same = evaluate(genome, withBody(capture, { hipAbduction: 0.7, hipAdduction: 0.3 }), engine);
    expect(plain.steps).toBe(120);
    expect(empty.stateHash).toBe(plain.stateHash);
    expect(empty.fitness).toBe(plain.fitness);
    expect(same.stateHash).toBe(plain.stateHash);
    expect(same.fitness).toBe(plain.fitness);
  });
});

describe('body setting in the task', () => {
  it('is kept as given and refused by name when out of range', () => {
    expect(resolveTask({ body: { hipAbduction: 0.79 } }).body).toEqual({ hipAbduction: 0.79 });
    expect(resolveTask({}).body).toBeUndefined();
    expect(() => resolveTask({ body: { hipAbduction: 2 } })).toThrow(/^task\.body\.hipAbduction: Too big/m);
    expect(() => resolveTask({ body: { knee: 1 } } as never)).toThrow(/task\.body/);
  });
});

describe('body setting given: the hips reach the new limit', () => {
  it('Rapier stops the hip at the model limit without it and at the wider one with it', () => {
    const model = hipAngles(capture, 1.3, -1.3);
    const wide = hipAngles(withBody(capture, { hipAbduction: 1.0 }), 1.3, -1.3);
    // Driven past both limits: each hip rests at its joint's limit (the solver lets it a little past).
    expect(Math.abs(model.left - 0.7)).toBeLessThan(0.05);
    expect(Math.abs(model.right + 0.7)).toBeLessThan(0.05);
    expect(Math.abs(wide.left - 1.0)).toBeLessThan(0.05);
    expect(Math.abs(wide.right + 1.0)).toBeLessThan(0.05);
    // Adduction (the thigh across the other) follows its own setting: the left thigh driven
    // across while the right one swings out of its way (both toward +z).
    const across = (t: TaskConfig) => hipAngles(t, -0.9, -0.9);
    expect(Math.abs(across(capture).left + 0.3)).toBeLessThan(0.05);
    const inward = across(withBody(capture, { hipAdduction: 0.5 }));
    expect(Math.abs(inward.left + 0.5)).toBeLessThan(0.05);
    expect(Math.abs(inward.right + 0.7)).toBeLessThan(0.05);
  });

  it('the targets clamp follows the setting, mirrored on the two hips, and nothing else moves', () => {
    const ranges = jointRanges({ hipAbduction: 1.0, hipAdduction: 0.45 });
    const t = new Float32Array(PART_COUNT * 3).fill(3);
    const u = new Float32Array(PART_COUNT * 3).fill(-3);
    clampTargets(t, ranges);
    clampTargets(u, ranges);
    expect(t[PART.thighL * 3]).toBe(Math.fround(1.0));
    expect(u[PART.thighL * 3]).toBe(Math.fround(-0.45));
    expect(t[PART.thighR * 3]).toBe(Math.fround(0.45));
    expect(u[PART.thighR * 3]).toBe(Math.fround(-1.0));
    const t0 = new Float32Array(PART_COUNT * 3).fill(3);
    clampTargets(t0);
    expect(t0[PART.thighL * 3]).toBe(Math.fround(0.7));
    for (let i = 0; i < PART_COUNT * 3; i++)
      if (i !== PART.thighL * 3 && i !== PART.thighR * 3) expect(t[i]).toBe(t0[i]);
  });
});

describe("the capture controller's targets follow the task's range", () => {
  /** The largest outward (abduction) target either hip is given in a stand pushed hard to its right. */
  function widestStep(body: TaskConfig['body']): number {
    const task: TaskConfig = {
      ...resolveTask({ preset: 'stand-still', episodeSeconds: 5 }),
      scenarios: undefined,
      aggregate: undefined,
      scenarioGate: undefined,
      pushes: [{ at: 2, part: 'pelvis', force: { x: 0, y: 0, z: 250 }, seconds: 0.2 }],
      ...(body ? { body } : {}),
    };
    const r = evaluate(new Float32Array(25), task, engine, { record: true });
    const t = r.motorTargets!;
    let widest = 0;
    for (let f = 0; f < t.length / (PART_COUNT * 3); f++)
      widest = Math.max(widest, t[f * PART_COUNT * 3 + PART.thighL * 3], -t[f * PART_COUNT * 3 + PART.thighR * 3]);
    return widest;
  }

  it('the nominal stand pushed 250 N sideways asks for the whole range: 0.7 rad in the model, 0.79 with the setting', () => {
    expect(widestStep(undefined)).toBe(Math.fround(0.7));
    expect(widestStep({ hipAbduction: 0.79 })).toBe(Math.fround(0.79));
  });
});
