/**
 * The gait lab on a real recording: the shipped walker (examples/walker.json's best) on its own
 * walk task, re-simulated with evaluate(); and the walk-natural preset's terms, which read the
 * same analysis from the simulator's lab frames.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { decodeGenome } from '../src/core/runfile/index.ts';
import { labOfRecording, labTask } from '../src/core/gait/judged.ts';
import { GaitLabSchema } from '../src/core/gait/lab-schema.ts';
import { PRESETS } from '../src/core/presets.ts';
import { resolveTask } from '../src/core/task.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { readExample } from './fixtures/examples.ts';

let engine: Engine;
beforeAll(async () => {
  engine = await loadEngine();
});

function walker(): { genome: Float32Array; task: ReturnType<typeof resolveTask> } {
  const ex = readExample('walker.json');
  if (ex.kind !== 'run') throw new Error('walker.json is not a run file');
  return { genome: decodeGenome(ex.run.best[0].genome), task: ex.run.config.task };
}

describe('gait lab on evaluate() recordings', () => {
  it("the shipped walker's 10 s: steady cycles, its shuffle's figures, PD-law effort, the same twice", () => {
    const { genome, task } = walker();
    const r = evaluate(genome, task, engine, { record: true });
    expect(r.motorTargets!.length).toBe((r.poses.length / 119) * 51);
    const lab = labOfRecording(task, r);
    expect(GaitLabSchema.parse(lab)).toEqual(lab);
    // docs/walking.md: 5.86 m in 10 s, 13 counted steps; the lab sees about 0.5 m/s in short fast steps.
    expect(lab.steadyCycles).toBeGreaterThanOrEqual(8);
    expect(lab.speed).toBeGreaterThan(0.3);
    expect(lab.speed).toBeLessThan(0.9);
    expect(lab.cadence).toBeGreaterThan(100);
    expect(lab.stepLength).toBeGreaterThan(0.1);
    expect(lab.stepLength).toBeLessThan(0.5);
    expect(lab.stanceShare + lab.swingShare).toBeCloseTo(1, 12);
    expect(lab.effort.torques).toBe('pd');
    expect(lab.effort.costOfTransport!).toBeGreaterThan(0.05);
    // A heel strike and a toe-off per cycle of either foot.
    expect(lab.events.length).toBeGreaterThanOrEqual(2 * lab.steadyCycles);
    // Bit for bit the same analysis of a second re-simulation.
    expect(labOfRecording(task, evaluate(genome, task, engine, { record: true }))).toEqual(lab);
  });

  it('walk-natural scores the gait lab in the simulator: its terms in [0, 1], the same on every run and when recorded', () => {
    // The preset's start (its encoding is the preset's: capture-human).
    const task = resolveTask({ preset: 'walk-natural', episodeSeconds: 4 });
    expect(task.encoding.name).toBe('capture-human');
    const genome = decodeGenome((PRESETS['walk-natural'].ga as { init: { genome: string } }).init.genome);
    const a = evaluate(genome, task, engine),
      b = evaluate(genome, task, engine);
    expect(b).toEqual(a);
    expect(a.terms.humanGait!).toBeGreaterThan(0.2);
    expect(a.terms.humanGait!).toBeLessThanOrEqual(1);
    expect(a.terms.effort!).toBeGreaterThan(0);
    expect(a.terms.effort!).toBeLessThan(1);
    // The record run sees the same terms (the lab frames do not depend on recording).
    expect(evaluate(genome, task, engine, { record: true }).terms).toEqual(a.terms);
  });

  it("examples/walk-natural.json's best on the judged 30 s flat: upright, human speed, cadence, step length and double support, the trunk, swing knee and hip near human, half the balance walker's cost", () => {
    const ex = readExample('walk-natural.json');
    if (ex.kind !== 'run') throw new Error('walk-natural.json is not a run file');
    const task = labTask(ex.run.config.task);
    const lab = labOfRecording(task, evaluate(decodeGenome(ex.run.best[0].genome), task, engine, { record: true }));
    // docs/gait-lab.md, walk-natural seed 1: 1.41 m/s, 124 /min, 0.65 m, 30 %, trunk 6.5 / 11.8, knee peak 55,
    // hip RMS 6.9, cost 0.45.
    expect(lab.window.fell).toBe(false);
    expect(lab.speed).toBeGreaterThan(1.2);
    expect(lab.speed).toBeLessThan(1.5);
    expect(lab.cadence).toBeGreaterThanOrEqual(100);
    expect(lab.cadence).toBeLessThanOrEqual(125);
    expect(lab.stepLength).toBeGreaterThanOrEqual(0.6);
    expect(lab.doubleSupportShare).toBeGreaterThanOrEqual(0.15);
    expect(lab.doubleSupportShare).toBeLessThanOrEqual(0.3);
    expect(lab.trunkLeanMedian).toBeLessThanOrEqual(8);
    expect(lab.trunkLeanP95).toBeLessThanOrEqual(12);
    expect(lab.swingKneePeak).toBeGreaterThanOrEqual(50);
    expect(lab.swingKneePeak).toBeLessThanOrEqual(70);
    expect(lab.curves.find((c) => c.name === 'hip')!.rmsFromNorm).toBeLessThanOrEqual(10);
    // examples/robust-walker.json's is 0.97.
    expect(lab.effort.costOfTransport!).toBeLessThanOrEqual(0.97 / 2);
  });
});
