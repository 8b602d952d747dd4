/**
 * Joint integrity on hard episodes, per encoding, at the solver settings each encoding gets
 * (Encoding.solverIterations, Encoding.solver) on Rapier SIMD. Random genomes at full strength
 * throw the ragdoll about and slam hands and feet into the ground (tests/fixtures/joint-checks.ts).
 * Per physics step, the largest anchor gap over all joints; over every step of every episode its
 * 99th percentile stays within 2 cm and its worst within 12 cm.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { HARD_EPISODES, quantile, stepGaps } from './fixtures/joint-checks.ts';

let engine: Engine;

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

function expectWhole(gaps: number[]): void {
  const p99 = quantile(gaps, 0.99);
  const max = gaps[gaps.length - 1];
  expect(p99, `p99 ${(p99 * 100).toFixed(2)} cm`).toBeLessThanOrEqual(0.02);
  expect(max, `max ${(max * 100).toFixed(2)} cm`).toBeLessThanOrEqual(0.12);
}

describe('joint integrity on hard episodes', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });

  for (const [encoding, episodes] of Object.entries(HARD_EPISODES)) {
    it(`${encoding}: per-step worst anchor gap p99 <= 2 cm, max <= 12 cm`, () => {
      expectWhole(stepGaps(engine, episodes));
    });
  }

  for (const [encoding, solver] of Object.entries(CHEAP_CONTACTS)) {
    it(`${encoding} with ${JSON.stringify(solver)}: p99 <= 2 cm, max <= 12 cm`, () => {
      expectWhole(stepGaps(engine, HARD_EPISODES[encoding], solver));
    });
  }
});
