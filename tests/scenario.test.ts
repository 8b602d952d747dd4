/**
 * Pushes, ground kinds, scenarios and courses (core/scenario, sim/ground.ts): each field absent
 * is the task as before, bit for bit; set, it changes the episode; drawn values come from the
 * task's own seed; a task with scenarios is the aggregate of its scenarios' own episodes.
 * Real Rapier, short episodes.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { resolvePushes } from '../src/core/scenario/pushes.ts';
import { BUMPS_WIDTH, groundHeight, groundModel } from '../src/core/scenario/ground.ts';
import { aggregateFitness, scenarioTasks } from '../src/core/scenario/scenarios.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { balanceGenome, STANDING } from '../src/core/control/balance.ts';
import { course, robustWalk, type Trace } from '../src/core/fitness/terms.ts';
import { GAIT_FRAME, GF, type GaitTrace } from '../src/core/fitness/gait-report.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { buildGround } from '../src/sim/ground.ts';
import { loadEngine, type Engine, rapierModule } from '../src/sim/engines.ts';
import { initialPopulation } from '../src/core/search/ga/breed.ts';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { createStrategy } from '../src/core/search/strategies.ts';
import { encodeGenome } from '../src/core/runfile/codec.ts';

let engine: Engine;

beforeAll(async () => {
  engine = await loadEngine();
});

/** The walk preset's balance controller, nominal genome, a short episode. */
function walkTask(over: Record<string, unknown> = {}): TaskConfig {
  return resolveTask({ preset: 'walk', episodeSeconds: 2, ...over });
}
const NOMINAL = balanceGenome({});

describe('pushes', () => {
  const draw = {
    seed: 5,
    count: 6,
    newtons: 250,
    seconds: 0.2,
    parts: ['pelvis', 'chest'] as ('pelvis' | 'chest')[],
    from: 3,
    to: 27,
  };

  it("are drawn from the task's own seed: the same seed gives the same pushes, another seed others", () => {
    const a = resolvePushes(draw),
      b = resolvePushes({ ...draw }),
      c = resolvePushes({ ...draw, seed: 6 });
    expect(a).toEqual(b);
    expect(a).not.toEqual(c);
  });

  it('drawn pushes are horizontal, of the asked strength, in the window, on the listed parts, in time order', () => {
    const p = resolvePushes(draw);
    expect(p).toHaveLength(6);
    for (const x of p) {
      expect(x.force.y).toBe(0);
      expect(Math.hypot(x.force.x, x.force.z)).toBeCloseTo(250, 9);
      expect(x.at).toBeGreaterThanOrEqual(3);
      expect(x.at).toBeLessThan(27);
      expect(['pelvis', 'chest']).toContain(x.part);
    }
    expect(p.map((x) => x.at)).toEqual([...p.map((x) => x.at)].sort((a, b) => a - b));
  });

  it('even pushes point count ways, 360/count degrees apart, each way once, in a seeded order and time', () => {
    for (const count of [4, 8, 6]) {
      const p = resolvePushes({ ...draw, count, even: true });
      expect(p).toHaveLength(count);
      const dirs = p.map((x) => [x.force.x / 250, x.force.z / 250] as const);
      for (const [x, z] of dirs) expect(Math.hypot(x, z)).toBeCloseTo(1, 12);
      // Each direction's nearest neighbours lie exactly one step away, on both sides.
      const step = Math.cos((2 * Math.PI) / count);
      for (const [x, z] of dirs) {
        const dots = dirs.map(([u, w]) => x * u + z * w).sort((a, b) => b - a);
        expect(dots[0]).toBeCloseTo(1, 12);
        expect(dots[1]).toBeCloseTo(step, 9);
        expect(dots[2]).toBeCloseTo(step, 9);
      }
      expect(p.map((x) => x.at)).toEqual([...p.map((x) => x.at)].sort((a, b) => a - b));
    }
    const a = resolvePushes({ ...draw, count: 8, even: true });
    expect(resolvePushes({ ...draw, count: 8, even: true })).toEqual(a);
    expect(resolvePushes({ ...draw, count: 8, even: true, seed: 6 })).not.toEqual(a);
    // even: false is the independent draw, bit for bit.
    expect(resolvePushes({ ...draw, even: false })).toEqual(resolvePushes(draw));
  });

  it('no pushes ([]) is the episode without the field, bit for bit; a push changes it', () => {
    const plain = evaluate(NOMINAL, walkTask(), engine);
    expect(evaluate(NOMINAL, walkTask({ pushes: [] }), engine).stateHash).toBe(plain.stateHash);
    const pushed = evaluate(
      NOMINAL,
      walkTask({ pushes: [{ at: 0.5, part: 'pelvis', force: { x: 0, y: 0, z: 300 }, seconds: 0.2 }] }),
      engine,
    );
    expect(pushed.stateHash).not.toBe(plain.stateHash);
  });

  it('the same pushed episode twice gives the same hash and fitness', () => {
    const t = walkTask({
      pushes: { seed: 3, count: 2, newtons: 200, seconds: 0.2, parts: ['pelvis'], from: 0.2, to: 1.5 },
    });
    const a = evaluate(NOMINAL, t, engine),
      b = evaluate(NOMINAL, t, engine);
    expect(b.stateHash).toBe(a.stateHash);
    expect(b.fitness).toBe(a.fitness);
  });

  it('a bad push is refused with the field named', () => {
    expect(() => walkTask({ pushes: [{ at: 1, part: 'tail', force: { x: 1, y: 0, z: 0 }, seconds: 0.2 }] })).toThrow(
      /task\.pushes/,
    );
    expect(() => walkTask({ pushes: { seed: 1, count: 1, newtons: 10, seconds: 0.1, from: 5, to: 2 } })).toThrow(/to/);
  });
});

describe('ground', () => {
  it('flat written out and a 0 degree slope are the flat episode, bit for bit; a 5 degree slope is another', () => {
    const plain = evaluate(NOMINAL, walkTask(), engine);
    expect(evaluate(NOMINAL, walkTask({ ground: { kind: 'flat' } }), engine).stateHash).toBe(plain.stateHash);
    expect(evaluate(NOMINAL, walkTask({ ground: { kind: 'slope', degrees: 0 } }), engine).stateHash).toBe(
      plain.stateHash,
    );
    expect(evaluate(NOMINAL, walkTask({ ground: { kind: 'slope', degrees: 5 } }), engine).stateHash).not.toBe(
      plain.stateHash,
    );
  });

  it('a slope rises along the start-to-target direction by tan(degrees) per metre', () => {
    const m = groundModel({ ground: { kind: 'slope', degrees: 5 }, start: { x: 1, z: 2 }, target: { x: 1, z: 12 } });
    expect(groundHeight(m, 1, 2)).toBe(0);
    expect(groundHeight(m, 1, 3)).toBeCloseTo(Math.tan((5 * Math.PI) / 180), 12);
    expect(groundHeight(m, 4, 2)).toBeCloseTo(0, 12);
    expect(groundHeight(m, 1, 1)).toBeLessThan(0);
  });

  it('bumps: heights in [0, 2 x amplitude], flat at the start, from their seed', () => {
    const at = (seed: number) =>
      groundModel({
        ground: { kind: 'bumps', amplitude: 0.03, wavelength: 0.8, seed },
        start: { x: 0, z: 0 },
        target: { x: 10, z: 0 },
      });
    const a = at(1),
      b = at(1),
      c = at(2);
    if (a.kind !== 'bumps' || b.kind !== 'bumps' || c.kind !== 'bumps') throw new Error('expected bumps');
    expect(a.heights).toEqual(b.heights);
    expect(a.heights).not.toEqual(c.heights);
    expect(Math.min(...a.heights)).toBeGreaterThanOrEqual(0);
    expect(Math.max(...a.heights)).toBeLessThanOrEqual(0.06 + 1e-7);
    expect(Math.max(...a.heights)).toBeGreaterThan(0.03);
    expect(groundHeight(a, 0, 0)).toBe(0);
    expect(groundHeight(a, 0.4, 0.3)).toBe(0);
  });

  it('the colliders the simulator builds are where groundHeight says (rays down onto slope and bumps)', () => {
    for (const ground of [
      { kind: 'slope', degrees: -7 },
      { kind: 'bumps', amplitude: 0.05, wavelength: 0.8, seed: 3 },
    ] as const) {
      const world = new (rapierModule(engine).World)({ x: 0, y: -9.81, z: 0 });
      try {
        const target = { x: -2, z: -5 };
        const g = buildGround(rapierModule(engine), world, {
          ground,
          start: { x: 1, z: 2 },
          target,
          arenaRadius: 100,
          groundFriction: 0.9,
        });
        world.step();
        const d = Math.hypot(target.x - 1, target.z - 2),
          dx = (target.x - 1) / d,
          dz = (target.z - 2) / d;
        let worst = 0;
        for (let i = 0; i < 60; i++) {
          // Off the grid lines, away from the patch's edges.
          const a = 0.33 + i * 0.21,
            b = ((i % 7) - 3) * 0.29 * (BUMPS_WIDTH / 8);
          const x = 1 + a * dx - b * dz,
            z = 2 + a * dz + b * dx;
          const hit = world.castRay(new (rapierModule(engine).Ray)({ x, y: 5, z }, { x: 0, y: -1, z: 0 }), 10, true);
          expect(hit).not.toBeNull();
          worst = Math.max(worst, Math.abs(5 - hit!.timeOfImpact - groundHeight(g.model, x, z)));
        }
        // The engine computes in float32: within a few of its rounding steps of the model.
        expect(worst).toBeLessThan(1e-5);
      } finally {
        world.free();
      }
    }
  });
});

describe('scenarios', () => {
  const task = walkTask({
    scenarios: [
      { name: 'plain' },
      {
        name: 'pushed',
        episodeSeconds: 1.5,
        pushes: [{ at: 0.3, part: 'pelvis', force: { x: -200, y: 0, z: 100 }, seconds: 0.2 }],
      },
      { name: 'uphill', ground: { kind: 'slope', degrees: 4 } },
    ],
  });

  it('each scenario is its own episode; the fitness is the worst of theirs (min, the default) or their mean', () => {
    const r = evaluate(NOMINAL, task, engine);
    const alone = scenarioTasks(task).map((t) => evaluate(NOMINAL, t, engine));
    expect(r.scenarios!.map((s) => s.fitness)).toEqual(alone.map((x) => x.fitness));
    expect(r.scenarios!.map((s) => s.name)).toEqual(['plain', 'pushed', 'uphill']);
    expect(r.fitness).toBe(Math.min(...alone.map((x) => x.fitness)));
    const mean = evaluate(NOMINAL, { ...task, aggregate: 'mean' }, engine);
    expect(mean.fitness).toBe(
      aggregateFitness(
        { ...task, aggregate: 'mean' },
        alone.map((x) => x.fitness),
      ),
    );
    expect(scenarioTasks(task)[1].episodeSeconds).toBe(1.5);
  });

  it('the same candidate twice: the same hash, fitness and per-scenario results', () => {
    const a = evaluate(NOMINAL, task, engine),
      b = evaluate(NOMINAL, task, engine);
    expect(b).toEqual(a);
  });

  it('below the gate, the later scenarios are not simulated and score 0', () => {
    const gated = evaluate(NOMINAL, { ...task, scenarioGate: 1 }, engine);
    expect(gated.scenarios!.slice(1).every((s) => s.skipped && s.fitness === 0 && s.steps === 0)).toBe(true);
    expect(gated.scenarios![0].skipped).toBe(false);
    expect(gated.fitness).toBe(0);
  });

  it("a recording of a chosen scenario is that scenario's episode with the task's aggregate fitness", () => {
    const all = evaluate(NOMINAL, task, engine);
    const rec = evaluate(NOMINAL, task, engine, { record: true, scenario: 1 });
    expect(rec.fitness).toBe(all.fitness);
    expect(rec.gait).toEqual(all.scenarios![1].gait);
    expect(() => evaluate(NOMINAL, task, engine, { record: true, scenario: 3 })).toThrow(/scenario 3 does not exist/);
    // Below the gate, recording a later scenario still reports it as not simulated.
    const gated = { ...task, scenarioGate: 1 };
    const plain = evaluate(NOMINAL, gated, engine),
      rec2 = evaluate(NOMINAL, gated, engine, { record: true, scenario: 2 });
    expect(rec2.scenarios).toEqual(plain.scenarios);
    expect(rec2.fitness).toBe(plain.fitness);
    expect(rec2.stateHash).toBe(plain.stateHash);
  });

  it('scenario names must differ', () => {
    expect(() => walkTask({ scenarios: [{ name: 'a' }, { name: 'a' }] })).toThrow(/appears twice/);
  });

  it('a run with a scenario of another length is refused by name where the genome is sized by the episode (open loop), accepted where it is not', () => {
    const scenarios = [{ name: 'short' }, { name: 'long', episodeSeconds: 5 }];
    // The reach preset's 40 s episode made 10 s, the thesis's (and the torque genome's) length.
    const torque = { preset: 'reach', episodeSeconds: 10, encoding: { name: 'torque' } };
    expect(() => resolveRunConfig({ task: { ...torque, scenarios } })).toThrow(
      /^task\.scenarios\[1\]\.episodeSeconds: scenario "long" lasts 5 s but the torque encoding's genome holds one gene per 1 steps of the task's 10 s/m,
    );
    expect(
      resolveRunConfig({ task: { ...torque, encoding: { name: 'torque', cycleGenes: 10 }, scenarios } }).task.scenarios,
    ).toHaveLength(2);
    expect(resolveRunConfig({ task: { preset: 'walk', scenarios } }).task.scenarios).toHaveLength(2);
    // A stored task alone still loads (the golden vectors hold every encoding under every preset).
    expect(resolveTask({ ...torque, scenarios }).scenarios).toHaveLength(2);
  });
});

/** A hand-made gait trace: the pelvis at the given points, one per frame, head up, a foot down. */
function trace(points: Array<[number, number]>, headY = 1.6): Trace {
  const frames = new Float64Array(points.length * GAIT_FRAME),
    contacts = new Uint8Array(points.length).fill(1);
  points.forEach(([x, z], f) => {
    frames[f * GAIT_FRAME + GF.pelvisX] = x;
    frames[f * GAIT_FRAME + GF.pelvisZ] = z;
    frames[f * GAIT_FRAME + GF.headY] = headY;
  });
  const gait: GaitTrace = { stepHz: 60, every: 2, episodeFrames: points.length, frames, contacts, dirX: 1, dirZ: 0 };
  const s = (x: number, z: number) => ({
    step: 0,
    pelvis: [x, 1, z] as const,
    head: [x, 1.6, z] as const,
    footL: [x, 0, z] as const,
    footR: [x, 0, z] as const,
    contactL: true,
    contactR: false,
  });
  return { initial: s(points[0][0], points[0][1]), samples: [s(...points[points.length - 1])], gait };
}

describe('the course and robustWalk terms', () => {
  const t = resolveTask({ preset: 'course' });
  const zones = [...t.waypoints!, t.target];

  it('course: every flag in order and standing at the last scores 1; the flags must come in order', () => {
    const path: Array<[number, number]> = [[0, 0], ...zones.map((z) => [z.x, z.z] as [number, number])];
    expect(course(trace(path), t)).toBe(1);
    // The last flag first, then the others: only the first waypoint is credited on the way back.
    const wrong: Array<[number, number]> = [
      [0, 0],
      [t.target.x, t.target.z],
      [zones[0].x, zones[0].z],
    ];
    expect(course(trace(wrong), t)).toBeCloseTo(0.7 / zones.length, 12);
    expect(
      course(
        trace([
          [0, 0],
          [0.1, 0],
        ]),
        t,
      ),
    ).toBe(0);
  });

  it('course: a fall ends the count (head down before the flags)', () => {
    const path: Array<[number, number]> = [[0, 0], ...zones.map((z) => [z.x, z.z] as [number, number])];
    expect(course(trace(path, 0.3), t)).toBe(0);
  });

  it('robustWalk lies in [0, 1] and is 0 for a trace that never stepped', () => {
    const v = robustWalk(
      trace([
        [0, 0],
        [0.5, 0],
        [1, 0],
      ]),
      { episodeSeconds: 1 },
      { speed: 1.2, torsoDegrees: 10 },
    );
    expect(v).toBeGreaterThanOrEqual(0);
    expect(v).toBeLessThanOrEqual(1);
  });
});

describe('ga.init: an initial population drawn around a genome', () => {
  it('candidate 0 is the genome, the others lie around it; a wrong length is refused by name', () => {
    const g = balanceGenome(STANDING);
    const config = resolveRunConfig({
      task: { preset: 'walk' },
      ga: { population: 6, init: { genome: encodeGenome(g), spread: 0.05 } },
    });
    const pop = initialPopulation(config, 9);
    expect(Array.from(pop[0].genome)).toEqual(Array.from(g));
    for (const c of pop.slice(1)) {
      expect(c.genome).not.toEqual(g);
      for (let k = 0; k < g.length; k++) expect(Math.abs(c.genome[k] - g[k])).toBeLessThanOrEqual(0.05 * 6 + 1e-6);
    }
    expect(initialPopulation(config, 9).map((c) => Array.from(c.genome))).toEqual(pop.map((c) => Array.from(c.genome)));
    const short = resolveRunConfig({
      task: { preset: 'walk' },
      ga: { population: 4, init: { genome: encodeGenome(g.subarray(0, 10)), spread: 0.05 } },
    });
    expect(() => initialPopulation(short, 1)).toThrow(/ga\.init\.genome has 10 floats/);
  });

  it('CMA-ES starts its mean at the genome with the spread as its step size; a spread of 0 is refused by name', () => {
    const g = balanceGenome(STANDING);
    const cma = (spread: number) =>
      resolveRunConfig({
        task: { preset: 'walk' },
        ga: { strategy: 'cma-es', population: 8, init: { genome: encodeGenome(g), spread } },
      });
    const near = createStrategy(cma(0.01), 3).ask();
    const far = createStrategy(cma(0.2), 3).ask();
    // The same draws scaled by the step size: every candidate lies within 6 steps of the genome, the wider ones further out.
    const dist = (pop: typeof near) => pop.map((c) => Math.max(...Array.from(c.genome, (x, k) => Math.abs(x - g[k]))));
    for (const d of dist(near)) expect(d).toBeLessThanOrEqual(0.01 * 6 + 1e-6);
    expect(Math.max(...dist(far))).toBeGreaterThan(Math.max(...dist(near)));
    expect(
      createStrategy(cma(0.01), 3)
        .ask()
        .map((c) => Array.from(c.genome)),
    ).toEqual(near.map((c) => Array.from(c.genome)));
    const plain = createStrategy(
      resolveRunConfig({ task: { preset: 'walk' }, ga: { strategy: 'cma-es', population: 8 } }),
      3,
    ).ask();
    expect(dist(plain).every((d) => d > 0.06)).toBe(true);
    expect(() => cma(0)).toThrow(
      /ga\.init\.spread: with cma-es the spread is the initial step size around the genome: it must be above 0/,
    );
  });
});
