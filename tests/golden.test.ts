/**
 * Golden vectors: (case, genome seed) -> stateHash and fitness, committed in
 * tests/golden/<build>.json, one file per engine build the project simulates with. The cases
 * are derived, not listed: every registered encoding under
 * every task preset (the preset's own controller settings apply, e.g. stand-balance's ankle
 * reflex), plus every config in examples/ as written. A new encoding, preset or example makes
 * the coverage check fail until the vectors are regenerated; any change that alters the physics
 * or the fitness (engine version, model, solver settings, controllers, term formulas) fails a
 * vector. When the change is intended, regenerate with `npm run golden:update` and give the
 * reason in the commit message.
 */
import { writeFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { ENGINE_BUILDS, loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import {
  CASES,
  caseGenome,
  caseGenomeLabel,
  caseKey,
  caseLabel,
  caseTask,
  goldenFileOf,
  readGolden,
  type Case,
  type GoldenFile,
  type Vector,
} from './fixtures/golden-cases.ts';

const UPDATE = process.env.UPDATE_GOLDEN === '1';

function compute(engine: Engine, c: Case): Vector {
  const task = caseTask(c);
  const r = evaluate(caseGenome(c, task), task, engine);
  return { ...caseKey(c), stateHash: r.stateHash, fitness: r.fitness, steps: r.steps };
}

describe.each(ENGINE_BUILDS.map((b) => b.package))('golden vectors: %s', (pkg) => {
  const FILE = goldenFileOf(pkg);
  let engine: Engine;
  beforeAll(async () => {
    engine = await loadEngine(pkg);
  });

  if (UPDATE) {
    it('regenerates its file in tests/golden/', () => {
      const file: GoldenFile = { engine: engine.id, vectors: CASES.map((c) => compute(engine, c)) };
      writeFileSync(FILE, JSON.stringify(file, null, 2) + '\n');
      expect(file.vectors).toHaveLength(CASES.length);
    });
    return;
  }

  const golden = readGolden(pkg);
  it('covers every encoding x preset and every example, for this engine build', () => {
    expect(golden.engine).toBe(engine.id);
    expect(golden.vectors.map(caseKey)).toEqual(CASES);
  });
  for (const v of golden.vectors) {
    it(`${caseLabel(v)} / ${caseGenomeLabel(v)}: stateHash ${v.stateHash}`, () => {
      expect(compute(engine, v)).toEqual(v);
    });
  }
});
