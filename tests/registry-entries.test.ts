/**
 * Registry entries own their facts: an encoding's settings parse only on that encoding (a preset's
 * do not follow a change of encoding; a caller's are refused by name), each entry's schema names
 * the entry it sits under, and the terms' needs and checks come from their entries.
 */
import { describe, expect, it } from 'vitest';
import {
  ENCODINGS,
  ENCODING_NAMES,
  genomeLength,
  getEncoding,
  STEERABLE_ENCODINGS,
} from '../src/core/control/encodings.ts';
import { WALK_GAIT } from '../src/core/control/gait.ts';
import { termIssues, TERMS, TERM_NAMES, termsNeeding } from '../src/core/fitness/terms.ts';
import { resolveRunConfig, STRATEGY_NAMES } from '../src/core/search/config.ts';
import { getStrategy, STRATEGIES, strategyOwns } from '../src/core/search/registry.ts';
import { parseTask, PRESETS, resolveTask } from '../src/core/task.ts';

describe('encoding entries', () => {
  it("each entry's schema is named as its key and owns its settings: no other entry has them", () => {
    const own = (n: string) => Object.keys(ENCODINGS[n as keyof typeof ENCODINGS].schema.shape);
    for (const n of ENCODING_NAMES) {
      expect(ENCODINGS[n].name).toBe(n);
      expect(ENCODINGS[n].schema.shape.name.value).toBe(n);
    }
    expect(own('gait')).toContain('gait');
    expect(own('balance')).toEqual(expect.arrayContaining(['standRadius', 'targetSpeed']));
    for (const n of ENCODING_NAMES.filter((x) => x !== 'gait')) expect(own(n)).not.toContain('gait');
    expect(own('capture')).toEqual(expect.arrayContaining(['standRadius', 'targetSpeed']));
    // The capture family (capture-walk, capture-recover, capture-shift, capture-natural, capture-human: the same controller) owns the capture settings.
    const captureFamily = [
      'capture',
      'capture-walk',
      'capture-recover',
      'capture-shift',
      'capture-natural',
      'capture-human',
    ];
    for (const n of captureFamily) expect(own(n)).toEqual(own('capture'));
    for (const n of ENCODING_NAMES.filter((x) => x !== 'balance' && !captureFamily.includes(x)))
      expect(own(n)).not.toContain('standRadius');
  });

  it("a preset's own encoding settings stay behind when the encoding changes; the shared ones follow", () => {
    const fromGait = resolveTask({ preset: 'walk-thesis', encoding: { name: 'balance' } }).encoding;
    expect(PRESETS['walk-thesis'].task.encoding).toHaveProperty('gait');
    expect(fromGait.name).toBe('balance');
    expect(fromGait).not.toHaveProperty('gait');
    const fromBalance = resolveTask({ preset: 'course', encoding: { name: 'gait' } }).encoding;
    expect(fromBalance).not.toHaveProperty('standRadius');
    expect(fromBalance).not.toHaveProperty('targetSpeed');
    const scaled = resolveTask({ preset: 'course', encoding: { torqueScale: 2 } });
    expect(resolveTask({ preset: 'course', encoding: { name: 'motor', torqueScale: 2 } }).encoding.torqueScale).toBe(
      scaled.encoding.torqueScale,
    );
    // The preset's encoding kept: its own settings stay.
    expect(resolveTask({ preset: 'course' }).encoding).toMatchObject({ name: 'capture', standRadius: 0.3 });
  });

  it("another encoding's setting given by the caller or stored in a task is refused, naming the field", () => {
    expect(() => resolveTask({ encoding: { name: 'torque', gait: WALK_GAIT } })).toThrow(
      /^task\.encoding: Unrecognized key: "gait"/m,
    );
    expect(() => resolveTask({ encoding: { name: 'gait', standRadius: 0.3 } })).toThrow(
      /^task\.encoding: Unrecognized key: "standRadius"/m,
    );
    const walk = resolveTask({ preset: 'walk' });
    expect(() => parseTask({ ...walk, encoding: { ...walk.encoding, gait: WALK_GAIT } }, 'config.task')).toThrow(
      /^config\.task\.encoding: Unrecognized key: "gait"/m,
    );
    expect(() => resolveTask({ encoding: { name: 'jets' } })).toThrow(
      /^task\.encoding\.name: Invalid discriminator value/m,
    );
  });

  it("play mode's encodings are the entries whose controllers steer", () => {
    expect(STEERABLE_ENCODINGS).toEqual(
      ENCODING_NAMES.filter((n) => 'steerable' in ENCODINGS[n] && ENCODINGS[n].steerable === true),
    );
    expect(STEERABLE_ENCODINGS.length).toBeGreaterThan(0);
    for (const n of STEERABLE_ENCODINGS) {
      const task = resolveTask({ preset: 'walk', encoding: { name: n } });
      expect(
        typeof (getEncoding(n).controller(new Float32Array(genomeLength(task)), task) as { steer?: unknown }).steer,
      ).toBe('function');
    }
  });

  it("an entry's GA settings are the run's defaults for it, under the preset's and the caller's", () => {
    const balanceGa = ENCODINGS.balance.ga as { elitism: number; mutation: { kind: string } };
    const plain = resolveRunConfig({ task: { preset: 'stand' } }).ga;
    const balance = resolveRunConfig({ task: { preset: 'stand', encoding: { name: 'balance' } } }).ga;
    expect(plain.mutation.kind).not.toBe(balanceGa.mutation.kind);
    expect(balance.mutation.kind).toBe(balanceGa.mutation.kind);
    expect(balance.elitism).toBe(balanceGa.elitism);
    expect(
      resolveRunConfig({ task: { preset: 'stand', encoding: { name: 'balance' } }, ga: { elitism: 1 } }).ga.elitism,
    ).toBe(1);
  });
});

describe('term entries', () => {
  it("each entry's schema is named as its key", () => {
    for (const n of TERM_NAMES) expect(TERMS[n].schema.shape.term.value).toBe(n);
  });

  it('the target check names exactly the terms that say they need the target', () => {
    const at = (terms: unknown[]) =>
      resolveTask({ preset: 'stand', target: { x: 0.05, z: 0, radius: 0.5 }, fitness: { terms } });
    expect(() =>
      at([
        { term: 'headHeight', weight: 1 },
        { term: 'thesisWalk', weight: 1 },
        { term: 'course', weight: 1 },
      ]),
    ).not.toThrow();
    expect(() =>
      at([
        { term: 'headHeight', weight: 1 },
        { term: 'walk', weight: 1 },
        { term: 'robustWalk', weight: 1 },
      ]),
    ).toThrow(/^task\.target: the walk, robustWalk term needs the target at least 0\.1 m from the start$/m);
    const task = resolveTask({ preset: 'walk' });
    expect(
      termsNeeding(
        {
          fitness: {
            terms: [
              { term: 'reach', weight: 1, mode: 'end' },
              { term: 'course', weight: 1 },
            ],
          },
        },
        'target',
      ),
    ).toEqual(['reach']);
    expect(termIssues(task)).toEqual([]);
  });

  it("a term's own rule comes from its entry, with a path from the task's root", () => {
    const mean = { fitness: { terms: [{ term: 'reach', weight: 1, mode: 'mean' }] } };
    expect(() => resolveTask({ ...mean, sampleSeconds: 0.2 })).toThrow(
      /^task\.sampleSeconds: reach with mode "mean" samples every 0\.5 s/m,
    );
    expect(resolveTask({ ...mean, sampleSeconds: 0.25 }).fitness.terms[0]).toMatchObject({
      term: 'reach',
      mode: 'mean',
    });
  });

  it('what each term needs recorded comes from its entry', () => {
    const needs = (term: object, what: 'contacts' | 'gaitTrace') =>
      termsNeeding({ fitness: { terms: [term as never] } }, what).length > 0;
    expect(TERM_NAMES.filter((n) => needs({ term: n, weight: 1 }, 'contacts'))).toEqual(['thesisWalk']);
    expect(needs({ term: 'reach', weight: 1, mode: 'end' }, 'gaitTrace')).toBe(false);
    expect(needs({ term: 'reach', weight: 1, mode: 'end', upright: true }, 'gaitTrace')).toBe(true);
    expect(needs({ term: 'gaitWalk', weight: 1, distance: 5, steps: 10 }, 'gaitTrace')).toBe(true);
  });
});

describe('strategy entries', () => {
  it("the names are the entries'; each entry's own settings and their defaults are in every resolved ga block", () => {
    expect(STRATEGY_NAMES).toEqual(Object.keys(STRATEGIES));
    for (const name of STRATEGY_NAMES) {
      const ga = resolveRunConfig({ task: { preset: 'stand' }, ga: { strategy: name } }).ga;
      expect(ga.strategy).toBe(name);
      for (const e of Object.values(STRATEGIES)) expect(ga).toMatchObject(e.defaults());
    }
    expect(() => getStrategy('pso')).toThrow(/unknown strategy "pso" \(known: ga, cma-es\)/);
  });

  it('which strategy owns a setting comes from its schema', () => {
    expect(strategyOwns('ga', 'islands')).toBe(true);
    expect(strategyOwns('ga', 'elitism')).toBe(true);
    expect(strategyOwns('cma-es', 'islands')).toBe(false);
    expect(strategyOwns('cma-es', 'cmaes')).toBe(true);
    expect(strategyOwns('pso', 'islands')).toBe(false);
  });

  it("only the chosen strategy's checks apply", () => {
    const islands = { population: 8, islands: { count: 2 } };
    expect(resolveRunConfig({ task: { preset: 'stand' }, ga: { strategy: 'ga', ...islands } }).ga.islands.count).toBe(
      2,
    );
    expect(() => resolveRunConfig({ task: { preset: 'stand' }, ga: { strategy: 'cma-es', ...islands } })).toThrow(
      /^ga\.islands\.count: the island model runs the GA; cma-es keeps one population/m,
    );
    // The GA's tournament bound is the GA's: CMA-ES never selects.
    const big = { population: 4, selection: { kind: 'tournament', tournamentSize: 6 } };
    expect(() => resolveRunConfig({ task: { preset: 'stand' }, ga: { strategy: 'ga', ...big } })).toThrow(
      /^ga\.selection\.tournamentSize: must be at most population \(4\)/m,
    );
    expect(resolveRunConfig({ task: { preset: 'stand' }, ga: { strategy: 'cma-es', ...big } }).ga.strategy).toBe(
      'cma-es',
    );
  });
});
