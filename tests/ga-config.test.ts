import { describe, expect, it } from 'vitest';
import { defaultGaConfig, gaDefaultsFor, parseRunConfig, resolveRunConfig } from '../src/core/search/config.ts';
import { ConfigError, resolveTask } from '../src/core/task.ts';
import { PRESETS, type TaskPreset } from '../src/core/presets.ts';

function errorOf(f: () => unknown): Error {
  try {
    f();
  } catch (e) {
    return e as Error;
  }
  throw new Error('expected an error');
}

/**
 * No shipped preset splits its population into islands now (reach did, on the balance encoding):
 * a preset entry that does, for the tests of how a preset's island count is fitted, removed after.
 */
const ISLANDS = 'islands-test';
function withIslandsPreset(f: () => void): void {
  const presets = PRESETS as Record<string, TaskPreset>;
  presets[ISLANDS] = {
    description: () => 'a preset with islands',
    task: { preset: ISLANDS, encoding: { name: 'capture' } },
    ga: { population: 64, islands: { count: 4 } },
  };
  try {
    f();
  } finally {
    delete presets[ISLANDS];
  }
}

describe('GA config', () => {
  it('defaults resolve to a valid run config with the reach task', () => {
    const c = resolveRunConfig();
    expect(c.task).toEqual(resolveTask({ preset: 'reach' }));
    // The capture encoding brings its GA settings (4 elites, gaussian mutation), the reach preset
    // its own (its initial population around the controller's nominal genome).
    expect(c.ga).toEqual(gaDefaultsFor(c.task));
    expect(parseRunConfig(c)).toEqual(c);
  });

  it("an encoding's GA settings follow the encoding into any preset; a preset's stay with the preset", () => {
    const plain = defaultGaConfig();
    const reach = resolveRunConfig({ task: { preset: 'reach' } }).ga;
    const standOnCapture = resolveRunConfig({ task: { preset: 'stand', encoding: { name: 'capture' } } }).ga;
    const standOnTorque = resolveRunConfig({ task: { preset: 'stand', encoding: { name: 'torque' } } }).ga;
    expect(resolveTask({ preset: 'reach' }).encoding.name).toBe('capture');
    // The capture encoding's mutation and elites, wherever it runs; the GA's own on another encoding.
    expect(standOnCapture.mutation).toEqual(reach.mutation);
    expect(standOnCapture.elitism).toBe(reach.elitism);
    expect(standOnCapture.mutation).not.toEqual(plain.mutation);
    expect(standOnTorque.mutation).toEqual(plain.mutation);
    // reach's initial population is its own: around the nominal capture genome (25 zeros), which
    // stand on the same encoding does not get, nor reach on another encoding (not its genome).
    expect(reach.init).toEqual({ genome: 'A'.repeat(134) + '==', spread: 0.25 });
    expect(standOnCapture.init).toBeUndefined();
    expect(resolveRunConfig({ task: { preset: 'reach', encoding: { name: 'balance' } } }).ga.init).toBeUndefined();
    expect([reach.population, reach.generations]).toEqual([16, 15]);
  });

  it('takes a task preset and GA overrides', () => {
    const c = resolveRunConfig({ task: { preset: 'stand' }, ga: { population: 10 } });
    expect(c.task.preset).toBe('stand');
    expect(c.task.fitness.terms[0].term).toBe('headHeight');
    expect(c.ga.population).toBe(10);
    expect(c.ga.generations).toBe(defaultGaConfig().generations);
  });

  it('deep-merges nested GA fields and accepts null stop criteria', () => {
    const c = resolveRunConfig({
      task: { encoding: { name: 'torque' } },
      ga: { mutation: { rate: 0.1 }, stop: { targetFitness: 0.9 } },
    });
    expect(c.ga.mutation).toEqual({ ...defaultGaConfig().mutation, rate: 0.1 });
    expect(c.ga.stop).toEqual({ targetFitness: 0.9, stagnation: null });
  });

  it('names the field path in errors', () => {
    const e = errorOf(() => resolveRunConfig({ ga: { population: 1 } }));
    expect(e).toBeInstanceOf(ConfigError);
    expect(e.message).toContain('ga.population: Too small: expected number to be >=2');
  });

  it('reports task and GA problems together', () => {
    const e = errorOf(() =>
      resolveRunConfig({ task: { episodeSeconds: -1 }, ga: { crossover: { kind: 'nine-point' } } }),
    );
    expect(e.message).toMatch(/^task\.episodeSeconds: /m);
    expect(e.message).toMatch(/^ga\.crossover\.kind: Invalid option/m);
  });

  it('checks cross-field rules', () => {
    expect(errorOf(() => resolveRunConfig({ ga: { population: 4, elitism: 4 } })).message).toContain(
      'ga.elitism: must be less than population (4)',
    );
    expect(
      errorOf(() => resolveRunConfig({ ga: { population: 4, selection: { tournamentSize: 5 } } })).message,
    ).toContain('ga.selection.tournamentSize: must be at most population (4)');
  });

  it('elitism is a GA rule: CMA-ES, which has no elites, accepts any', () => {
    expect(
      resolveRunConfig({ task: { preset: 'walk' }, ga: { strategy: 'cma-es', population: 4, elitism: 4 } }).ga.elitism,
    ).toBe(4);
    expect(
      errorOf(() => resolveRunConfig({ task: { preset: 'walk' }, ga: { population: 4, elitism: 4 } })).message,
    ).toContain('ga.elitism: must be less than population (4)');
  });

  it("a preset's island count applies to the GA only, and only with at least 8 candidates per island", () =>
    withIslandsPreset(() => {
      const preset = gaDefaultsFor(resolveTask({ preset: ISLANDS })).islands.count;
      expect(preset).toBeGreaterThan(2);
      const islandsAt = (population: number) =>
        resolveRunConfig({ task: { preset: ISLANDS }, ga: { population } }).ga.islands.count;
      // Enough candidates: the preset's count.
      expect(islandsAt(8 * preset)).toBe(preset);
      // Fewer: the most islands, up to the preset's, that split the population evenly into islands of 8 or more.
      for (const population of [4, 8, 12, 16, 24, 8 * preset - 8, 8 * preset + 8, 100]) {
        const k = islandsAt(population);
        const fits = (n: number) => population % n === 0 && population / n >= 8;
        expect(k === 1 || fits(k)).toBe(true);
        for (let more = k + 1; more <= preset; more++) expect(fits(more)).toBe(false);
      }
      expect(islandsAt(8 * (preset - 1))).toBe(preset - 1);
      expect(islandsAt(4)).toBe(1);
      expect(resolveRunConfig({ task: { preset: ISLANDS }, ga: { strategy: 'cma-es' } }).ga.islands.count).toBe(1);
      // Said by the caller, it stays (and is checked).
      expect(
        resolveRunConfig({ task: { preset: ISLANDS }, ga: { population: 32, islands: { count: 8 } } }).ga.islands.count,
      ).toBe(8);
      expect(
        errorOf(() =>
          resolveRunConfig({ task: { preset: ISLANDS }, ga: { strategy: 'cma-es', islands: { count: 4 } } }),
        ).message,
      ).toContain('ga.islands.count');
    }));

  it("default elitism is the encoding's or preset's, at most a quarter of the population (of one island)", () => {
    const walk = gaDefaultsFor(resolveTask({ preset: 'walk' }));
    const own = walk.elitism;
    expect(own).toBeGreaterThan(1);
    expect(resolveRunConfig({ task: { preset: 'walk' } }).ga.elitism).toBe(
      Math.min(own, Math.floor(walk.population / 4)),
    );
    for (const population of [3, 4, 4 * own - 1, 4 * own, 64]) {
      expect(resolveRunConfig({ task: { preset: 'walk' }, ga: { population } }).ga.elitism).toBe(
        Math.min(own, Math.floor(population / 4)),
      );
    }
    // Of one island: 4 islands of 8 leave room for 2.
    expect(
      resolveRunConfig({ task: { preset: 'walk' }, ga: { population: 32, islands: { count: 4 } } }).ga.elitism,
    ).toBe(Math.min(own, 2));
    expect(resolveRunConfig({ task: { encoding: { name: 'torque' } }, ga: { population: 4 } }).ga.elitism).toBe(1);
    expect(resolveRunConfig({ task: { encoding: { name: 'torque' } } }).ga.elitism).toBe(defaultGaConfig().elitism);
    // Said by the caller, it is not capped (and is checked against the population).
    expect(resolveRunConfig({ task: { preset: 'walk' }, ga: { population: 8, elitism: 3 } }).ga.elitism).toBe(3);
  });

  it('refuses unknown keys, wrong types and out-of-range rates', () => {
    expect(errorOf(() => resolveRunConfig({ gaa: {} })).message).toBe(
      'gaa: unknown section (a run config has "task" and "ga")',
    );
    expect(errorOf(() => resolveRunConfig([1])).message).toContain('run config: expected an object');
    expect(errorOf(() => resolveRunConfig({ ga: { popul: 3 } })).message).toContain('ga: Unrecognized key: "popul"');
    expect(errorOf(() => resolveRunConfig({ ga: { generations: 2.5 } })).message).toContain('ga.generations:');
    expect(errorOf(() => resolveRunConfig({ ga: { mutation: { rate: 1.5 } } })).message).toContain(
      'ga.mutation.rate: Too big',
    );
    expect(errorOf(() => resolveRunConfig({ ga: 5 })).message).toContain('ga: Invalid input: expected object');
    expect(errorOf(() => resolveRunConfig({ task: { preset: 'fly' } })).message).toContain(
      'task.preset: unknown preset "fly"',
    );
  });

  it('parseRunConfig validates a complete config and prefixes paths', () => {
    const c = resolveRunConfig();
    const bad = { ...c, ga: { ...c.ga, elitism: -1 } };
    expect(errorOf(() => parseRunConfig(bad, 'config')).message).toContain('config.ga.elitism: Too small');
    const { ga: _ga, ...noGa } = c;
    expect(errorOf(() => parseRunConfig(noGa)).message).toContain('ga: Invalid input');
  });
});
