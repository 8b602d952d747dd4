/**
 * Every file in examples/ stays usable as the formats evolve: configs resolve with every setting
 * they make kept (none dropped or overridden by a preset); run files (walker.json, shipped with
 * the page) validate, and their best candidate re-simulates to its record bit for bit. The
 * walker is simulated once here, and the same episode shows it meets the walk task's goals.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { replayCandidate } from '../src/core/runfile/replay.ts';
import { JUDGE_SECONDS } from '../src/core/fitness/gait-report.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { exampleFiles, readExample } from './fixtures/examples.ts';
import { inProcess } from './replay-small-run.ts';

let engine: Engine;

const files = exampleFiles();

describe('examples', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });
  it('there is a config and the walker run file', () => {
    expect(files.map(readExample).some((e) => e.kind === 'config')).toBe(true);
    expect(files).toContain('walker.json');
  });
  for (const f of files) {
    const ex = readExample(f);
    if (ex.kind === 'config') {
      it(`${f} resolves to a run config that keeps every setting the file makes`, () => {
        const config = resolveRunConfig({ task: ex.task, ga: ex.ga });
        expect(config.task).toMatchObject(ex.task ?? {});
        expect(config.ga).toMatchObject(ex.ga ?? {});
      });
    } else {
      it(`${f}: the best candidate replays bit for bit${f === 'walker.json' ? ', and walks by every goal of its gaitWalk term' : ''}`, async () => {
        const best = ex.run.best[0];
        const o = await replayCandidate(ex.run, best.generation, best.candidate, inProcess);
        expect(o.verdict.reproduced).toBe(true);
        expect(o.result.fitness).toBe(ex.run.generations[best.generation].fitness[best.candidate]);
        if (f !== 'walker.json') return;
        const task = ex.run.config.task;
        const goal = task.fitness.terms.find((t) => t.term === 'gaitWalk');
        if (goal?.term !== 'gaitWalk') throw new Error('walker.json: its task has no gaitWalk term');
        const gait = o.result.gait;
        expect(gait.distance).toBeGreaterThanOrEqual(goal.distance);
        expect(gait.steps).toBeGreaterThanOrEqual(goal.steps);
        expect(gait.upright).toBe(true);
        expect(gait.seconds).toBe(task.episodeSeconds + JUDGE_SECONDS);
        // The walking goal (docs/walking.md): under 10 % of the time with both feet off the ground.
        expect(gait.flight).toBeLessThan(0.1);
      });
    }
  }
});
