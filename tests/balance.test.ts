/**
 * The balance encoding (core/balance.ts): genome -> parameters, the state machine, mirroring,
 * world-frame swing hip with foot-placement feedback, and exact angles.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { initPhysics } from '../src/sim/rapier.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { readFileSync } from 'node:fs';
import { decodeGenome, parseRunFile } from '../src/core/runfile/index.ts';
import { BALANCE_PARAMS, BALANCE_PARAM_COUNT, BalanceController, paramValue } from '../src/core/balance.ts';
import { createSensors, type Sensors } from '../src/core/controller.ts';
import { createActionFrame, genomeLength, getEncoding, randomGenome } from '../src/core/encodings.ts';
import { atan2 } from '../src/core/exact-math.ts';
import { PART, PART_COUNT, PARTS } from '../src/core/model.ts';
import { Rng } from '../src/core/rng.ts';
import { resolveTask } from '../src/core/task.ts';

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
    expect(genomeLength(task)).toBe(BALANCE_PARAM_COUNT);
    expect(BALANCE_PARAM_COUNT).toBe(PART_COUNT * getEncoding('balance').partSize);
    for (let i = 0; i < BALANCE_PARAM_COUNT; i++) {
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
    const c = new BalanceController(g, task), out = createActionFrame();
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
      const c = new BalanceController(g, task), out = createActionFrame(), s = standing(0);
      s.comVel[0] = v;
      c.control(s, out);
      return out.target[PART.thighL * 3 + 2];
    };
    const cv0 = paramValue(idx('cv0'), 0);
    expect(hip(1) - hip(0)).toBeCloseTo(cv0, 6);
    expect(hip(1)).toBeGreaterThan(hip(0));
  });

  it('atan2 from + - * / sqrt agrees with Math.atan2 to 1e-12 in every quadrant', () => {
    for (let k = 0; k < 2000; k++) {
      const a = -3.2 + k * 0.0032, r = 0.1 + (k % 7);
      const x = r * Math.cos(a), y = r * Math.sin(a);
      expect(Math.abs(atan2(y, x) - Math.atan2(y, x))).toBeLessThan(1e-12);
    }
    expect(atan2(0, 0)).toBe(0);
    expect(atan2(0, -1)).toBe(Math.PI);
  });

  describe('in the simulator', () => {
    beforeAll(async () => { await initPhysics(); });

    it('early termination: a fallen episode stops at the fall and keeps exactly the fitness it earned', () => {
      // The first of the GA's initial genomes (seed 1) that takes a step before it falls.
      let g: Float32Array = new Float32Array(BALANCE_PARAM_COUNT), full = evaluate(g, { ...task, endOnFall: false });
      for (let seed = 1; seed <= 40 && !(full.gait.steps > 0 && full.gait.fallSeconds! < task.episodeSeconds); seed++) {
        g = randomGenome(task, Rng.from(seed, 'early-termination'));
        full = evaluate(g, { ...task, endOnFall: false });
      }
      const early = evaluate(g, task);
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

    it('examples/walker.json: its best walks by every target of the walk task, on its engine build', async () => {
      const run = parseRunFile(readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8'), 'walker.json');
      await initPhysics(run.engine);
      const r = evaluate(decodeGenome(run.best[0].genome), run.config.task);
      expect(r.fitness).toBe(run.best[0].fitness);
      expect(r.gait.distance).toBeGreaterThanOrEqual(5);
      expect(r.gait.steps).toBeGreaterThanOrEqual(10);
      expect(r.gait.upright).toBe(true);
      expect(r.gait.seconds).toBe(run.config.task.episodeSeconds + 1);
      expect(r.gait.flight).toBeLessThan(0.1);
    });
  });
});
