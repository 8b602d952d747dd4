/**
 * The capture encoding (core/control/capture.ts): its gene layout, the leg's two-link IK, and the
 * nominal genome standing by construction: 120 s unpushed, in place, and pushed from behind and
 * in front without falling.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import {
  CAPTURE_PARAMS,
  CAPTURE_PARAM_COUNT,
  captureGenome,
  captureParamValue,
} from '../src/core/control/capture-params.ts';
import { legIk, SHIN, THIGH } from '../src/core/control/leg-ik.ts';
import { genomeLength, getEncoding, randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask } from '../src/core/task.ts';

let engine: Engine;
/** Standing in place: the stand-still preset's task without its scenarios. */
const stand = (seconds: number, extra: Record<string, unknown> = {}) => {
  const t = resolveTask({ preset: 'stand-still', episodeSeconds: seconds, ...extra });
  return { ...t, scenarios: undefined, aggregate: undefined };
};

describe('capture encoding', () => {
  it('is one gene of its parameters; zero is nominal, -1 and +1 the range ends; names are checked', () => {
    const task = stand(2);
    expect(genomeLength(task)).toBe(CAPTURE_PARAM_COUNT);
    for (let i = 0; i < CAPTURE_PARAMS.length; i++) {
      const p = CAPTURE_PARAMS[i];
      expect(p.lo).toBeLessThanOrEqual(p.nominal);
      expect(p.nominal).toBeLessThanOrEqual(p.hi);
      expect([captureParamValue(i, -1), captureParamValue(i, 0), captureParamValue(i, 1)]).toEqual([
        p.lo,
        p.nominal,
        p.hi,
      ]);
    }
    expect(randomGenome(task, Rng.from(1, 'capture')).every((x) => Math.abs(x) <= 0.25)).toBe(true);
    expect(getEncoding('capture').steerable).toBe(true);
    // @ts-expect-error a misspelt parameter name is a compile error; at run time it is refused by name
    expect(() => captureGenome({ ankleKpp: 1 })).toThrow(/unknown capture parameter "ankleKpp"/);
    expect(() => captureGenome({ swingTime: 2 })).toThrow(/swingTime = 2 is outside its range/);
    // Its own solver: the joints' motors converge under a standing body's load (encodings.ts CAPTURE_SOLVER).
    expect(task.solver?.pgsIterations).toBe(8);
    expect(task.solver?.distalArmature).toBe(0.3);
  });

  it('two-link IK puts the ankle where asked (forward kinematics of its angles), and a leg out of reach points straight at it', () => {
    const out = { hipFlex: 0, hipSide: 0, knee: 0 };
    for (const [f, u, s] of [
      [0.2, -0.8, 0],
      [-0.15, -0.75, 0.1],
      [0.3, -0.6, -0.2],
    ]) {
      legIk(f, u, s, out);
      // Sagittal plane of the leg (tilted sideways by hipSide): thigh at hipFlex, shin bent back by knee.
      const down = THIGH * Math.cos(out.hipFlex) + SHIN * Math.cos(out.hipFlex - out.knee);
      const fwd = THIGH * Math.sin(out.hipFlex) + SHIN * Math.sin(out.hipFlex - out.knee);
      expect(fwd).toBeCloseTo(f, 9);
      expect(down).toBeCloseTo(Math.sqrt(u * u + s * s), 9);
      expect(Math.tan(-out.hipSide)).toBeCloseTo(s / -u, 9);
    }
    legIk(0, -2, 0, out);
    expect(Math.abs(out.hipFlex)).toBeLessThan(0.02);
    expect(out.knee).toBeLessThan(0.02);
  });

  describe('in the simulator', () => {
    beforeAll(async () => {
      engine = await loadEngine();
    });

    it('the nominal genome stands 120 s unpushed, upright and within 0.1 m of where it started, without a step', () => {
      const r = evaluate(new Float32Array(CAPTURE_PARAM_COUNT), stand(120), engine);
      expect(r.gait.upright).toBe(true);
      expect(r.gait.fallSeconds).toBeNull();
      expect(r.gait.steps).toBe(0);
      expect(Math.abs(r.gait.distance)).toBeLessThan(0.1);
      expect(r.fitness).toBeGreaterThan(0.97);
    });

    it('pushed 150 N x 0.2 s from behind and from the front, the nominal genome stays up; the same run twice is bit-identical', () => {
      for (const x of [150, -150]) {
        const task = stand(6, { pushes: [{ at: 2, part: 'pelvis', force: { x, y: 0, z: 0 }, seconds: 0.2 }] });
        const a = evaluate(new Float32Array(CAPTURE_PARAM_COUNT), task, engine);
        expect(a.gait.upright, `push ${x} N`).toBe(true);
        const b = evaluate(new Float32Array(CAPTURE_PARAM_COUNT), task, engine);
        expect(b.stateHash).toBe(a.stateHash);
        expect(b.fitness).toBe(a.fitness);
      }
      // Pushed hard enough, it falls: the test can fail.
      const hard = stand(6, { pushes: [{ at: 2, part: 'pelvis', force: { x: 600, y: 0, z: 0 }, seconds: 0.2 }] });
      expect(evaluate(new Float32Array(CAPTURE_PARAM_COUNT), hard, engine).gait.upright).toBe(false);
    });
  });
});
