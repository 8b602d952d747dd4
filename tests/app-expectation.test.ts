import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { DEFAULTS_MEASURED, PAGE_MEASURED, expectationFor, pageMeasuredText } from '../src/app/model/expectation.ts';
import { defaultValues, validateForm } from '../src/app/model/form-model.ts';

const defaults = validateForm(defaultValues(2)).config!;

describe('the hint under Evolve', () => {
  it('quotes, for seeds 1-3 at the defaults, every try measured in the page for that seed, its median, generation and load', () => {
    for (const seed of [1, 2, 3]) {
      const m = PAGE_MEASURED[seed];
      const text = expectationFor(defaults, seed);
      expect(text).toContain(`seed ${seed},`);
      // Each try as measured (one decimal, as bench/page.ts prints it), in the order taken.
      const tries = m.seconds.map((t) => (t === null ? 'none within 180 s' : `${t.toFixed(1)} s`)).join(', ');
      expect(text).toContain(`a walker after ${tries} (median `);
      const sorted = m.seconds.map((t) => t ?? Infinity).sort((a, b) => a - b);
      expect(text).toContain(`(median ${sorted[1].toFixed(1)} s)`);
      expect(text).toContain(`generation ${m.generation[0]}.`);
      expect(text).toContain(`at load ${Math.min(...m.load).toFixed(1)}-${Math.max(...m.load).toFixed(1)}`);
      // The headless figures are that seed's, not another's.
      expect(text).toContain(`a walker meeting every goal at generation ${DEFAULTS_MEASURED.walker[seed - 1]},`);
      // No other seed's tries.
      for (const other of [1, 2, 3].filter((s) => s !== seed))
        expect(text).not.toContain(pageMeasuredText(other).trim());
    }
  });

  it('the page and headless agree on the walker generation of each seed measured', () => {
    for (const [seed, m] of Object.entries(PAGE_MEASURED))
      for (const g of m.generation) expect(g).toBe(DEFAULTS_MEASURED.walker[Number(seed) - 1]);
  });

  it('docs/page.md gives the same tries as the hint', () => {
    const doc = readFileSync(new URL('../docs/page.md', import.meta.url), 'utf8');
    for (const m of Object.values(PAGE_MEASURED))
      expect(doc).toContain(m.seconds.map((t) => (t === null ? '>180' : t.toFixed(1))).join(', '));
  });

  it('claims nothing for a seed not measured, and nothing at all for other settings', () => {
    const text = expectationFor(defaults, 7);
    expect(text).toContain('nothing was measured for seed 7');
    expect(text).not.toContain('In this page');
    expect(pageMeasuredText(7)).toBe('');
    const small = resolveRunConfig({ task: { preset: 'walk' }, ga: { population: 16 } });
    expect(expectationFor(small, 1)).toBe('');
    expect(expectationFor(resolveRunConfig({ task: { preset: 'stand' } }), 1)).toBe('');
    expect(expectationFor(null, 1)).toBe('');
  });
});
