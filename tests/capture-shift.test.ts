/**
 * The capture-shift encoding (core/control/capture-shift-params.ts on the capture controller):
 * capture-recover's genes then the weight-shift genes (a step's leg lifts only once the capture
 * point has moved off it, the other leg stepping if the stance foot unloads first; the walking
 * step placed on the speed shortfall). Its layout, the share and the lift decision as pure
 * functions, and in the simulator: its centre walks pushed, the same run twice bit-identical with
 * a fixed trajectory hash; with the shift and the placement off it walks capture-recover's
 * trajectory to the bit, and with them on another one (capture-recover's own files and golden
 * vectors cover the older layouts).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { CAPTURE_PARAM_COUNT, captureGenome } from '../src/core/control/capture-params.ts';
import { CAPTURE_WALK_PARAM_COUNT } from '../src/core/control/capture-walk-params.ts';
import { CAPTURE_RECOVER_PARAM_COUNT } from '../src/core/control/capture-recover-params.ts';
import {
  CAPTURE_SHIFT_PARAMS,
  CAPTURE_SHIFT_PARAM_COUNT,
  decodeCaptureShift,
  Lift,
  liftDecision,
  swingShare,
} from '../src/core/control/capture-shift-params.ts';
import { genomeLength, randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask } from '../src/core/task.ts';
import type { Push } from '../src/core/scenario/pushes.ts';

let engine: Engine;
const RECOVER = CAPTURE_PARAM_COUNT + CAPTURE_WALK_PARAM_COUNT + CAPTURE_RECOVER_PARAM_COUNT;

const walk = (seconds: number, pushes?: Push[], encoding = 'capture-shift') => {
  const t = resolveTask({
    preset: 'robust-walk',
    episodeSeconds: seconds,
    encoding: { name: encoding, targetSpeed: 1.3 },
    pushes,
  });
  return { ...t, scenarios: undefined, aggregate: undefined, scenarioGate: undefined };
};

/** The walking centre (encodings/capture.ts) with the weight-shift genes at `shift` (normalised). */
function centre(shift: number[] = [0, 0, 0]): Float32Array {
  const g = new Float32Array(RECOVER + CAPTURE_SHIFT_PARAM_COUNT);
  g.set(captureGenome({ torsoLean: 0, walkLean: 0.02 }));
  g.set(shift, RECOVER);
  return g;
}

const at = (x: number, z: number) => Float64Array.from([x, 0.1, z]);

describe('capture-shift encoding', () => {
  it('is the capture-recover genes, then the weight-shift genes; zero is nominal; other lengths are refused', () => {
    const task = walk(2);
    expect(genomeLength(task)).toBe(RECOVER + CAPTURE_SHIFT_PARAM_COUNT);
    const lo = decodeCaptureShift(Float32Array.from([-1, -1, -1]), 0),
      mid = decodeCaptureShift(Float32Array.from([0, 0, 0]), 0),
      hi = decodeCaptureShift(Float32Array.from([1, 1, 1]), 0);
    for (const p of CAPTURE_SHIFT_PARAMS)
      expect([lo[p.name], mid[p.name], hi[p.name]]).toEqual([p.lo, p.nominal, p.hi]);
    const c = centre();
    const r = randomGenome(task, Rng.from(3, 'capture-shift'));
    expect(r.every((x, i) => Math.abs(x - c[i]) <= 0.25 + 1e-6)).toBe(true);
    expect(() => evaluate(new Float32Array(RECOVER), task, engine)).toThrow(
      /genome has 38 floats; encoding "capture-shift" with this task needs 41/,
    );
  });

  it('the share runs from the stance foot (0) to the swing foot (1); the leg lifts once unloaded, swaps when the stance foot is', () => {
    const h = { hx: 1, hz: 0 };
    // Stance foot at the origin, swing foot 0.4 m behind it.
    expect(swingShare(h, at(0, 0), at(-0.4, 0), 0.1, 0)).toBe(0);
    expect(swingShare(h, at(0, 0), at(-0.4, 0), -0.1, 0.3)).toBeCloseTo(0.25, 12);
    expect(swingShare(h, at(0, 0), at(-0.4, 0), -0.6, 0)).toBe(1);
    // Feet together: nothing to shift.
    expect(swingShare(h, at(0, 0), at(0.02, 0), 0.02, 0)).toBe(0);
    const sh = { shiftGate: 0.3, shiftMax: 0.1, placeSpeed: 0 };
    expect(liftDecision(sh, 0.2, true, 0)).toBe(Lift.lift);
    expect(liftDecision(sh, 0.5, true, 0.05)).toBe(Lift.hold);
    expect(liftDecision(sh, 0.5, false, 0.05)).toBe(Lift.lift);
    expect(liftDecision(sh, 0.5, true, 0.1)).toBe(Lift.lift);
    expect(liftDecision(sh, 0.8, true, 0.05)).toBe(Lift.swap);
  });

  describe('in the simulator', () => {
    beforeAll(async () => {
      engine = await loadEngine();
    });

    it('its centre walks 12 s unpushed, faster than capture-recover’s; twice bit-identical, its hash fixed', () => {
      const a = evaluate(centre(), walk(12), engine);
      const b = evaluate(centre(), walk(12), engine);
      const recover = evaluate(centre().subarray(0, RECOVER), walk(12, undefined, 'capture-recover'), engine);
      expect(a.gait.upright).toBe(true);
      expect(a.gait.distance).toBeGreaterThan(recover.gait.distance);
      expect(b.stateHash).toBe(a.stateHash);
      expect(b.fitness).toBe(a.fitness);
      expect(a.stateHash).toBe('b0d44cacbb79656e');
    });

    it('with shiftMax and placeSpeed at 0 it walks capture-recover’s trajectory; with them on, another', () => {
      const push: Push[] = [{ at: 5, part: 'pelvis', force: { x: 0, y: 0, z: 250 }, seconds: 0.2 }];
      const off = evaluate(centre([0, -1, -1]), walk(8, push), engine);
      const recover = evaluate(centre().subarray(0, RECOVER), walk(8, push, 'capture-recover'), engine);
      const on = evaluate(centre([0, 1, 0]), walk(8, push), engine);
      expect(off.stateHash).toBe(recover.stateHash);
      expect(on.stateHash).not.toBe(recover.stateHash);
    });
  });
});
