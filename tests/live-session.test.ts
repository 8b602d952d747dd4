/**
 * Play mode's live simulation (sim/live-session.ts): with nobody pushing or steering it is the
 * episode evaluate() simulates, pose for pose; a push or a moved flag changes what follows.
 */
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { FRAME_FLOATS } from '../src/core/body/pose.ts';
import { PART } from '../src/core/body/model.ts';
import { decodeGenome } from '../src/core/runfile/codec.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { LiveSession } from '../src/sim/live-session.ts';
import { Hasher } from '../src/core/util/hash.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';

let engine: Engine;

const walker = JSON.parse(readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8')) as {
  config: { task: TaskConfig };
  best: Array<{ genome: string }>;
};
const genome = decodeGenome(walker.best[0].genome);

/** Every frame of a live session from its spawn pose, `steps` steps, as one recording. */
function livePoses(s: LiveSession, steps: number, each: (step: number) => void = () => {}): Float32Array {
  const out = new Float32Array((steps + 1) * FRAME_FLOATS);
  s.pose(out.subarray(0, FRAME_FLOATS));
  for (let k = 1; k <= steps; k++) {
    each(k - 1);
    s.advance(1);
    s.pose(out.subarray(k * FRAME_FLOATS, (k + 1) * FRAME_FLOATS));
  }
  return out;
}

beforeAll(async () => {
  engine = await loadEngine();
});

/** Every float's bits, in order. */
function poseHash(poses: Float32Array): string {
  const h = new Hasher();
  for (const x of poses) h.f32bits(x);
  return h.hex();
}

describe('LiveSession', () => {
  it('is the Episode evaluate() scores: left alone it walks the recording pose for pose, task pushes included (robust-walk scenario, 1.5 s)', () => {
    // The robust-walk preset's scenarios on the balance controller (examples/walker.json's genome).
    const task = resolveTask({
      preset: 'robust-walk',
      encoding: { name: 'balance' },
      episodeSeconds: 1.5,
      scenarios: [
        { name: 'flat' },
        { name: 'pushed', pushes: [{ at: 0.5, part: 'pelvis', force: { x: 0, y: 0, z: 300 }, seconds: 0.2 }] },
      ],
    });
    const rec = evaluate(genome, task, engine, { record: true, scenario: 1 });
    const s = new LiveSession(engine, genome, task, 1);
    try {
      const live = livePoses(s, 90);
      expect(poseHash(live)).toBe(poseHash(rec.poses));
      expect(live).toEqual(rec.poses);
      expect(s.fallen()).toBe(false);
      // The push mattered: the flat scenario's recording differs.
      const flat = evaluate(genome, task, engine, { record: true, scenario: 0 });
      expect(poseHash(flat.poses)).not.toBe(poseHash(rec.poses));
    } finally {
      s.free();
    }
  });

  it('a push through push() is the same impulse as a task push at that step', () => {
    const task = { ...walker.config.task, episodeSeconds: 1.5 };
    const pushed: TaskConfig = {
      ...task,
      pushes: [{ at: 0.5, part: 'pelvis', force: { x: 0, y: 0, z: 250 }, seconds: 0.2 }],
    };
    const rec = evaluate(genome, pushed, engine, { record: true });
    const s = new LiveSession(engine, genome, task);
    try {
      const poses = livePoses(s, 90, (step) => {
        if (step === 30) s.push(PART.pelvis, { x: 0, y: 0, z: 250 }, 0.2);
      });
      expect(poses).toEqual(rec.poses);
      const plain = evaluate(genome, task, engine, { record: true });
      expect(poses.subarray(31 * FRAME_FLOATS)).not.toEqual(plain.poses.subarray(31 * FRAME_FLOATS));
    } finally {
      s.free();
    }
  });

  it('steer() moves the flag: the walker heads for the new place instead', () => {
    const task = walker.config.task;
    const straight = new LiveSession(engine, genome, task),
      turned = new LiveSession(engine, genome, task);
    try {
      straight.advance(60);
      turned.advance(60);
      // A flag 1 m to the side of the one 10 m ahead (the shipped walker falls in sharper turns).
      turned.steer({ x: 10, z: -1 });
      straight.advance(300);
      turned.advance(300);
      const z = (s: LiveSession) => s.pose()[PART.pelvis * 7 + 2];
      // Straight on it drifts to +z; heading for the moved flag it walks toward -z.
      expect(z(straight) - z(turned)).toBeGreaterThan(0.5);
      expect(turned.fallen()).toBe(false);
    } finally {
      straight.free();
      turned.free();
    }
  });

  it('refuses what it cannot play, in one line naming the field', () => {
    expect(() => new LiveSession(engine, genome, resolveTask({ preset: 'stand' }))).toThrow(
      /play mode needs the balance( or [\w-]+)* encoding/,
    );
    expect(() => new LiveSession(engine, genome.subarray(1), walker.config.task)).toThrow(/genome has \d+ floats/);
    expect(() => new LiveSession(engine, genome, walker.config.task, 1)).toThrow(/scenario 1 does not exist/);
    const s = new LiveSession(engine, genome, walker.config.task);
    try {
      expect(() => s.push(99, { x: 0, y: 0, z: 1 }, 0.2)).toThrow(/push part 99/);
      expect(() => s.push(0, { x: NaN, y: 0, z: 1 }, 0.2)).toThrow(/push force component NaN/);
      expect(() => s.push(0, { x: 1, y: 0, z: 1 }, 0)).toThrow(/push seconds 0/);
      expect(() => s.steer(null, 7)).toThrow(/target speed 7/);
    } finally {
      s.free();
    }
    expect(() => s.advance(1)).toThrow(/freed/);
  });
});
