/**
 * Joint integrity on hard episodes, per encoding, at the solver settings each encoding gets
 * (Encoding.solverIterations, Encoding.solver): random genomes at full strength throw the
 * ragdoll about and slam hands and feet into the ground. Per physics step, the largest anchor
 * gap over all joints; over every step of every episode its 99th percentile stays within 2 cm
 * and its worst within 12 cm.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { JOINTS } from '../src/core/body/model.ts';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask } from '../src/core/task.ts';
import { evaluate, FRAME_FLOATS } from '../src/sim/evaluate.ts';
import { initPhysics } from '../src/sim/engines.ts';
import { jointSeparation } from './fixtures/pose-math.ts';

const SECONDS = 3;
const HARD_EPISODES: Record<string, Array<{ task: object; seeds: number[] }>> = {
  // The walking setup, and a new target pose every step (the most violent motor genome).
  // (endOnFall off: the whole episode counts, fallen or not.)
  motor: [
    { task: { preset: 'walk', endOnFall: false, encoding: { name: 'motor', holdSteps: 6 } }, seeds: [1, 2, 3] },
    { task: { preset: 'walk', endOnFall: false, encoding: { name: 'motor', holdSteps: 1 } }, seeds: [1, 2] },
  ],
  balance: [{ task: { preset: 'walk', endOnFall: false }, seeds: [1, 2, 3] }],
  gait: [{ task: { preset: 'stand-balance' }, seeds: [1, 2, 3] }],
  torque: [{ task: { preset: 'reach', encoding: { name: 'torque' } }, seeds: [1, 2, 3] }],
  'force-torque': [{ task: { preset: 'reach', encoding: { name: 'force-torque' } }, seeds: [1, 2, 3] }],
};

/**
 * The cheaper contact settings new presets may adopt (task.solver; bench/solver-options.ts has
 * their cost and gaps): only the lower legs collide with each other and, with motors, contacts
 * predicted from 5 cm instead of 10. At 2 cm the p99 gap passes 2 cm whatever the armature
 * (2.6-3.4 cm measured); the torque encodings' already does at 5 cm (2.3 cm).
 */
const CHEAP_CONTACTS: Record<string, object> = {
  motor: { selfContacts: 'lowerLegs', predictionDistance: 0.05 },
  balance: { selfContacts: 'lowerLegs', predictionDistance: 0.05 },
  torque: { selfContacts: 'lowerLegs' },
};

/** The largest anchor gap over all joints after each step, over every episode. */
function stepGaps(episodes: Array<{ task: object; seeds: number[] }>, solver: object = {}): number[] {
  const gaps: number[] = [];
  for (const e of episodes) {
    const resolved = resolveTask({ ...e.task, episodeSeconds: SECONDS });
    const task = Object.keys(solver).length ? { ...resolved, solver: { ...resolved.solver!, ...solver } } : resolved;
    for (const seed of e.seeds) {
      const r = evaluate(randomGenome(task, Rng.from(seed)), task, { record: true });
      expect(r.flags, `seed ${seed}`).toEqual({ nonFinite: false, outOfArena: false });
      const frames = r.poses.length / FRAME_FLOATS;
      for (let f = 1; f < frames; f++) {
        let worst = 0;
        for (const j of JOINTS) worst = Math.max(worst, jointSeparation(r.poses, f, j));
        gaps.push(worst);
      }
    }
  }
  return gaps.sort((a, b) => a - b);
}

describe('joint integrity on hard episodes', () => {
  beforeAll(async () => { await initPhysics(); });

  for (const [encoding, episodes] of Object.entries(HARD_EPISODES)) {
    it(`${encoding}: per-step worst anchor gap p99 <= 2 cm, max <= 12 cm`, () => {
      const gaps = stepGaps(episodes);
      const p99 = gaps[Math.floor(0.99 * gaps.length)];
      const max = gaps[gaps.length - 1];
      expect(p99, `p99 ${(p99 * 100).toFixed(2)} cm`).toBeLessThanOrEqual(0.02);
      expect(max, `max ${(max * 100).toFixed(2)} cm`).toBeLessThanOrEqual(0.12);
    });
  }

  for (const [encoding, solver] of Object.entries(CHEAP_CONTACTS)) {
    it(`${encoding} with ${JSON.stringify(solver)}: p99 <= 2 cm, max <= 12 cm`, () => {
      const gaps = stepGaps(HARD_EPISODES[encoding], solver);
      const p99 = gaps[Math.floor(0.99 * gaps.length)];
      const max = gaps[gaps.length - 1];
      expect(p99, `p99 ${(p99 * 100).toFixed(2)} cm`).toBeLessThanOrEqual(0.02);
      expect(max, `max ${(max * 100).toFixed(2)} cm`).toBeLessThanOrEqual(0.12);
    });
  }
});
