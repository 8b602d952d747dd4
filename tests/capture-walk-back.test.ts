/**
 * The capture encodings' walkBack setting (core/control/capture-route.ts): once it has stood at
 * the final flag, a walk back from within walkBack keeps the heading and steps toward the flag
 * (sideways or backward) instead of turning toward it while walking forward. Absent, the
 * controller is today's bit for bit (the golden vectors hold that for every preset). Real Rapier.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { Episode } from '../src/sim/episode.ts';
import { getEncoding } from '../src/core/control/encodings.ts';
import { CAPTURE_PARAM_COUNT } from '../src/core/control/capture-params.ts';
import { FlagRoute } from '../src/core/control/capture-route.ts';
import { createSensors } from '../src/core/control/controller.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';

let engine: Engine;
beforeAll(async () => {
  engine = await loadEngine();
});

const NOMINAL = new Float32Array(CAPTURE_PARAM_COUNT);

/**
 * The reach preset's controller standing at its flag (0.1 m behind the pelvis) from the start,
 * pushed forward at 1 s by 150 N x 0.2 s: the push carries it past the 0.2 m stand radius and it
 * walks back (the nominal genome from about 1.4 s to 3.2 s).
 */
function pushedStand(encoding: Record<string, unknown>, seconds = 3.5): TaskConfig {
  const t = resolveTask({
    preset: 'reach',
    episodeSeconds: seconds,
    target: { x: -0.1, z: 0, radius: 0.5 },
    pushes: [{ at: 1, part: 'pelvis', force: { x: 150, y: 0, z: 0 }, seconds: 0.2 }],
  });
  return { ...t, encoding: { ...t.encoding, ...encoding } as TaskConfig['encoding'] };
}

/** Control steps it walked, and how far its desired heading turned from the start (rad), over the episode. */
function walkedAndTurned(task: TaskConfig): { walking: number; turned: number } {
  const ctl = getEncoding(task.encoding.name).controller(NOMINAL, task);
  const ep = new Episode(engine, task, ctl);
  const st = { swing: -1, phase: 0, airborne: false, walking: false };
  const h = (ctl as unknown as { h: { hx: number; hz: number } }).h;
  let walking = 0,
    turned = 0;
  try {
    for (let i = 0; i < Math.round(task.episodeSeconds * task.stepHz); i++) {
      ep.step();
      (ctl as unknown as { readStepState(o: typeof st): void }).readStepState(st);
      if (st.walking) walking++;
      turned = Math.max(turned, Math.abs(Math.atan2(h.hz, h.hx)));
    }
  } finally {
    ep.close();
  }
  return { walking, turned };
}

describe('capture walkBack', () => {
  it('parses on the capture encodings and is refused when negative', () => {
    expect(resolveTask({ preset: 'reach', encoding: { name: 'capture', walkBack: 1 } }).encoding).toMatchObject({
      walkBack: 1,
    });
    expect(() => resolveTask({ preset: 'reach', encoding: { name: 'capture', walkBack: -1 } })).toThrow(/walkBack/);
  });

  it('without it the walk back to a flag behind turns the heading; with it the heading holds while it walks', () => {
    const today = walkedAndTurned(pushedStand({}));
    expect(today.walking).toBeGreaterThan(0);
    expect(today.turned).toBeGreaterThan(0.5);
    const back = walkedAndTurned(pushedStand({ walkBack: 1 }));
    expect(back.walking).toBeGreaterThan(0);
    expect(back.turned).toBeLessThan(1e-9);
  });

  it('changes the pushed stand (its hash) only when set, bit-identical run to run; a walk to the flag before it has stood there is unchanged', () => {
    const base = evaluate(NOMINAL, pushedStand({}), engine);
    const back = evaluate(NOMINAL, pushedStand({ walkBack: 1 }), engine);
    expect(back.stateHash).not.toBe(base.stateHash);
    expect(evaluate(NOMINAL, pushedStand({ walkBack: 1 }), engine).stateHash).toBe(back.stateHash);
    // The reach preset's walk to its flag (3 s, before it stands there): the same with the setting.
    const walk = resolveTask({ preset: 'reach', episodeSeconds: 3 });
    const withBack = { ...walk, encoding: { ...walk.encoding, walkBack: 1 } as TaskConfig['encoding'] };
    expect(evaluate(NOMINAL, withBack, engine).stateHash).toBe(evaluate(NOMINAL, walk, engine).stateHash);
  });

  it('the route points the walk back at the flag in the heading frame only after a stand within standRadius, and within walkBack', () => {
    const route = new FlagRoute([{ x: 0, z: 0, radius: 0.5 }], { standRadius: 0.2, targetSpeed: 0.5, walkBack: 1 });
    const s = createSensors();
    const out = { f: 0, s: 0 };
    const h = { hx: 1, hz: 0 };
    // 0.5 m past the flag (ahead of it along +x), never stood: no walk back yet.
    s.pos[0] = 0.5;
    expect(route.walking(s, true)).toBe(true);
    expect(route.walkingBack(s, h, out)).toBe(false);
    // Stands within the radius, then is carried 0.5 m to the right (+z) of it: the flag lies to its left.
    s.pos[0] = 0.1;
    expect(route.walking(s, true)).toBe(false);
    s.pos[0] = 0;
    s.pos[2] = 0.5;
    expect(route.walking(s, false)).toBe(true);
    expect(route.walkingBack(s, h, out)).toBe(true);
    expect(out.f).toBeCloseTo(0, 12);
    expect(out.s).toBeCloseTo(-1, 12);
    // Farther than walkBack: the walk turns toward the flag as before.
    s.pos[2] = 1.5;
    expect(route.walkingBack(s, h, out)).toBe(false);
  });
});
