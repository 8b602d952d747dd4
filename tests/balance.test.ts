/**
 * The balance encoding (core/control/balance.ts): genome -> parameters, the state machine, mirroring,
 * world-frame swing hip with foot-placement feedback, and exact angles.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import {
  BALANCE_PARAMS,
  BALANCE_PARAM_COUNT,
  BalanceController,
  balanceGenome,
  paramValue,
  STANDING,
} from '../src/core/control/balance.ts';
import { createSensors, type Sensors } from '../src/core/control/controller.ts';
import { createActionFrame, genomeLength, randomGenome } from '../src/core/control/encodings.ts';
import { atan2 } from '../src/core/util/exact-math.ts';
import { PART, PART_COUNT, PARTS } from '../src/core/body/model.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask } from '../src/core/task.ts';

let engine: Engine;

const task = resolveTask({ preset: 'walk' });
const idx = (name: string) => BALANCE_PARAMS.findIndex((p) => p.name === name);

/** Standing still: every part at its standing centre, unrotated, both feet down. */
function standing(step: number): Sensors {
  const s = createSensors();
  s.step = step;
  for (let i = 0; i < PART_COUNT; i++) {
    s.pos.set(PARTS[i].center, i * 3);
    s.rot[i * 4 + 3] = 1;
  }
  s.com[1] = 1;
  s.contactL = s.contactR = true;
  return s;
}

describe('balance encoding', () => {
  it('is one gene of 34 parameters, PART_COUNT pairs; zero is nominal, -1 and +1 the range ends', () => {
    // One gene: the genome is a single block of PART_COUNT pairs, and every parameter has an entry.
    expect(genomeLength(task)).toBe(PART_COUNT * 2);
    expect(BALANCE_PARAMS.length).toBe(genomeLength(task));
    for (let i = 0; i < BALANCE_PARAMS.length; i++) {
      const p = BALANCE_PARAMS[i];
      expect(p.lo).toBeLessThanOrEqual(p.nominal);
      expect(p.nominal).toBeLessThanOrEqual(p.hi);
      expect([paramValue(i, -1), paramValue(i, 0), paramValue(i, 1)]).toEqual([p.lo, p.nominal, p.hi]);
    }
    // Initial genomes lie around the nominal controller.
    const g = randomGenome(task, Rng.from(1, 'balance'));
    expect(g.every((x) => Math.abs(x) <= 0.25)).toBe(true);
  });

  it('swings for stateTime, lands on swing-foot contact, then the other leg swings, mirrored', () => {
    const g = new Float32Array(BALANCE_PARAM_COUNT);
    const c = new BalanceController(g, task),
      out = createActionFrame();
    const stateSteps = Math.ceil(paramValue(idx('stateTime'), 0) * task.stepHz);
    c.control(standing(0), out);
    const left = out.target.slice();
    // The left leg swings first: its knee bends by swingKnee0, the right (stance) one by stanceKnee0.
    expect(left[PART.shinL * 3 + 2]).toBeCloseTo(-paramValue(idx('swingKnee0'), 0), 6);
    expect(left[PART.shinR * 3 + 2]).toBeCloseTo(-paramValue(idx('stanceKnee0'), 0), 6);
    // Landing state after stateTime: the swing knee straightens to swingKnee1.
    c.control(standing(stateSteps), out);
    expect(out.target[PART.shinL * 3 + 2]).toBeCloseTo(-paramValue(idx('swingKnee1'), 0), 6);
    // Contact of the swing foot ends the landing: the right leg swings, mirroring the left's targets.
    c.control(standing(stateSteps + 1), out);
    const right = out.target.slice();
    expect(right[PART.shinR * 3 + 2]).toBeCloseTo(left[PART.shinL * 3 + 2], 6);
    expect(right[PART.thighR * 3 + 2]).toBeCloseTo(left[PART.thighL * 3 + 2], 6);
    expect(right[PART.thighR * 3]).toBeCloseTo(-left[PART.thighL * 3], 6);
  });

  it('places the swing foot toward the fall: more hip flexion when the centre of mass moves ahead', () => {
    const g = new Float32Array(BALANCE_PARAM_COUNT);
    const hip = (v: number) => {
      const c = new BalanceController(g, task),
        out = createActionFrame(),
        s = standing(0);
      s.comVel[0] = v;
      c.control(s, out);
      return out.target[PART.thighL * 3 + 2];
    };
    const cv0 = paramValue(idx('cv0'), 0);
    expect(hip(1) - hip(0)).toBeCloseTo(cv0, 6);
    expect(hip(1)).toBeGreaterThan(hip(0));
  });

  it('balanceGenome writes parameter values as genes (paramValue inverts it) and refuses unknown names and values out of range', () => {
    const g = balanceGenome({ stanceKnee1: 0, stanceAnkleFwd: 2, stateTime: 0.6 });
    expect(paramValue(idx('stanceKnee1'), g[idx('stanceKnee1')])).toBe(0);
    expect(paramValue(idx('stanceAnkleFwd'), g[idx('stanceAnkleFwd')])).toBeCloseTo(2, 6);
    expect(g[idx('stateTime')]).toBe(1);
    expect([...g].filter((x) => x !== 0)).toHaveLength(3);
    // @ts-expect-error a misspelt parameter name is a compile error; at run time it is refused by name
    expect(() => balanceGenome({ kneee: 1 })).toThrow(/unknown balance parameter "kneee"/);
    expect(() => balanceGenome({ stateTime: 2 })).toThrow(/stateTime = 2 is outside its range \[0\.12, 0\.6\]/);
  });

  it('stands within standRadius of the target (from the start, or at a touchdown): both legs in stance; too fast to stop, the rear leg steps', () => {
    const g = new Float32Array(BALANCE_PARAM_COUNT);
    const near = resolveTask({
      preset: 'walk',
      target: { x: 0.2, z: 0, radius: 0.5 },
      encoding: { name: 'balance', standRadius: 0.5 },
    });
    const out = createActionFrame();
    // Within standRadius from the start: standing at once, the same targets for both legs.
    const c = new BalanceController(g, near);
    c.control(standing(0), out);
    expect(out.target[PART.shinL * 3 + 2]).toBe(out.target[PART.shinR * 3 + 2]);
    expect(out.target[PART.shinL * 3 + 2]).toBeCloseTo(-paramValue(idx('stanceKnee1'), 0), 6);
    expect(out.target[PART.footL * 3 + 2]).toBe(out.target[PART.footR * 3 + 2]);
    // It lasts: after the swing state's time it has not started a step.
    c.control(standing(100), out);
    expect(out.target[PART.shinL * 3 + 2]).toBe(out.target[PART.shinR * 3 + 2]);
    // Moving too fast to stop over the feet (capture point past the toes): the rear leg steps.
    const fast = standing(101);
    fast.comVel[0] = 1;
    for (const p of [PART.thighR, PART.shinR, PART.footR]) fast.pos[p * 3] += 0.1;
    c.control(fast, out);
    expect(out.target[PART.shinL * 3 + 2]).toBeCloseTo(-paramValue(idx('swingKnee0'), 0), 6);
    expect(out.target[PART.shinR * 3 + 2]).toBeCloseTo(-paramValue(idx('stanceKnee0'), 0), 6);
    // Outside the radius it walks; arriving mid-swing does not stop it with a foot in the air:
    // it stands at the swing foot's touchdown.
    const far = resolveTask({
      preset: 'walk',
      target: { x: 1, z: 0, radius: 0.5 },
      encoding: { name: 'balance', standRadius: 0.5 },
    });
    const w = new BalanceController(g, far);
    const stateSteps = Math.ceil(paramValue(idx('stateTime'), 0) * far.stepHz);
    const arrived = (step: number, swingDown: boolean) => {
      const s = standing(step);
      for (let i = 0; i < PART_COUNT; i++) s.pos[i * 3] += 0.6;
      s.contactL = swingDown;
      return s;
    };
    w.control(standing(0), out);
    expect(out.target[PART.shinL * 3 + 2]).toBeCloseTo(-paramValue(idx('swingKnee0'), 0), 6);
    w.control(arrived(1, false), out);
    expect(out.target[PART.shinL * 3 + 2]).toBeCloseTo(-paramValue(idx('swingKnee0'), 0), 6);
    w.control(arrived(stateSteps, false), out);
    expect(out.target[PART.shinL * 3 + 2]).toBeCloseTo(-paramValue(idx('swingKnee1'), 0), 6);
    w.control(arrived(stateSteps + 1, true), out);
    expect(out.target[PART.shinL * 3 + 2]).toBe(out.target[PART.shinR * 3 + 2]);
    expect(out.target[PART.shinL * 3 + 2]).toBeCloseTo(-paramValue(idx('stanceKnee1'), 0), 6);
  });

  it('atan2 from + - * / sqrt agrees with Math.atan2 to 1e-12 in every quadrant', () => {
    for (let k = 0; k < 2000; k++) {
      const a = -3.2 + k * 0.0032,
        r = 0.1 + (k % 7);
      const x = r * Math.cos(a),
        y = r * Math.sin(a);
      expect(Math.abs(atan2(y, x) - Math.atan2(y, x))).toBeLessThan(1e-12);
    }
    expect(atan2(0, 0)).toBe(0);
    expect(atan2(0, -1)).toBe(Math.PI);
  });

  describe('in the simulator', () => {
    beforeAll(async () => {
      engine = await loadEngine();
    });

    it('early termination: a fallen episode stops at the fall and keeps exactly the fitness it earned', () => {
      // An initial genome that takes a step before it falls (seed 2 is the first such; seed 1 does not step).
      const g = randomGenome(task, Rng.from(2, 'early-termination'));
      const full = evaluate(g, { ...task, endOnFall: false }, engine);
      expect(full.gait.fallSeconds).toBeLessThan(task.episodeSeconds);
      const early = evaluate(g, task, engine);
      expect(full.steps).toBe(task.episodeSeconds * task.stepHz);
      expect(early.steps).toBeLessThan(full.steps);
      expect(early.gait.fallSeconds).toBe(full.gait.fallSeconds);
      expect(early.steps).toBe(Math.round(early.gait.fallSeconds! * task.stepHz));
      expect(early.gait.upright).toBe(false);
      expect(early.gait.steps).toBe(full.gait.steps);
      expect(early.fitness).toBe(full.fitness);
      expect(early.gait.steps).toBeGreaterThan(0);
      expect(early.fitness).toBeGreaterThan(0);
    });

    it('the hand-set STANDING genome stands: upright through a 10 s episode and its judging second, in place, without a step', () => {
      const stand = resolveTask({ preset: 'stand', encoding: { name: 'balance', standRadius: 1000 } });
      expect(stand.episodeSeconds).toBe(10);
      const r = evaluate(balanceGenome(STANDING), stand, engine);
      expect(r.gait.upright).toBe(true);
      expect(r.gait.seconds).toBe(11);
      expect(r.gait.steps).toBe(0);
      expect(Math.abs(r.gait.distance)).toBeLessThan(0.5);
      expect(r.fitness).toBeGreaterThan(0.9);
      // What stands is the double-support state with the ankle feedback: without standRadius the
      // same genome walks off and falls, and the nominal genome does not stand either.
      expect(
        evaluate(balanceGenome(STANDING), { ...stand, encoding: { ...stand.encoding, standRadius: undefined } }, engine)
          .gait.upright,
      ).toBe(false);
      expect(evaluate(new Float32Array(BALANCE_PARAM_COUNT), stand, engine).gait.upright).toBe(false);
    });

    it('standRadius absent and 0 are the same episode, bit for bit', () => {
      const g = randomGenome(task, Rng.from(3, 'stand-radius'));
      const a = evaluate(g, task, engine),
        b = evaluate(g, { ...task, encoding: { ...task.encoding, standRadius: 0 } }, engine);
      expect(task.encoding.standRadius).toBeUndefined();
      expect(b.stateHash).toBe(a.stateHash);
      expect(b.fitness).toBe(a.fitness);
    });

    it('push recovery: absent and {} are the same episode bit for bit; each option changes a pushed one; unknown options are refused by name', () => {
      // A walker from the walk preset's run, pushed sideways mid-stride (the case each option answers).
      const walker = resolveTask({
        preset: 'walk',
        episodeSeconds: 4,
        pushes: [{ at: 1.5, part: 'pelvis', force: { x: 0, y: 0, z: 250 }, seconds: 0.2 }],
      });
      const g = randomGenome(walker, Rng.from(5, 'recovery'));
      const plain = evaluate(g, walker, engine);
      const withRec = (recovery: Record<string, number>) =>
        evaluate(g, resolveTask({ ...walker, encoding: { ...walker.encoding, recovery } }), engine);
      expect(withRec({}).stateHash).toBe(plain.stateHash);
      const options: Record<string, number>[] = [
        { frame: 1 },
        { aim: 1 },
        { quickStep: 0.01 },
        { holdStep: 0.01 },
        { rollAssist: 1 },
        { smooth: 0.5 },
      ];
      for (const option of options) {
        expect(withRec(option).stateHash, JSON.stringify(option)).not.toBe(plain.stateHash);
      }
      expect(() => resolveTask({ preset: 'walk', encoding: { name: 'balance', recovery: { frames: 1 } } })).toThrow(
        /task\.encoding\.recovery/,
      );
      expect(() => resolveTask({ preset: 'walk', encoding: { name: 'balance', recovery: { frame: 2 } } })).toThrow(
        /task\.encoding\.recovery\.frame/,
      );
    });
  });
});
