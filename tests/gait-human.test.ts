/**
 * The capture-human encoding (core/control/gait-style.ts's second block over capture-natural):
 * its gene layout; all-zero second-block genes run capture-natural's exact trajectory (the same
 * genome's 44 genes on capture-natural, bit for bit); the push-off through toe-off plantarflexes
 * the ankle after the other foot's touchdown and the swing knee bend raises the swing knee's peak;
 * a bit-exact hash of the walk-natural preset's start; the humanGait term's optional shares.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { genomeLength, randomGenome } from '../src/core/control/encodings.ts';
import { CAPTURE_HUMAN_LENGTH, CAPTURE_NATURAL_LENGTH } from '../src/core/control/gait-style.ts';
import {
  GAIT_HUMAN_PARAMS,
  GAIT_HUMAN_PARAM_COUNT,
  decodeGaitHuman,
  gaitHumanGenes,
  gaitHumanParamValue,
} from '../src/core/control/gait-human-params.ts';
import { labOfRecording, labTask } from '../src/core/gait/judged.ts';
import { humanGaitScore, within } from '../src/core/gait/natural.ts';
import type { GaitLab } from '../src/core/gait/lab-schema.ts';
import { TermSchema } from '../src/core/fitness/terms.ts';
import { PRESETS } from '../src/core/presets.ts';
import { decodeGenome } from '../src/core/runfile/index.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { Rng } from '../src/core/util/rng.ts';
import { readExample } from './fixtures/examples.ts';

let engine: Engine;

/** examples/walk-natural-style.json: its task (capture-natural) and its best genome (44 floats). */
function natural(): { task: TaskConfig; genome: Float32Array } {
  const ex = readExample('walk-natural-style.json');
  if (ex.kind !== 'run') throw new Error('walk-natural-style.json is not a run file');
  return { task: ex.run.config.task, genome: decodeGenome(ex.run.best[0].genome) };
}

/** The same task on capture-human, and the genome with these second-block values appended. */
function human(task: TaskConfig, genome: Float32Array, values: Parameters<typeof gaitHumanGenes>[0]) {
  const g = new Float32Array(CAPTURE_HUMAN_LENGTH);
  g.set(genome);
  g.set(gaitHumanGenes(values), CAPTURE_NATURAL_LENGTH);
  const t: TaskConfig = { ...task, encoding: { ...task.encoding, name: 'capture-human' } };
  return { task: t, genome: g };
}

/** The mean of a lab curve's points from `from` to `to` per cent of the cycle (51 points, 2 % apart). */
function meanOver(lab: GaitLab, curve: string, from: number, to: number): number {
  const m = lab.curves.find((c) => c.name === curve)!.mean;
  let s = 0,
    n = 0;
  for (let i = from / 2; i <= to / 2; i++) {
    s += m[i];
    n++;
  }
  return s / n;
}

describe('capture-human encoding', () => {
  it("is capture-natural's genes, then the second block; zero is nominal; other lengths are refused", () => {
    const task = resolveTask({ preset: 'walk-natural' });
    expect(task.encoding.name).toBe('capture-human');
    expect(genomeLength(task)).toBe(CAPTURE_NATURAL_LENGTH + GAIT_HUMAN_PARAM_COUNT);
    expect(CAPTURE_NATURAL_LENGTH).toBe(44);
    for (let i = 0; i < GAIT_HUMAN_PARAMS.length; i++) {
      const p = GAIT_HUMAN_PARAMS[i];
      expect([gaitHumanParamValue(i, -1), gaitHumanParamValue(i, 0), gaitHumanParamValue(i, 1)]).toEqual([
        p.lo,
        p.nominal,
        p.hi,
      ]);
    }
    const r = randomGenome(task, Rng.from(5, 'capture-human'));
    expect(r.length).toBe(CAPTURE_HUMAN_LENGTH);
    expect(r.subarray(CAPTURE_NATURAL_LENGTH).every((x) => Math.abs(x) <= 0.25)).toBe(true);
    expect(() => gaitHumanGenes({ toeOff: 2 })).toThrow(/toeOff = 2 is outside its range/);
    expect(() => evaluate(new Float32Array(CAPTURE_NATURAL_LENGTH), task, engine)).toThrow(
      /genome has 44 floats; encoding "capture-human" with this task needs 50/,
    );
    const onNatural: TaskConfig = { ...task, encoding: { ...task.encoding, name: 'capture-natural' } };
    expect(() => evaluate(new Float32Array(CAPTURE_HUMAN_LENGTH), onNatural, engine)).toThrow(
      /genome has 50 floats; encoding "capture-natural" with this task needs 44/,
    );
  });

  describe('in the simulator', () => {
    beforeAll(async () => {
      engine = await loadEngine();
    });

    it("all-zero second-block genes run capture-natural's exact trajectory; its genes change it", () => {
      const { task, genome } = natural();
      const short: TaskConfig = { ...task, episodeSeconds: 4 };
      const nat = evaluate(genome, short, engine);
      const zero = human(short, genome, {});
      const same = evaluate(zero.genome, zero.task, engine);
      expect(same.stateHash).toBe(nat.stateHash);
      expect(same.fitness).toBe(nat.fitness);
      expect(same.steps).toBe(nat.steps);
      for (const values of [{ toeOff: 0.4 }, { toeOffPre: 0.3 }, { swingFlex: 0.15 }]) {
        const h = human(short, genome, values);
        expect(evaluate(h.genome, h.task, engine).stateHash).not.toBe(nat.stateHash);
      }
    });

    it('the push-off plantarflexes the ankle after toe-off; the swing knee bend raises its peak', () => {
      const { task, genome } = natural();
      const lab = (values: Parameters<typeof gaitHumanGenes>[0]) => {
        const h = human(task, genome, values);
        const t = labTask(h.task, 10);
        return labOfRecording(t, evaluate(h.genome, t, engine, { record: true }));
      };
      const plain = lab({});
      const pushed = lab({ toeOff: 0.8, toeOffAngle: -0.3, toeOffRelease: 0.2 });
      const bent = lab({ swingFlex: 0.3 });
      // Judged 30 s: the ankle over 56-72 % of the cycle (just after toe-off) 14 degrees on
      // average unstyled, 8 with the push-off; the swing knee peak 49 degrees, 67 with the bend.
      expect(meanOver(pushed, 'ankle', 56, 72)).toBeLessThan(meanOver(plain, 'ankle', 56, 72) - 3);
      expect(bent.swingKneePeak).toBeGreaterThan(plain.swingKneePeak + 5);
    });

    it("the walk-natural preset's start is bit-exact: its 4 s hash", () => {
      const task = resolveTask({ preset: 'walk-natural', episodeSeconds: 4 });
      const init = (PRESETS['walk-natural'].ga as { init: { genome: string } }).init.genome;
      const genome = decodeGenome(init);
      expect(decodeGaitHuman(genome, CAPTURE_NATURAL_LENGTH).toeOff).toBeCloseTo(0.4, 6);
      const r = evaluate(genome, task, engine);
      expect(r.stateHash).toBe('20b58416ddcab3fd');
    });

    it("the humanGait term's optional shares: the swing knee peak and the trunk's 95th percentile", () => {
      expect(TermSchema.parse({ term: 'humanGait', weight: 1, swingKnee: true, trunkP95: true })).toEqual({
        term: 'humanGait',
        weight: 1,
        swingKnee: true,
        trunkP95: true,
      });
      expect(() => TermSchema.parse({ term: 'humanGait', weight: 1, swingKnee: 'yes' })).toThrow();
      const { task, genome } = natural();
      const t = labTask(task, 6);
      const lab = labOfRecording(t, evaluate(genome, t, engine, { record: true }));
      const base = humanGaitScore(lab);
      expect(humanGaitScore(lab, {})).toBe(base);
      expect(humanGaitScore(lab, { swingKnee: false, trunkP95: false })).toBe(base);
      const knee = within(lab.swingKneePeak, 20, 50, 70, 100),
        p95 = within(lab.trunkLeanP95, -1, 0, 12, 25);
      expect(humanGaitScore(lab, { swingKnee: true })).toBeCloseTo((9 * base + knee) / 10, 12);
      expect(humanGaitScore(lab, { swingKnee: true, trunkP95: true })).toBeCloseTo((9 * base + knee + p95) / 11, 12);
      // A knee swinging 40 degrees or 85 is half way to nothing; 50-70 earns the whole share.
      expect([40, 50, 60, 70, 85].map((x) => within(x, 20, 50, 70, 100))).toEqual([2 / 3, 1, 1, 1, 0.5]);
    });
  });
});
