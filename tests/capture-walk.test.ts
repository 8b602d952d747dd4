/**
 * The capture-walk encoding (core/control/capture-walk-params.ts on the capture controller): its
 * gene layout beside the capture encoding's, and its walking centre (the genome its random
 * genomes are drawn around) walking 20 s at the robust-walk preset's wanted speed and taking a
 * 250 N x 0.2 s push from behind, the same run twice bit-identical; the shipped walker
 * (examples/robust-capture.json) walking fast and taking an unseen set of four pushes.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { CAPTURE_PARAM_COUNT, captureGenome } from '../src/core/control/capture-params.ts';
import {
  CAPTURE_WALK_PARAMS,
  CAPTURE_WALK_PARAM_COUNT,
  captureWalkGenes,
  captureWalkParamValue,
} from '../src/core/control/capture-walk-params.ts';
import { genomeLength, randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask } from '../src/core/task.ts';
import type { Push } from '../src/core/scenario/pushes.ts';
import { judgeEpisodes } from '../src/core/scenario/judging.ts';
import { decodeGenome } from '../src/core/runfile/index.ts';
import { readExample } from './fixtures/examples.ts';

let engine: Engine;

/** The robust-walk preset's task (capture-walk at 1.3 m/s) on flat ground, without its scenarios. */
const walk = (seconds: number, pushes?: Push[], encoding = 'capture-walk') => {
  const t = resolveTask({ preset: 'robust-walk', episodeSeconds: seconds, encoding: { name: encoding }, pushes });
  return { ...t, scenarios: undefined, aggregate: undefined, scenarioGate: undefined };
};

/** The walking centre: the nominal controller, the pelvis held upright while walking (encodings/capture.ts). */
function centre(walkGenes: Record<string, number> = {}): Float32Array {
  const g = new Float32Array(CAPTURE_PARAM_COUNT + CAPTURE_WALK_PARAM_COUNT);
  g.set(captureGenome({ torsoLean: 0, walkLean: 0.02 }));
  g.set(captureWalkGenes(walkGenes), CAPTURE_PARAM_COUNT);
  return g;
}

describe('capture-walk encoding', () => {
  it("is the capture genes, then the walking genes; zero is nominal; a capture genome's length is refused", () => {
    const task = walk(2);
    expect(genomeLength(task)).toBe(CAPTURE_PARAM_COUNT + CAPTURE_WALK_PARAM_COUNT);
    expect(genomeLength(walk(2, undefined, 'capture'))).toBe(CAPTURE_PARAM_COUNT);
    for (let i = 0; i < CAPTURE_WALK_PARAMS.length; i++) {
      const p = CAPTURE_WALK_PARAMS[i];
      expect([captureWalkParamValue(i, -1), captureWalkParamValue(i, 0), captureWalkParamValue(i, 1)]).toEqual([
        p.lo,
        p.nominal,
        p.hi,
      ]);
    }
    const c = centre();
    const r = randomGenome(task, Rng.from(3, 'capture-walk'));
    expect(r.every((x, i) => Math.abs(x - c[i]) <= 0.25 + 1e-6)).toBe(true);
    expect(() => captureWalkGenes({ swingReach: 0.9 })).toThrow(/swingReach = 0.9 is outside its range/);
    expect(() => evaluate(new Float32Array(CAPTURE_PARAM_COUNT), task, engine)).toThrow(
      /genome has 25 floats; encoding "capture-walk" with this task needs 36/,
    );
  });

  describe('in the simulator', () => {
    beforeAll(async () => {
      engine = await loadEngine();
    });

    it('its walking centre walks 20 s at the wanted 1.3 m/s without a fall, upright, more than 12 m', () => {
      const r = evaluate(centre(), walk(20), engine);
      expect(r.gait.upright).toBe(true);
      expect(r.gait.fallSeconds).toBeNull();
      expect(r.gait.distance).toBeGreaterThan(12);
      expect(r.gait.steps).toBeGreaterThan(30);
    });

    it('pushed 250 N x 0.2 s from behind at 6 s it walks on; the same run twice is bit-identical', () => {
      const push: Push[] = [{ at: 6, part: 'pelvis', force: { x: 250, y: 0, z: 0 }, seconds: 0.2 }];
      const a = evaluate(centre(), walk(12, push), engine);
      expect(a.gait.upright).toBe(true);
      const b = evaluate(centre(), walk(12, push), engine);
      expect(b.stateHash).toBe(a.stateHash);
      expect(b.fitness).toBe(a.fitness);
      // Pushed hard enough, it falls: the test can fail.
      const hard: Push[] = [{ at: 6, part: 'pelvis', force: { x: 700, y: 0, z: 0 }, seconds: 0.2 }];
      expect(evaluate(centre(), walk(12, hard), engine).gait.upright).toBe(false);
    });

    it("examples/robust-capture.json's best walks the judge's flat 30 s at over 1.3 m/s and takes push seed 201's four 250 N pushes", () => {
      const ex = readExample('robust-capture.json');
      if (ex.kind !== 'run') throw new Error('robust-capture.json is not a run file');
      const genome = decodeGenome(ex.run.best[0].genome);
      const [flat, pushed] = judgeEpisodes(ex.run.config.task, [201]);
      const f = evaluate(genome, flat.task, engine);
      expect(f.gait.upright).toBe(true);
      expect(f.gait.distance / 30).toBeGreaterThan(1.3);
      const p = evaluate(genome, pushed.task, engine);
      expect(p.gait.upright).toBe(true);
      // Its genes are the capture-walk layout: the walking ones are in use (swing knee, heel strike).
      expect(genome.length).toBe(CAPTURE_PARAM_COUNT + CAPTURE_WALK_PARAM_COUNT);
    });
  });
});
