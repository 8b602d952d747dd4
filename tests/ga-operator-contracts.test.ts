/**
 * One contract per operator registry, run over every entry (a new selection, crossover or
 * mutation kind is checked without writing a test for it): valid output, determinism from the
 * seed alone, and the inputs left untouched. Each kind's own statistics are in ga-operators.test.ts.
 */
import { describe, expect, it } from 'vitest';
import { applyMask, CROSSOVERS } from '../src/core/search/ga/crossover.ts';
import { MUTATIONS, mutate } from '../src/core/search/ga/mutation.ts';
import { SELECTIONS, makeSelector } from '../src/core/search/ga/selection.ts';
import {
  CROSSOVER_KINDS,
  MUTATION_KINDS,
  SELECTION_KINDS,
  defaultGaConfig,
  resolveRunConfig,
} from '../src/core/search/config.ts';
import { geneSize, getEncoding, ENCODING_NAMES } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { TERM_NAMES, TERMS } from '../src/core/fitness/terms.ts';
import { resolveTask, TermSchema } from '../src/core/task.ts';

describe('registries are the config schema', () => {
  it('every encoding is a valid task encoding; every term of the schema has an implementation', () => {
    for (const name of ENCODING_NAMES) expect(resolveTask({ encoding: { name } }).encoding.name).toBe(name);
    expect(() => resolveTask({ encoding: { name: 'constructor' } })).toThrow(/task\.encoding\.name/);
    // Every registered term name is a term the task schema takes (an entry's own required fields
    // may be missing here, the name never is), and a name without an entry is refused by name.
    for (const t of TERM_NAMES) {
      const r = TermSchema.safeParse({ term: t, weight: 1 });
      expect(r.success || r.error.issues.every((i) => i.path[0] !== 'term'), t).toBe(true);
    }
    const unknown = TermSchema.safeParse({ term: 'moonwalk', weight: 1 });
    expect(unknown.success).toBe(false);
    for (const t of TERM_NAMES) expect(TERMS[t].description.length).toBeGreaterThan(10);
  });

  it('every registered kind, and only those, is a valid config value', () => {
    expect(SELECTION_KINDS).toEqual(Object.keys(SELECTIONS));
    expect(CROSSOVER_KINDS).toEqual(Object.keys(CROSSOVERS));
    expect(MUTATION_KINDS).toEqual(Object.keys(MUTATIONS));
    for (const kind of SELECTION_KINDS)
      expect(resolveRunConfig({ ga: { selection: { kind } } }).ga.selection.kind).toBe(kind);
    for (const kind of CROSSOVER_KINDS)
      expect(resolveRunConfig({ ga: { crossover: { kind } } }).ga.crossover.kind).toBe(kind);
    for (const kind of MUTATION_KINDS)
      expect(resolveRunConfig({ ga: { mutation: { kind } } }).ga.mutation.kind).toBe(kind);
    expect(() => resolveRunConfig({ ga: { crossover: { kind: 'three-point' } } })).toThrow(/ga\.crossover\.kind/);
  });
});

describe.each(SELECTION_KINDS)('selection "%s"', (kind) => {
  const fitness = Object.freeze([0.1, 0, 0.7, 0.3, 0.7, 0.05]);
  const sel = { ...defaultGaConfig().selection, kind, tournamentSize: 3 };

  it('has a description and draws indices of the population, the same from the same seed', () => {
    expect(SELECTIONS[kind].description.length).toBeGreaterThan(10);
    const draw = (seed: number) => {
      const s = makeSelector(sel, fitness),
        r = Rng.from(seed, 'contract');
      return Array.from({ length: 200 }, () => s(r));
    };
    const a = draw(1);
    for (const i of a) expect(Number.isInteger(i) && i >= 0 && i < fitness.length).toBe(true);
    expect(draw(1)).toEqual(a);
    expect(draw(2)).not.toEqual(a);
  });

  it('refuses fitness values it cannot use', () => {
    expect(() => makeSelector(sel, [0.5, NaN])).toThrow(/fitness\[1\] is NaN/);
    expect(() => makeSelector(sel, [0.5, -1])).toThrow(/negative/);
  });
});

describe.each(CROSSOVER_KINDS)('crossover "%s"', (kind) => {
  it('has a description and a mask of 0/1 per gene, the same from the same seed', () => {
    expect(CROSSOVERS[kind].description.length).toBeGreaterThan(10);
    for (const n of [1, 2, 3, 17, 100]) {
      const m = CROSSOVERS[kind].mask(n, Rng.from(n, 'contract'));
      expect(m.length).toBe(n);
      for (const x of m) expect(x === 0 || x === 1).toBe(true);
      expect(CROSSOVERS[kind].mask(n, Rng.from(n, 'contract'))).toEqual(m);
    }
  });

  it('children hold each gene of one parent, complementarily, and the parents are untouched', () => {
    const gs = 3,
      n = 40;
    const a = Float32Array.from({ length: n * gs }, (_, i) => i / 1024),
      b = Float32Array.from({ length: n * gs }, (_, i) => -i / 1024);
    const a0 = a.slice(),
      b0 = b.slice();
    const [c1, c2] = applyMask(a, b, CROSSOVERS[kind].mask(n, Rng.from(7, 'contract')), gs);
    expect(a).toEqual(a0);
    expect(b).toEqual(b0);
    for (let g = 0; g < n; g++) {
      const s = g * gs,
        e = s + gs;
      const fromA = c1.subarray(s, e).every((x, i) => x === a[s + i]);
      const fromB = c1.subarray(s, e).every((x, i) => x === b[s + i]);
      expect(fromA || fromB).toBe(true);
      expect(Array.from(c2.subarray(s, e))).toEqual(Array.from((fromA ? b : a).subarray(s, e)));
    }
  });
});

describe.each(MUTATION_KINDS)('mutation "%s"', (kind) => {
  const m = { kind, rate: 0.3, sigma: 0.2 };

  it.each(ENCODING_NAMES)(
    'has a description; with encoding %s it keeps values in [-1, 1], changes only chosen genes, and repeats from the seed',
    (name) => {
      expect(MUTATIONS[kind].description.length).toBeGreaterThan(10);
      const enc = getEncoding(name),
        gs = geneSize(enc),
        genes = 30;
      const base = Float32Array.from({ length: genes * gs }, (_, i) => ((i * 37) % 200) / 100 - 1);
      const run = (seed: number) => {
        const g = base.slice();
        const count = mutate(g, m, enc, gs, Rng.from(seed, 'contract'));
        return { g, count };
      };
      const first = run(3);
      expect(first.count).toBeGreaterThan(0);
      for (const x of first.g) expect(x >= -1 && x <= 1).toBe(true);
      let changed = 0;
      for (let g = 0; g < genes; g++)
        if (first.g.subarray(g * gs, (g + 1) * gs).some((x, i) => x !== base[g * gs + i])) changed++;
      expect(changed).toBeLessThanOrEqual(first.count);
      expect(run(3)).toEqual(first);
      expect(mutate(base.slice(), { ...m, rate: 0 }, enc, gs, Rng.from(3, 'contract'))).toBe(0);
    },
  );
});
