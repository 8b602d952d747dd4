/**
 * One pose module (core/body/pose.ts) for the simulator and the page: the page's trace from a
 * recording samples the steps the simulator sampled, so terms re-derived from poses at the last
 * frame are the simulator's own, bit for bit (Rapier's positions are float32, as poses are).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { randomGenome } from '../src/core/control/encodings.ts';
import { scoreTrace } from '../src/core/fitness/terms.ts';
import { PART, PARTS } from '../src/core/body/model.ts';
import { frameCount, isSampleStep, sampleInterval, traceFromPoses } from '../src/core/body/pose.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask } from '../src/core/task.ts';
import { FOOT_CONTACT_Y, LiveTerms } from '../src/app/model/live-terms.ts';
import { gaitReport } from '../src/core/fitness/gait-report.ts';
import { rebuildGenome } from '../src/core/runfile/index.ts';
import { readExample } from './fixtures/examples.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';

let engine: Engine;

beforeAll(async () => {
  engine = await loadEngine();
});

describe('trace from poses', () => {
  it('samples exactly the steps the simulator samples', () => {
    const task = resolveTask({ episodeSeconds: 1.1, sampleSeconds: 0.25 });
    const steps = 66,
      every = sampleInterval(task);
    const sim = Array.from({ length: steps }, (_, i) => i + 1).filter((s) => isSampleStep(s, steps, every));
    const poses = new Float32Array((steps + 1) * 17 * 7);
    expect(traceFromPoses(poses, task, steps, 0).samples.map((s) => s.step)).toEqual(sim);
    expect(sim).toEqual([15, 30, 45, 60, 66]);
  });

  for (const preset of ['reach', 'stand', 'walk']) {
    it(`${preset}: terms from the recording at its last frame equal the simulated fitness`, () => {
      const task = resolveTask({ preset, episodeSeconds: 2 });
      const r = evaluate(randomGenome(task, Rng.from(4, 'pose')), task, engine, { record: true });
      const last = frameCount(r.poses) - 1;
      expect(last).toBe(r.steps);
      expect(scoreTrace(traceFromPoses(r.poses, task, last, FOOT_CONTACT_Y), task)).toEqual({
        fitness: r.fitness,
        terms: r.terms,
      });
      const terms = {};
      expect(new LiveTerms().compute(r.poses, last, task, terms)).toBe(r.fitness);
      expect(terms).toEqual(r.terms);
    });
  }
});

describe('gait trace from poses', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });

  it("the walker's recording gives the page its gait report: the distance exactly, the steps as the engine counted them", () => {
    const ex = readExample('walker.json');
    if (ex.kind !== 'run') throw new Error('walker.json is not a run file');
    const best = ex.run.best[0];
    const task = ex.run.config.task;
    const r = evaluate(rebuildGenome(ex.run, best.generation, best.candidate), task, engine, { record: true });
    const trace = traceFromPoses(r.poses, task, frameCount(r.poses) - 1, FOOT_CONTACT_Y);
    const live = gaitReport(trace.gait!);
    expect(live.distance).toBe(r.gait.distance);
    // Contacts are estimated from foot height there (no judging second, so never "upright").
    expect(live.steps).toBe(r.gait.steps);
    expect(live.flight).toBeLessThan(0.1);
    expect(new LiveTerms().compute(r.poses, frameCount(r.poses) - 1, task, {})).toBeGreaterThan(0.8);
  });

  it('is left out for tasks whose terms do not read it', () => {
    const task = resolveTask({ preset: 'stand', episodeSeconds: 1 });
    const r = evaluate(randomGenome(task, Rng.from(1, 'pose')), task, engine, { record: true });
    expect(traceFromPoses(r.poses, task, 10, FOOT_CONTACT_Y).gait).toBeUndefined();
    // reach with upright (the reach preset's) reads it; the thesis's plain reach does not.
    const reach = resolveTask({ preset: 'reach', episodeSeconds: 1 });
    expect(traceFromPoses(r.poses, reach, 10, FOOT_CONTACT_Y).gait).toBeDefined();
    const plain = resolveTask({
      preset: 'reach',
      episodeSeconds: 1,
      fitness: { terms: [{ term: 'reach', weight: 1 }] },
    });
    expect(traceFromPoses(r.poses, plain, 10, FOOT_CONTACT_Y).gait).toBeUndefined();
  });
});
