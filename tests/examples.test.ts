/**
 * Every file in examples/ stays usable as the formats evolve: configs resolve to a valid run
 * config; run files (walker.json, shipped with the page) validate, and their best candidate
 * re-simulates to its record bit for bit.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { replayCandidate } from '../src/core/runfile/replay.ts';
import { initPhysics } from '../src/sim/rapier.ts';
import { exampleFiles, readExample } from './fixtures/examples.ts';
import { inProcess } from './replay-small-run.ts';

const files = exampleFiles();

describe('examples', () => {
  beforeAll(async () => { await initPhysics(); });
  it('there is a config and the walker run file', () => {
    expect(files.map(readExample).some((e) => e.kind === 'config')).toBe(true);
    expect(files).toContain('walker.json');
  });
  for (const f of files) {
    const ex = readExample(f);
    if (ex.kind === 'config') {
      it(`${f} resolves to a valid run config`, () => {
        const config = resolveRunConfig({ task: ex.task, ga: ex.ga });
        expect(config.task.fitness.terms.length).toBeGreaterThan(0);
      });
    } else {
      it(`${f}: the best candidate replays bit for bit`, async () => {
        const best = ex.run.best[0];
        const o = await replayCandidate(ex.run, best.generation, best.candidate, inProcess);
        expect(o.verdict.reproduced).toBe(true);
        expect(o.result.fitness).toBe(ex.run.generations[best.generation].fitness[best.candidate]);
      });
    }
  }
});
