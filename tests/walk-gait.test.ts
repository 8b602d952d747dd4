/**
 * The 'gait' encoding: a mirrored keyframe cycle with balance reflexes (core/control/gait.ts), simulated
 * closed loop. Deterministic like every encoding, and the reflexes do what they claim: with an
 * all-zero genome (stand still) the ankle reflex keeps the ragdoll up far longer than open-loop
 * targets do.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate, FRAME_FLOATS, POSE_STRIDE } from '../src/sim/evaluate.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { geneAt, geneCount, genomeLength, randomGenome } from '../src/core/control/encodings.ts';
import { GaitController, MIRROR_PART, WALK_GAIT, type GaitSensors } from '../src/core/control/gait.ts';
import { JOINTS, PART, PART_COUNT, STANDING_HEAD_Y } from '../src/core/body/model.ts';
import { Rng } from '../src/core/util/rng.ts';

let engine: Engine;

const UPRIGHT = 0.8 * STANDING_HEAD_Y;

/** The left hip's upper flexion limit (rad), from the model. */
function hipFlexionMax(): number {
  const hip = JOINTS.find((j) => j.child === PART.thighL);
  if (hip?.kind !== 'ball') throw new Error('the left hip is not a ball joint');
  return hip.limits.z[1];
}

/** Seconds until the head first drops below 80 % of its standing height (the episode's length if never). */
function secondsUpright(poses: Float32Array, task: TaskConfig): number {
  const frames = poses.length / FRAME_FLOATS;
  for (let f = 0; f < frames; f++)
    if (poses[f * FRAME_FLOATS + PART.head * POSE_STRIDE + 1] < UPRIGHT) return f / task.stepHz;
  return (frames - 1) / task.stepHz;
}

function walkTask(gait: Partial<NonNullable<TaskConfig['encoding']['gait']>> = {}, episodeSeconds = 10): TaskConfig {
  // The walk scene these figures were measured in: target 6 m ahead, 0.1 s keyframes, no early termination.
  return resolveTask({
    preset: 'walk',
    episodeSeconds,
    target: { x: 6, z: 0, radius: 0.5 },
    endOnFall: false,
    encoding: { name: 'gait', holdSteps: 6, gait: { ...WALK_GAIT, ...gait } },
    fitness: {
      terms: [
        { term: 'walk', weight: 3 },
        { term: 'headHeight', weight: 1 },
      ],
    },
  });
}

describe('gait encoding', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });

  it('has encoding.gait.genes keyframes per half cycle, of holdSteps steps each, replayed in the second half', () => {
    for (const genes of [2, 4]) {
      const task = walkTask({ genes });
      const hold = task.encoding.holdSteps,
        half = genes * hold;
      expect(geneCount(task)).toBe(genes);
      // Each keyframe lasts holdSteps; the second half-cycle replays genes 0..genes-1, then the cycle repeats.
      const steps = [0, hold - 1, hold, half - 1, half, 2 * half - 1, 2 * half];
      expect(steps.map((s) => geneAt(task, s))).toEqual([0, 0, 1, genes - 1, 0, genes - 1, 0]);
    }
  });

  it('is deterministic: the same genome twice gives the same stateHash and fitness', () => {
    const task = walkTask({}, 3);
    const g = randomGenome(task, Rng.from(7, 'gait'));
    const a = evaluate(g, task, engine),
      b = evaluate(g.slice(), task, engine);
    expect(a.stateHash).toBe(b.stateHash);
    expect(a.fitness).toBe(b.fitness);
    expect(a.steps).toBe(task.episodeSeconds * task.stepHz);
    // The genome matters: another one takes another path.
    expect(evaluate(randomGenome(task, Rng.from(8, 'gait')), task, engine).stateHash).not.toBe(a.stateHash);
  });

  it('the second half-cycle is the first mirrored (left and right swapped)', () => {
    const task = walkTask({ ankleGain: 0, stepGain: 0, hipGain: 0 });
    const g = new Float32Array(genomeLength(task));
    g[(0 * PART_COUNT + PART.thighL) * 4 + 2] = 0.5; // keyframe 0: left hip flexed
    g[(0 * PART_COUNT + PART.thighL) * 4 + 0] = 0.5; // and abducted
    const c = new GaitController(g, task);
    const still: GaitSensors = { qx: 0, qy: 0, qz: 0, qw: 1, px: 0, pz: 0, fx: 0.07, fz: 0 };
    const first = new Float32Array(PART_COUNT * 3),
      second = new Float32Array(PART_COUNT * 3);
    c.update(0, still, first);
    c.update(geneCount(task) * task.encoding.holdSteps, still, second); // the first step of the second half-cycle
    expect(MIRROR_PART[PART.thighL]).toBe(PART.thighR);
    // Gene 0.5 is halfway from the standing pose to the joint's upper flexion limit.
    expect(first[PART.thighL * 3 + 2]).toBeCloseTo(0.5 * hipFlexionMax(), 5);
    expect(second[PART.thighR * 3 + 2]).toBeCloseTo(first[PART.thighL * 3 + 2], 5);
    expect(second[PART.thighR * 3]).toBeCloseTo(-first[PART.thighL * 3], 5);
    expect(second[PART.thighL * 3 + 2]).toBe(0);
  });

  it('the ankle reflex keeps a zero genome upright far longer than open-loop targets', () => {
    // The stepping reflex is off here: with no evolved step it only shoves a planted foot.
    const closed = walkTask({ stepGain: 0 });
    const open = walkTask({ ankleGain: 0, stepGain: 0, hipGain: 0 });
    const zero = new Float32Array(genomeLength(closed));
    const up = secondsUpright(evaluate(zero, closed, engine, { record: true }).poses, closed);
    const down = secondsUpright(evaluate(zero, open, engine, { record: true }).poses, open);
    expect(down).toBeLessThan(2.5);
    expect(up).toBeGreaterThan(down + 2);
  });
});
