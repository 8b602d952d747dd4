/**
 * Joint integrity on hard episodes, per encoding, at the solver settings each encoding gets on
 * each engine family: Rapier SIMD (the default build) with Encoding.solverIterations and
 * Encoding.solver, and the Jolt build with its own per-encoding steps (src/sim/jolt/engine.ts
 * JOLT_SOLVERS, chosen by bench/jolt-solver.ts on these episodes). Random genomes at full strength
 * throw the ragdoll about and slam hands and feet into the ground (tests/fixtures/joint-checks.ts).
 * Per physics step, the largest anchor gap over all joints; over every step of every episode its
 * 99th percentile stays within 2 cm and its worst within 12 cm.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { initPhysics } from '../src/sim/engines.ts';
import { JOLT_PACKAGE, JOLT_SOLVERS } from '../src/sim/jolt/engine.ts';
import { HARD_EPISODES, quantile, stepGaps } from './fixtures/joint-checks.ts';

/**
 * The cheaper contact settings new presets may adopt (task.solver; bench/solver-options.ts has
 * their cost and gaps): only the lower legs collide with each other and, with motors, contacts
 * predicted from 5 cm instead of 10. At 2 cm the p99 gap passes 2 cm whatever the armature
 * (2.6-3.4 cm measured); the torque encodings' already does at 5 cm (2.3 cm).
 * Rapier-specific: the prediction distance is Rapier's contact setting (Jolt ignores it).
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
  beforeAll(async () => { await initPhysics(); });

  for (const [encoding, episodes] of Object.entries(HARD_EPISODES)) {
    it(`${encoding}: per-step worst anchor gap p99 <= 2 cm, max <= 12 cm`, () => {
      expectWhole(stepGaps(episodes));
    });
  }

  for (const [encoding, solver] of Object.entries(CHEAP_CONTACTS)) {
    it(`${encoding} with ${JSON.stringify(solver)}: p99 <= 2 cm, max <= 12 cm`, () => {
      expectWhole(stepGaps(HARD_EPISODES[encoding], solver));
    });
  }
});

describe('joint integrity on hard episodes, Jolt at its own settings', () => {
  beforeAll(async () => { await initPhysics(JOLT_PACKAGE); });

  it('every encoding has hard episodes, and Jolt a setting for it', () => {
    expect(Object.keys(HARD_EPISODES).sort()).toEqual(Object.keys(JOLT_SOLVERS).sort());
  });

  for (const [encoding, episodes] of Object.entries(HARD_EPISODES)) {
    const s = JOLT_SOLVERS[encoding as keyof typeof JOLT_SOLVERS];
    it(`${encoding} (${s.velocitySteps} velocity / ${s.positionSteps} position steps, ${s.substeps} step(s) a physics step): p99 <= 2 cm, max <= 12 cm`, () => {
      expectWhole(stepGaps(episodes));
    });
  }
});
