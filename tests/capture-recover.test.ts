/**
 * The capture-recover encoding (core/control/capture-recover-params.ts on the capture
 * controller): capture-walk's genes then the recovery genes (a crossing step when the capture
 * point passes the stance foot's outer edge, a stance knee that yields for a late swing foot).
 * Its layout, the crossing allowance and the yield as pure functions, and in the simulator: its
 * centre walks and takes a push toward the stance side, the same run twice bit-identical, with a
 * fixed trajectory hash (any change to the new layout's behaviour shows here; capture-walk's
 * files and golden vectors cover the older layouts).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { CAPTURE_PARAM_COUNT, captureGenome } from '../src/core/control/capture-params.ts';
import { CAPTURE_WALK_PARAM_COUNT } from '../src/core/control/capture-walk-params.ts';
import {
  CAPTURE_RECOVER_PARAMS,
  CAPTURE_RECOVER_PARAM_COUNT,
  captureRecoverParamValue,
  crossWidth,
  MIN_WIDTH,
  stanceYieldBend,
} from '../src/core/control/capture-recover-params.ts';
import { genomeLength, randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask } from '../src/core/task.ts';
import type { Push } from '../src/core/scenario/pushes.ts';

let engine: Engine;
const WALK = CAPTURE_PARAM_COUNT + CAPTURE_WALK_PARAM_COUNT;

const walk = (seconds: number, pushes?: Push[], encoding = 'capture-recover') => {
  const t = resolveTask({
    preset: 'robust-walk',
    episodeSeconds: seconds,
    encoding: { name: encoding, targetSpeed: 1.3 },
    pushes,
  });
  return { ...t, scenarios: undefined, aggregate: undefined, scenarioGate: undefined };
};

/** The walking centre (encodings/capture.ts) with the recovery genes at `recover` (normalised). */
function centre(recover: number[] = [0, 0]): Float32Array {
  const g = new Float32Array(WALK + CAPTURE_RECOVER_PARAM_COUNT);
  g.set(captureGenome({ torsoLean: 0, walkLean: 0.02 }));
  g.set(recover, WALK);
  return g;
}

describe('capture-recover encoding', () => {
  it('is the capture-walk genes, then the recovery genes; zero is nominal; other lengths are refused', () => {
    const task = walk(2);
    expect(genomeLength(task)).toBe(WALK + CAPTURE_RECOVER_PARAM_COUNT);
    for (let i = 0; i < CAPTURE_RECOVER_PARAMS.length; i++) {
      const p = CAPTURE_RECOVER_PARAMS[i];
      expect([captureRecoverParamValue(i, -1), captureRecoverParamValue(i, 0), captureRecoverParamValue(i, 1)]).toEqual(
        [p.lo, p.nominal, p.hi],
      );
    }
    const c = centre();
    const r = randomGenome(task, Rng.from(3, 'capture-recover'));
    expect(r.every((x, i) => Math.abs(x - c[i]) <= 0.25 + 1e-6)).toBe(true);
    expect(() => evaluate(new Float32Array(WALK), task, engine)).toThrow(
      /genome has 36 floats; encoding "capture-recover" with this task needs 38/,
    );
  });

  it('the crossing allowance: the usual width until the capture point passes the outer edge, then across', () => {
    // Swing leg on the right (side +1), stance foot at 0 (right coordinate), sole half-width 0.05.
    expect(crossWidth(0.2, 1, 0, 0, 0.05)).toBe(MIN_WIDTH);
    expect(crossWidth(0.2, 1, -0.05, 0, 0.05)).toBe(MIN_WIDTH);
    expect(crossWidth(0.2, 1, -0.075, 0, 0.05)).toBeCloseTo(MIN_WIDTH - 0.5 * (MIN_WIDTH + 0.2), 12);
    expect(crossWidth(0.2, 1, -0.2, 0, 0.05)).toBeCloseTo(-0.2, 12);
    // Mirrored: the left leg swings (side -1), the capture point beyond the right stance foot.
    expect(crossWidth(0.2, -1, 0.2, 0, 0.05)).toBeCloseTo(-0.2, 12);
    expect(stanceYieldBend(0.6, 0.9)).toBe(0);
    expect(stanceYieldBend(0.6, 1.15)).toBeCloseTo(0.3, 12);
    expect(stanceYieldBend(0.6, 2)).toBe(0.6);
  });

  describe('in the simulator', () => {
    beforeAll(async () => {
      engine = await loadEngine();
    });

    it('its centre walks 12 s pushed 250 N x 0.2 s from behind at 6 s; twice bit-identical, its hash fixed', () => {
      const push: Push[] = [{ at: 6, part: 'pelvis', force: { x: 250, y: 0, z: 0 }, seconds: 0.2 }];
      const a = evaluate(centre(), walk(12, push), engine);
      const b = evaluate(centre(), walk(12, push), engine);
      expect(a.gait.upright).toBe(true);
      expect(a.gait.distance).toBeGreaterThan(6);
      expect(b.stateHash).toBe(a.stateHash);
      expect(b.fitness).toBe(a.fitness);
      expect(a.stateHash).toBe('9cc89058cacbf08e');
    });

    it('the recovery genes change the walk (a genome without them, capture-walk, walks another trajectory)', () => {
      const push: Push[] = [{ at: 6, part: 'pelvis', force: { x: 0, y: 0, z: -250 }, seconds: 0.2 }];
      const a = evaluate(centre([1, 1]), walk(8, push), engine);
      const b = evaluate(centre([1, 1]).subarray(0, WALK), walk(8, push, 'capture-walk'), engine);
      expect(a.stateHash).not.toBe(b.stateHash);
    });
  });
});
