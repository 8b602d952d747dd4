/**
 * The robust-walking judge's episodes and verdict (src/core/scenario/judging.ts), which
 * `npm run judge` and `npm run bench:evolve` share: plain one-episode tasks on pushes and bumps
 * the preset never trains on, and a verdict that names each missed target. One real episode
 * checks that a judged task simulates its pushes (a pushed walker's trajectory differs from the
 * flat one's from the first push on, and not before).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { judgeEpisodes, judgeProblems, judgePushes, judgeTask, ownTask } from '../src/core/scenario/judging.ts';
import { resolvePushes } from '../src/core/scenario/pushes.ts';
import { resolveTask } from '../src/core/task.ts';
import { emptyGaitQuality } from '../src/core/fitness/gait-quality.ts';
import { evaluate, FRAME_FLOATS } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';

let engine: Engine;

const robust = () => resolveTask({ preset: 'robust-walk' });

describe('judgeEpisodes', () => {
  it('one plain episode each: no scenarios, the target 100 m ahead, ending at a fall', () => {
    const eps = judgeEpisodes(robust(), [101, 102], 7);
    expect(eps.map((e) => e.name)).toEqual([
      'flat',
      'pushed (seed 101)',
      'pushed (seed 102)',
      'uphill 5°',
      'bumps 3 cm (seed 7)',
    ]);
    expect(eps.map((e) => e.kind)).toEqual(['flat', 'pushed', 'pushed', 'uphill', 'bumps']);
    for (const e of eps) {
      expect(e.task.scenarios).toBeUndefined();
      expect(e.task.aggregate).toBeUndefined();
      expect(e.task.endOnFall).toBe(true);
      expect(e.task.target).toEqual({ x: 100, z: 0, radius: 0.5 });
      expect(e.task.encoding.targetSpeed).toBe(1.3);
    }
    expect(eps.map((e) => e.task.episodeSeconds)).toEqual([30, 30, 30, 20, 20]);
    expect(eps[0].task.pushes).toBeUndefined();
    expect(eps[0].task.ground).toBeUndefined();
    expect(eps[3].task.ground).toEqual({ kind: 'slope', degrees: 5 });
    expect(eps[4].task.ground).toEqual({ kind: 'bumps', amplitude: 0.03, wavelength: 0.8, seed: 7 });
  });

  it("a push seed's episode: 4 pushes of 250 N for 0.2 s to the pelvis between 3 and 27 s, horizontal", () => {
    const [, pushed] = judgeEpisodes(robust(), [103]);
    const ps = resolvePushes(pushed.task.pushes);
    expect(ps).toHaveLength(4);
    for (const p of ps) {
      expect(p.part).toBe('pelvis');
      expect(p.seconds).toBe(0.2);
      expect(p.at).toBeGreaterThanOrEqual(3);
      expect(p.at).toBeLessThan(27);
      expect(p.force.y).toBe(0);
      expect(Math.abs(Math.hypot(p.force.x, p.force.z) - 250)).toBeLessThan(1e-9);
    }
    // Another seed draws other pushes.
    expect(resolvePushes(judgePushes(104))).not.toEqual(ps);
  });

  it("drops a standing radius (the flag is never reached) and the run's course", () => {
    const t = judgeTask(resolveTask({ preset: 'course' }), { episodeSeconds: 30 });
    expect(t.encoding.standRadius).toBeUndefined();
    expect(t.waypoints).toBeUndefined();
  });

  it('refuses a push seed that is not a whole number >= 0, naming it', () => {
    expect(() => judgeEpisodes(robust(), [1.5])).toThrow('push seed 1.5');
    expect(() => judgeEpisodes(robust(), [-1])).toThrow('push seed -1');
  });
});

describe('ownTask', () => {
  it('keeps what the run was made to do (target, flags, stand radius, fitness), drops its scenarios, pushes and ground', () => {
    const course = resolveTask({ preset: 'course' });
    const t = ownTask(course, { episodeSeconds: 60 });
    expect(t.target).toEqual(course.target);
    expect(t.waypoints).toEqual(course.waypoints);
    expect(t.encoding.standRadius).toBe(course.encoding.standRadius);
    expect(t.fitness).toEqual(course.fitness);
    expect(t.episodeSeconds).toBe(60);
    const r = ownTask(robust(), { pushes: [{ at: 1, part: 'pelvis', force: { x: 1, y: 0, z: 0 }, seconds: 0.2 }] });
    expect(r.scenarios).toBeUndefined();
    expect(r.aggregate).toBeUndefined();
    expect(r.ground).toBeUndefined();
    expect(r.endOnFall).toBe(true);
    expect(resolvePushes(r.pushes)).toHaveLength(1);
  });
});

describe('judgeProblems', () => {
  const walking = { distance: 30, upright: true, fallSeconds: null, steps: 60, flight: 0.01, seconds: 31 };
  const q = { ...emptyGaitQuality(), speed: 1.1, torsoPitchMean: -4 };
  it('passes a walker that meets every flat target, and names each one missed', () => {
    expect(judgeProblems('flat', walking, q)).toEqual([]);
    expect(
      judgeProblems('flat', { ...walking, steps: 39, flight: 0.1 }, { ...q, speed: 0.89, torsoPitchMean: -10.5 }),
    ).toEqual(['speed 0.89 < 0.9 m/s', '39 < 40 steps', 'flight 10.0 % >= 10 %', 'torso -10.5° > 10°']);
  });
  it('asks only to stay upright of the pushed, uphill and bumps episodes', () => {
    const slow = { ...q, speed: 0.5 };
    for (const kind of ['pushed', 'uphill', 'bumps'] as const) {
      expect(judgeProblems(kind, { ...walking, steps: 3 }, slow)).toEqual([]);
      expect(judgeProblems(kind, { ...walking, upright: false, fallSeconds: 12.34 }, slow)).toEqual(['fell at 12.3 s']);
    }
  });
});

describe('a judged pushed episode', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });
  it('simulates its pushes: the poses equal the unpushed ones up to the push, and differ after it', () => {
    const base = resolveTask({ preset: 'robust-walk', encoding: { name: 'balance' } });
    // 2 s of the nominal controller, with and without one push at 1 s (step 60 at 60 Hz).
    const flat = evaluate(new Float32Array(34), judgeTask(base, { episodeSeconds: 2 }), engine, { record: true });
    const pushed = evaluate(
      new Float32Array(34),
      judgeTask(base, {
        episodeSeconds: 2,
        pushes: [{ at: 1, part: 'pelvis', force: { x: 0, y: 0, z: 250 }, seconds: 0.2 }],
      }),
      engine,
      { record: true },
    );
    const frame = (r: typeof flat, k: number) => Array.from(r.poses.subarray(k * FRAME_FLOATS, (k + 1) * FRAME_FLOATS));
    expect(frame(pushed, 60)).toEqual(frame(flat, 60));
    expect(frame(pushed, 72)).not.toEqual(frame(flat, 72));
  });
});
