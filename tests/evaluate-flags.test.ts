import { beforeAll, describe, expect, it, vi } from 'vitest';
import { loadEngine, type Engine, rapierModule } from '../src/sim/engines.ts';
import { checkAndHash, evaluate, type EvalFlags } from '../src/sim/evaluate.ts';
import { Hasher } from '../src/core/util/hash.ts';
import { PART_COUNT } from '../src/core/body/model.ts';
import { ConfigError, PRESET_NAMES, resolveTask } from '../src/core/task.ts';
import { genomeLength, randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';

let engine: Engine;

describe('evaluate: bad states end the episode with fitness 0 and a flag', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });

  it('a NaN in the genome is caught, never returned as a fitness', () => {
    const task = resolveTask({ preset: 'stand', episodeSeconds: 2 });
    const g = new Float32Array(genomeLength(task));
    g[5] = NaN;
    const r = evaluate(g, task, engine);
    expect(r.flags.nonFinite).toBe(true);
    expect(r.fitness).toBe(0);
    expect(r.terms).toEqual({ headHeight: 0 });
    expect(r.steps).toBe(0);
    // An out-of-range value is refused the same way; a recording still has the spawn frame.
    g[5] = 1.5;
    const rec = evaluate(g, task, engine, { record: true });
    expect(rec.flags.nonFinite).toBe(true);
    expect(rec.poses.length).toBe(17 * 7);
  });

  it('a body flung out of the arena ends the episode', () => {
    const task = resolveTask({
      episodeSeconds: 4,
      arenaRadius: 2,
      target: { x: 1.5, z: 0 },
      encoding: { name: 'force-torque', forceScale: 60 },
    });
    const g = randomGenome(task, Rng.from(3, 'flags'));
    // Every part pushes hard along +x for the whole episode.
    for (let i = 0; i < g.length; i++) g[i] = 1;
    const r = evaluate(g, task, engine);
    expect(r.flags.outOfArena).toBe(true);
    expect(r.fitness).toBe(0);
    expect(r.steps).toBeLessThan(240);
  });

  it('a genome of the wrong length is refused with a message', () => {
    const task = resolveTask({ episodeSeconds: 1, encoding: { name: 'torque' } });
    expect(() => evaluate(new Float32Array(10), task, engine)).toThrow(
      /genome has 10 floats; encoding "torque" with this task needs 3060/,
    );
  });

  it('recording does not change the result', () => {
    const task = resolveTask({ preset: 'walk-thesis', episodeSeconds: 2 });
    const g = randomGenome(task, Rng.from(9, 'rec'));
    // What only a recording carries: the poses, the gait trace and the motors' targets and gains.
    const {
      poses,
      extraPoses,
      gaitTrace,
      motorTargets: _t,
      motorGains: _g,
      ...recorded
    } = evaluate(g, task, engine, {
      record: true,
    });
    expect(recorded).toEqual(evaluate(g, task, engine));
    expect(poses.length).toBe((recorded.steps + 1) * 17 * 7);
    // The judging second: a pose per step and a gait frame every second step, until it ends (a full second, or a fall).
    const judged = extraPoses.length / (17 * 7) - 1;
    expect(judged).toBeGreaterThan(0);
    expect(judged).toBeLessThanOrEqual(task.stepHz);
    expect(gaitTrace.contacts.length).toBe(gaitTrace.episodeFrames + judged / 2);
    expect(gaitTrace.episodeFrames).toBe(recorded.steps / 2 + 1);
  });
});

describe('evaluate: a blown-up episode hashes the same on every machine', () => {
  /** A float whose bits are `bits` (float32). */
  const f32 = (bits: number) => new Float32Array(new Uint32Array([bits]).buffer)[0];
  /** Bodies at distinct finite poses, except body 5 whose x is the given value. */
  const bodiesWith = (x5: number) =>
    ({
      bodies: Array.from({ length: PART_COUNT }, (_, i) => ({
        translation: () => ({ x: i === 5 ? x5 : 0.1 * i, y: 1, z: 0 }),
        rotation: () => ({ x: 0, y: 0, z: 0, w: 1 }),
      })),
    }) as unknown as Parameters<typeof checkAndHash>[0];
  const check = (x5: number) => {
    const h = new Hasher(),
      flags: EvalFlags = { nonFinite: false, outOfArena: false };
    const ok = checkAndHash(bodiesWith(x5), resolveTask(), h, flags);
    return { ok, flags, hash: h.hex() };
  };

  it('+NaN, -NaN, another NaN payload and Infinity give one hash and the nonFinite flag', () => {
    // WebAssembly leaves NaN's sign (and payload) to the CPU: the hash must not see it.
    const results = [f32(0x7fc00000), f32(0xffc00000), f32(0x7fc00001), Infinity].map(check);
    expect(new Set(results.map((r) => r.hash)).size).toBe(1);
    for (const r of results) {
      expect(r.ok).toBe(false);
      expect(r.flags).toEqual({ nonFinite: true, outOfArena: false });
    }
    // ...and differs from the hash of a finite state.
    expect(check(0.5).ok).toBe(true);
    expect(check(0.5).hash).not.toBe(results[0].hash);
  });
});

describe('evaluate: the WASM world is freed on every path', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });

  it('a world whose building fails half-way is freed before the error propagates', () => {
    const task = resolveTask({ episodeSeconds: 1 });
    // A task that fails inside buildWorld, after the world exists (a TaskConfig is trusted there).
    const broken = { ...task, start: undefined } as unknown as typeof task;
    const free = vi.spyOn(rapierModule(engine).World.prototype, 'free');
    try {
      expect(() => evaluate(new Float32Array(genomeLength(task)), broken, engine)).toThrow(TypeError);
      expect(free).toHaveBeenCalledTimes(1);
      free.mockClear();
      evaluate(new Float32Array(genomeLength(task)), task, engine);
      expect(free).toHaveBeenCalledTimes(1);
    } finally {
      free.mockRestore();
    }
  });
});

describe('task config validation', () => {
  it('names the field and the problem', () => {
    expect(() => resolveTask({ episodeSeconds: -1 })).toThrow(ConfigError);
    expect(() => resolveTask({ episodeSeconds: -1 })).toThrow(/task\.episodeSeconds: /);
    expect(() => resolveTask({ encoding: { name: 'jets' } })).toThrow(/task\.encoding\.name: /);
    expect(() => resolveTask({ stepHz: 60, episodeSeconds: 1.001 })).toThrow(/whole number of steps/);
    expect(() => resolveTask({ preset: 'fly' })).toThrow(
      `task.preset: unknown preset "fly" (known: ${PRESET_NAMES.join(', ')})`,
    );
    expect(() => resolveTask({ gravty: -9 })).toThrow(/gravty/);
    expect(() => resolveTask({ fitness: { terms: [{ term: 'headHeight', weight: 0 }] } })).toThrow(
      /at least one term needs a weight above 0/,
    );
    expect(() =>
      resolveTask({
        fitness: {
          terms: [
            { term: 'walk', weight: 1 },
            { term: 'walk', weight: 2 },
          ],
        },
      }),
    ).toThrow(/task\.fitness\.terms\[1\]\.term: term "walk" appears twice/);
  });

  it('presets pick their fitness terms', () => {
    expect(resolveTask({ preset: 'stand' }).fitness.terms.map((t) => t.term)).toEqual(['headHeight']);
    expect(resolveTask({ preset: 'walk-thesis' }).fitness.terms.map((t) => t.term)).toEqual(['thesisWalk']);
    expect(resolveTask().fitness.terms).toEqual([{ term: 'reach', weight: 1, mode: 'end', upright: true }]);
    // The reach preset's capture controller walks at 0.5 m/s and stands at the target; its own
    // settings do not follow a change of encoding.
    expect(resolveTask().encoding).toMatchObject({ name: 'capture', standRadius: 0.2, targetSpeed: 0.5 });
    expect(resolveTask().episodeSeconds).toBe(40);
    expect(resolveTask({ encoding: { name: 'torque' } }).encoding.standRadius).toBeUndefined();
    expect(resolveTask({ encoding: { name: 'torque' } }).encoding.targetSpeed).toBeUndefined();
    expect(resolveTask().encoding.standRadius).toBe(0.2);
  });
});

describe('task config: hostile or inconsistent input', () => {
  it('a preset name from Object.prototype is an unknown preset, not a crash', () => {
    expect(() => resolveTask({ preset: 'constructor' })).toThrow(/task\.preset: unknown preset "constructor"/);
    expect(() => resolveTask({ preset: 'toString' })).toThrow(/task\.preset: unknown preset "toString"/);
  });

  it('"__proto__" in a config never reaches a prototype', () => {
    const t = resolveTask(JSON.parse('{"__proto__": {"polluted": true}, "episodeSeconds": 2}'));
    expect(t.episodeSeconds).toBe(2);
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
  });

  it('reach "mean" needs samples that fall on every 0.5 s', () => {
    expect(() =>
      resolveTask({ sampleSeconds: 0.3, fitness: { terms: [{ term: 'reach', weight: 1, mode: 'mean' }] } }),
    ).toThrow(/task\.sampleSeconds: reach with mode "mean" samples every 0\.5 s/);
    expect(
      resolveTask({ sampleSeconds: 0.1, fitness: { terms: [{ term: 'reach', weight: 1, mode: 'mean' }] } })
        .sampleSeconds,
    ).toBe(0.1);
  });
});
