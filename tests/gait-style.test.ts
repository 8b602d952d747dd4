/**
 * The capture-natural encoding (core/control/gait-style.ts over the capture-walk controller): its
 * gene layout; all-zero style genes run capture-walk's exact trajectory (the same genome's 36
 * genes on capture-walk, bit for bit); the style genes in use swing the arms against the legs
 * and hold the chest upright; a bit-exact hash of a styled walker.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { genomeLength, randomGenome } from '../src/core/control/encodings.ts';
import { CAPTURE_NATURAL_LENGTH, CAPTURE_WALK_LENGTH } from '../src/core/control/gait-style.ts';
import {
  GAIT_STYLE_PARAMS,
  GAIT_STYLE_PARAM_COUNT,
  gaitStyleGenes,
  gaitStyleParamValue,
} from '../src/core/control/gait-style-params.ts';
import { labOfRecording, labTask } from '../src/core/gait/judged.ts';
import { decodeGenome } from '../src/core/runfile/index.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { Rng } from '../src/core/util/rng.ts';
import { readExample } from './fixtures/examples.ts';

let engine: Engine;

/** examples/walk-natural.json: its task (capture-walk) and its best genome (36 floats). */
function walkNatural(): { task: TaskConfig; genome: Float32Array } {
  const ex = readExample('walk-natural.json');
  if (ex.kind !== 'run') throw new Error('walk-natural.json is not a run file');
  return { task: ex.run.config.task, genome: decodeGenome(ex.run.best[0].genome) };
}

/** The same task on capture-natural, and the genome with these style values appended. */
function styled(task: TaskConfig, genome: Float32Array, style: Parameters<typeof gaitStyleGenes>[0]) {
  const g = new Float32Array(CAPTURE_NATURAL_LENGTH);
  g.set(genome);
  g.set(gaitStyleGenes(style), CAPTURE_WALK_LENGTH);
  const t: TaskConfig = { ...task, encoding: { ...task.encoding, name: 'capture-natural' } };
  return { task: t, genome: g };
}

describe('capture-natural encoding', () => {
  it("is capture-walk's genes, then the style genes; zero is nominal; a capture-walk genome is refused", () => {
    const task = resolveTask({ preset: 'walk-natural', encoding: { name: 'capture-natural', targetSpeed: 1.1 } });
    expect(genomeLength(task)).toBe(CAPTURE_WALK_LENGTH + GAIT_STYLE_PARAM_COUNT);
    expect(CAPTURE_WALK_LENGTH).toBe(36);
    for (let i = 0; i < GAIT_STYLE_PARAMS.length; i++) {
      const p = GAIT_STYLE_PARAMS[i];
      expect([gaitStyleParamValue(i, -1), gaitStyleParamValue(i, 0), gaitStyleParamValue(i, 1)]).toEqual([
        p.lo,
        p.nominal,
        p.hi,
      ]);
    }
    const r = randomGenome(task, Rng.from(5, 'capture-natural'));
    expect(r.length).toBe(CAPTURE_NATURAL_LENGTH);
    expect(r.subarray(CAPTURE_WALK_LENGTH).every((x) => Math.abs(x) <= 0.25)).toBe(true);
    expect(() => gaitStyleGenes({ armSwing: 3 })).toThrow(/armSwing = 3 is outside its range/);
    expect(() => evaluate(new Float32Array(CAPTURE_WALK_LENGTH), task, engine)).toThrow(
      /genome has 36 floats; encoding "capture-natural" with this task needs 44/,
    );
  });

  describe('in the simulator', () => {
    beforeAll(async () => {
      engine = await loadEngine();
    });

    it("all-zero style genes run capture-walk's exact trajectory; style genes change it", () => {
      const { task, genome } = walkNatural();
      const short: TaskConfig = { ...task, episodeSeconds: 4 };
      const walk = evaluate(genome, short, engine);
      const zero = styled(short, genome, {});
      const same = evaluate(zero.genome, zero.task, engine);
      expect(same.stateHash).toBe(walk.stateHash);
      expect(same.fitness).toBe(walk.fitness);
      expect(same.steps).toBe(walk.steps);
      const arms = styled(short, genome, { armSwing: 0.6 });
      expect(evaluate(arms.genome, arms.task, engine).stateHash).not.toBe(walk.stateHash);
    });

    it('arm swing swings the shoulders against the same-side hips; the trunk servo holds the chest nearer vertical', () => {
      const { task, genome } = walkNatural();
      const lab = (style: Parameters<typeof gaitStyleGenes>[0]) => {
        const s = styled(task, genome, style);
        const t = labTask(s.task, 10);
        return labOfRecording(t, evaluate(s.genome, t, engine, { record: true }));
      };
      const still = lab({});
      const swung = lab({ armSwing: 0.6, trunkServo: 0.8 });
      expect(still.shoulderSwing).toBeLessThan(10);
      expect(swung.shoulderSwing).toBeGreaterThan(20);
      expect(swung.shoulderHipCorrelation!).toBeLessThan(-0.5);
      expect(swung.trunkLeanMedian).toBeLessThan(still.trunkLeanMedian);
    });

    it('a styled walker (the walk-natural start) is bit-exact: its 4 s hash', () => {
      const { task, genome } = walkNatural();
      const s = styled({ ...task, episodeSeconds: 4 }, genome, {
        armSwing: 0.6,
        trunkServo: 0.8,
        stanceAnkleShin: 0.2,
      });
      const r = evaluate(s.genome, s.task, engine);
      expect(r.stateHash).toBe('82933144528562fc');
    });
  });
});
