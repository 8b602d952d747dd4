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
import { readFileSync, writeFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { ENGINE_BUILDS, initPhysics, engineId } from '../src/sim/rapier.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { PRESET_NAMES, resolveTask, type TaskConfig } from '../src/core/task.ts';
import { ENCODING_NAMES, randomGenome } from '../src/core/encodings.ts';
import { resolveRunConfig } from '../src/core/ga/config.ts';
import { Rng } from '../src/core/rng.ts';
import { exampleFiles, readExample } from './fixtures/examples.ts';

const fileOf = (pkg: string) => new URL(`./golden/${pkg.split('/').pop()}.json`, import.meta.url);
const UPDATE = process.env.UPDATE_GOLDEN === '1';

/** A preset run with one encoding (short episode), or an example config exactly as written. */
type Case = { encoding: string; preset: string; episodeSeconds: number; genomeSeed: number } | { example: string; genomeSeed: number };
type Vector = Case & { stateHash: string; fitness: number; steps: number };
interface GoldenFile { engine: string; vectors: Vector[] }

const SEEDS = [1, 2];
const CASES: Case[] = [];
for (const encoding of ENCODING_NAMES) {
  for (const preset of PRESET_NAMES) {
    for (const genomeSeed of SEEDS) CASES.push({ encoding, preset, episodeSeconds: 3, genomeSeed });
  }
}
for (const example of exampleFiles()) {
  for (const genomeSeed of SEEDS) CASES.push({ example, genomeSeed });
}

function caseTask(c: Case): TaskConfig {
  if ('example' in c) {
    const ex = readExample(c.example);
    return ex.kind === 'run' ? ex.run.config.task : resolveRunConfig({ task: ex.task, ga: ex.ga }).task;
  }
  return resolveTask({ preset: c.preset, episodeSeconds: c.episodeSeconds, encoding: { name: c.encoding } });
}

function caseKey(c: Case): Case {
  return 'example' in c ? { example: c.example, genomeSeed: c.genomeSeed } : { encoding: c.encoding, preset: c.preset, episodeSeconds: c.episodeSeconds, genomeSeed: c.genomeSeed };
}

function compute(c: Case): Vector {
  const task = caseTask(c);
  const genome = randomGenome(task, Rng.from(c.genomeSeed, 'golden'));
  const r = evaluate(genome, task);
  return { ...caseKey(c), stateHash: r.stateHash, fitness: r.fitness, steps: r.steps };
}

function label(c: Case): string {
  return 'example' in c ? `examples/${c.example}` : `${c.encoding} / ${c.preset}`;
}

describe.each(ENGINE_BUILDS.map((b) => b.package))('golden vectors: %s', (pkg) => {
  const FILE = fileOf(pkg);
  beforeAll(async () => { await initPhysics(pkg); });

  if (UPDATE) {
    it('regenerates its file in tests/golden/', () => {
      const file: GoldenFile = { engine: engineId(), vectors: CASES.map(compute) };
      writeFileSync(FILE, JSON.stringify(file, null, 2) + '\n');
      expect(file.vectors).toHaveLength(CASES.length);
    });
    return;
  }

  const golden = JSON.parse(readFileSync(FILE, 'utf8')) as GoldenFile;
  it('covers every encoding x preset and every example, for this engine build', () => {
    expect(golden.engine).toBe(engineId());
    expect(golden.vectors.map(caseKey)).toEqual(CASES);
  });
  for (const v of golden.vectors) {
    it(`${label(v)} / seed ${v.genomeSeed}: stateHash ${v.stateHash}`, () => {
      expect(compute(v)).toEqual(v);
    });
  }
});
