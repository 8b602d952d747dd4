/**
 * Golden vectors: (encoding, task, genome seed) -> stateHash and fitness, committed in
 * tests/golden/vectors.json. Any change that alters the physics or the fitness (engine version,
 * model, solver settings, term formulas) fails here. When the change is intended, regenerate with
 * `npm run golden:update` and give the reason in the commit message.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { initPhysics, engineId } from '../src/sim/rapier.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { resolveTask } from '../src/core/task.ts';
import { randomGenome } from '../src/core/encodings.ts';
import { Rng } from '../src/core/rng.ts';

const FILE = new URL('./golden/vectors.json', import.meta.url);
const UPDATE = process.env.UPDATE_GOLDEN === '1';

interface Vector { encoding: string; preset: string; episodeSeconds: number; genomeSeed: number; stateHash: string; fitness: number; steps: number }
interface GoldenFile { engine: string; vectors: Vector[] }

const CASES: Array<Omit<Vector, 'stateHash' | 'fitness' | 'steps'>> = [];
for (const encoding of ['torque', 'force-torque', 'motor', 'gait']) {
  for (const preset of ['reach', 'stand', 'walk-thesis', 'walk']) {
    for (const genomeSeed of [1, 2]) CASES.push({ encoding, preset, episodeSeconds: 3, genomeSeed });
  }
}

function compute(c: (typeof CASES)[number]): Vector {
  const task = resolveTask({ preset: c.preset, episodeSeconds: c.episodeSeconds, encoding: { name: c.encoding } });
  const genome = randomGenome(task, Rng.from(c.genomeSeed, 'golden'));
  const r = evaluate(genome, task);
  return { ...c, stateHash: r.stateHash, fitness: r.fitness, steps: r.steps };
}

describe('golden vectors', () => {
  beforeAll(async () => { await initPhysics(); });

  if (UPDATE) {
    it('regenerates tests/golden/vectors.json', () => {
      const file: GoldenFile = { engine: engineId(), vectors: CASES.map(compute) };
      writeFileSync(FILE, JSON.stringify(file, null, 2) + '\n');
      expect(file.vectors).toHaveLength(CASES.length);
    });
    return;
  }

  const golden = JSON.parse(readFileSync(FILE, 'utf8')) as GoldenFile;
  it('covers every case and this engine build', () => {
    expect(golden.engine).toBe(engineId());
    expect(golden.vectors.map(({ encoding, preset, episodeSeconds, genomeSeed }) => ({ encoding, preset, episodeSeconds, genomeSeed }))).toEqual(CASES);
  });
  for (const v of golden.vectors) {
    it(`${v.encoding} / ${v.preset} / seed ${v.genomeSeed}: stateHash ${v.stateHash}`, () => {
      expect(compute(v)).toEqual(v);
    });
  }
});
