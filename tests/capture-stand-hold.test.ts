/**
 * The capture encodings' stand settings (core/control/capture-route.ts): `resumeRadius` (a push
 * that carries a stand out of its radius finishes its recovery before any walk back) and
 * `standStagger` (a recovery stands again only with the feet this close fore and aft). Absent,
 * the controller is today's bit for bit (the golden vectors hold that for every preset); set,
 * they change the pushed stand. Real Rapier.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { Episode } from '../src/sim/episode.ts';
import { getEncoding } from '../src/core/control/encodings.ts';
import { CAPTURE_PARAM_COUNT } from '../src/core/control/capture-params.ts';
import type { CaptureController } from '../src/core/control/capture.ts';
import { resolveTask } from '../src/core/task.ts';
import type { TaskConfig } from '../src/core/task.ts';
import { firstLeg } from '../src/core/control/capture-support.ts';
import { resolvePushes } from '../src/core/scenario/pushes.ts';
import { standSearchTask } from '../src/core/judge/sections.ts';

let engine: Engine;
beforeAll(async () => {
  engine = await loadEngine();
});

const NOMINAL = new Float32Array(CAPTURE_PARAM_COUNT);

/**
 * The reach preset's controller (its route settings, without the preset's stand settings) standing at its flag from the start (the flag 0.1 m behind the
 * pelvis, inside its 0.2 m stand radius), pushed forward once at 1 s by 150 N x 0.2 s: the push
 * carries the pelvis out of the stand radius while it recovers.
 */
function pushedStand(encoding: Record<string, unknown>, force = { x: 150, y: 0, z: 0 }): TaskConfig {
  const t = resolveTask({
    preset: 'reach',
    episodeSeconds: 5,
    target: { x: -0.1, z: 0, radius: 0.5 },
    pushes: [{ at: 1, part: 'pelvis', force, seconds: 0.2 }],
  });
  // The preset's route without its stand settings (it has them): today's controller, plus what the case sets.
  const route = { name: 'capture', standRadius: 0.2, targetSpeed: 0.5 };
  return {
    ...t,
    encoding: {
      ...t.encoding,
      resumeRadius: undefined,
      unloadedStep: undefined,
      ...route,
      ...encoding,
    } as TaskConfig['encoding'],
  };
}

/** Control steps at which the controller walked toward the flag, and the farthest the pelvis got from it (m). */
function walked(task: TaskConfig): { walking: number; farthest: number } {
  const ctl = getEncoding(task.encoding.name).controller(NOMINAL, task) as CaptureController;
  const ep = new Episode(engine, task, ctl);
  const st = { swing: -1, phase: 0, airborne: false, walking: false };
  let walking = 0,
    farthest = 0;
  try {
    for (let i = 0; i < Math.round(task.episodeSeconds * task.stepHz); i++) {
      ep.step();
      ctl.readStepState(st);
      if (st.walking) walking++;
      const s = ep.readSensors();
      farthest = Math.max(farthest, Math.hypot(s.pos[0] - task.target.x, s.pos[2] - task.target.z));
    }
  } finally {
    ep.close();
  }
  return { walking, farthest };
}

describe('capture stand settings', () => {
  it('parse on the capture encodings, and a resumeRadius inside the stand radius is refused by name', () => {
    const t = resolveTask({ preset: 'reach', encoding: { name: 'capture', resumeRadius: 0.5, standStagger: 0.05 } });
    expect(t.encoding).toMatchObject({ resumeRadius: 0.5, standStagger: 0.05 });
    expect(() => resolveTask({ preset: 'reach', encoding: { name: 'capture', standStagger: -1 } })).toThrow(
      /standStagger/,
    );
    expect(() => getEncoding('capture').controller(NOMINAL, pushedStand({ resumeRadius: 0.1 }))).toThrow(
      /encoding.resumeRadius \(0.1\) must be at least encoding.standRadius \(0.2\)/,
    );
  });

  it('without resumeRadius a push out of the stand radius starts the walk back mid-recovery; with it the recovery stands first', () => {
    const today = walked(pushedStand({}));
    // The push carries the pelvis past the 0.2 m radius (the case the setting is for) ...
    expect(today.farthest).toBeGreaterThan(0.2);
    // ... and today's controller walks back to the flag.
    expect(today.walking).toBeGreaterThan(0);
    const held = walked(pushedStand({ resumeRadius: 0.6 }));
    expect(held.farthest).toBeGreaterThan(0.2);
    expect(held.farthest).toBeLessThan(0.6);
    expect(held.walking).toBe(0);
  });

  it('each setting changes the pushed stand (its hash), the same run twice is bit-identical, and absent is the default', () => {
    const base = evaluate(NOMINAL, pushedStand({}), engine);
    const again = evaluate(NOMINAL, pushedStand({}), engine);
    expect(again.stateHash).toBe(base.stateHash);
    // The default stagger written out is the same controller.
    expect(evaluate(NOMINAL, pushedStand({ standStagger: 0.15 }), engine).stateHash).toBe(base.stateHash);
    const resume = evaluate(NOMINAL, pushedStand({ resumeRadius: 0.6 }), engine);
    expect(resume.stateHash).not.toBe(base.stateHash);
    expect(evaluate(NOMINAL, pushedStand({ resumeRadius: 0.6 }), engine).stateHash).toBe(resume.stateHash);
    // Pushed sideways harder (200 N) it steps out and closes; with no stagger allowed it never stands again.
    const side = { x: 0, y: 0, z: 200 };
    const closes = evaluate(NOMINAL, pushedStand({ resumeRadius: 0.6 }, side), engine);
    const never = evaluate(NOMINAL, pushedStand({ resumeRadius: 0.6, standStagger: 0 }, side), engine);
    expect(never.stateHash).not.toBe(closes.stateHash);
  });

  it('the reach and course presets leave the stand settings unset (retrained with them, fewer seeds took the pushes)', () => {
    for (const preset of ['reach', 'course']) {
      const e = resolveTask({ preset }).encoding as Record<string, unknown>;
      expect([e.resumeRadius, e.unloadedStep, e.standStagger], preset).toEqual([undefined, undefined, undefined]);
    }
  });

  it("the judge looks for the course's stand past its first push (a best may reach the last flag that late)", () => {
    const course = resolveTask({ preset: 'course' });
    const first = resolvePushes(course.pushes)[0].at;
    expect(first).toBeGreaterThan(30);
    expect(standSearchTask(course).episodeSeconds).toBeGreaterThan(first);
  });

  it('unloadedStep: from staggered feet a recovery toward the front steps with the rear foot, the one the body has left', () => {
    const h = { hx: 1, hz: 0 };
    // Left foot 0.12 m behind the right, the centre of mass ahead of both and a little right of centre.
    const l = new Float64Array([3.98, 0.1, -0.15]),
      r = new Float64Array([4.1, 0.1, 0.12]);
    const cf = 4.2,
      cs = 0.01,
      xiS = 0.01;
    // Today's rule: the leg the body leans away from sideways (the left, since it leans right) ...
    expect(firstLeg(h, l, r, xiS, -0.04, cf)).toBe(1);
    expect(firstLeg(h, l, r, xiS, cs, cf)).toBe(0);
    // ... with unloadedStep the rear foot, whichever side the body leans to.
    expect(firstLeg(h, l, r, xiS, -0.04, cf, 0.05)).toBe(0);
    // Pushed backward (the centre of mass behind both feet): the front foot.
    expect(firstLeg(h, l, r, xiS, cs, 3.8, 0.05)).toBe(1);
    // Feet side by side within the threshold: today's rule.
    expect(firstLeg(h, l, r, xiS, -0.04, cf, 0.2)).toBe(1);
    // A capture point beyond a foot sideways still steps that side first.
    expect(firstLeg(h, l, r, 0.3, cs, cf, 0.05)).toBe(1);
  });
});
