/**
 * One catalogue of settings (core/fields.ts) feeds the CLI's flags and --help and the page's form;
 * one seed schema serves all three entry points and the run file; validation problems travel as
 * structured issues, never as text to parse.
 */
import { describe, expect, it } from 'vitest';
import { FLAGS, helpText, parseCommand, UsageError } from '../src/cli/args.ts';
import { FIELD_BY_ID, validateForm, defaultValues } from '../src/app/model/form-model.ts';
import { SETTING_FIELDS, SETTING_BY_ID } from '../src/core/fields.ts';
import { CROSSOVERS } from '../src/core/search/ga/crossover.ts';
import { CROSSOVER_KINDS, MUTATION_KINDS, SELECTION_KINDS, resolveRunConfig } from '../src/core/search/config.ts';
import { ENCODING_NAMES } from '../src/core/control/encodings.ts';
import { ConfigError } from '../src/core/validate.ts';
import { defaultTask, PRESET_NAMES } from '../src/core/task.ts';
import { MAX_SEED, parseSeed, SeedSchema } from '../src/core/seed.ts';
import { RunFileSchema } from '../src/core/runfile/schema.ts';

describe('the settings catalogue', () => {
  it('every setting is a CLI flag with the same help, and the flag sets the same config path', () => {
    for (const f of SETTING_FIELDS) {
      const flag = FLAGS.find((x) => x.name === f.flag);
      expect(flag, f.flag).toBeDefined();
      expect(flag!.help.startsWith(f.help)).toBe(true);
      if (f.path[0] !== 'seed') expect(flag!.path).toEqual(f.path);
    }
  });

  it("the page's fields for those settings share label, help, path and choices", () => {
    for (const id of [
      'episodeSeconds',
      'population',
      'generations',
      'elitism',
      'selection',
      'tournamentSize',
      'crossover',
      'crossoverRate',
      'mutation',
      'mutationRate',
      'sigma',
      'seed',
    ]) {
      const s = SETTING_BY_ID[id],
        page = FIELD_BY_ID[id];
      expect(page.label).toBe(s.label);
      expect(page.help.startsWith(s.help)).toBe(true);
      expect(page.path).toBe(s.path.join('.'));
      expect(page.min).toBe(s.min);
      if (s.choices) expect(page.options!.map((o) => o.value)).toEqual(s.choices.map((c) => c.value));
    }
    expect(FIELD_BY_ID.encoding.options!.map((o) => o.value).slice(1)).toEqual([...ENCODING_NAMES]);
  });

  it('choices come from the registries, ranges from the schemas', () => {
    expect(SETTING_BY_ID.preset.choices!.map((c) => c.value)).toEqual(PRESET_NAMES);
    expect(SETTING_BY_ID.encoding.choices!.map((c) => c.value)).toEqual([...ENCODING_NAMES]);
    expect(SETTING_BY_ID.selection.choices!.map((c) => c.value)).toEqual([...SELECTION_KINDS]);
    expect(SETTING_BY_ID.crossover.choices!.map((c) => c.value)).toEqual([...CROSSOVER_KINDS]);
    expect(SETTING_BY_ID.mutation.choices!.map((c) => c.value)).toEqual([...MUTATION_KINDS]);
    expect([SETTING_BY_ID.population.min, SETTING_BY_ID.population.max]).toEqual([2, 100_000]);
    expect([SETTING_BY_ID.seed.min, SETTING_BY_ID.seed.max]).toEqual([0, MAX_SEED]);
  });

  it("help says what the code does: variable crossover draws 1..n-1 cuts; the physics rate is the default task's", () => {
    expect(CROSSOVERS.variable.description).toMatch(/1 to genes-1/);
    expect(FIELD_BY_ID.crossover.help).toContain(`variable: ${CROSSOVERS.variable.description}`);
    expect(helpText()).toContain(`variable: ${CROSSOVERS.variable.description}`);
    expect(FIELD_BY_ID.crossover.help).not.toMatch(/cut per gene/);
    expect(FIELD_BY_ID.episodeSeconds.help).toContain(`${defaultTask().stepHz} physics steps per second`);
  });
});

describe('one seed schema', () => {
  it('the CLI flag, the page field, parseSeed and run files agree on the bounds and the message', () => {
    for (const ok of [0, 1, MAX_SEED]) {
      expect(parseSeed(ok)).toBe(ok);
      expect(validateForm({ ...defaultValues(2), seed: String(ok) }).errors.seed).toBeUndefined();
      expect(parseCommand(['--seed', String(ok)])).toMatchObject({ seed: ok });
      expect(RunFileSchema.shape.seed.safeParse(ok).success).toBe(true);
    }
    for (const bad of [-1, 1.5, MAX_SEED + 1]) {
      expect(() => parseSeed(bad)).toThrow('seed: must be a whole number from 0 to 4294967295');
      // (the page's own number parsing answers first for a fraction)
      expect(validateForm({ ...defaultValues(2), seed: String(bad) }).errors.seed).toBe(
        Number.isInteger(bad) ? 'must be a whole number from 0 to 4294967295' : 'must be a whole number, got 1.5',
      );
      expect(() => parseCommand(['--seed', String(bad)])).toThrow(UsageError);
      expect(RunFileSchema.shape.seed).toBe(SeedSchema);
      expect(SeedSchema.safeParse(bad).success).toBe(false);
    }
  });
});

describe('ConfigError carries structured issues', () => {
  it('one { path, message } per problem, in both halves of a run config', () => {
    const e = (() => {
      try {
        resolveRunConfig({ task: { episodeSeconds: -1 }, ga: { mutation: { rate: 2 } } });
      } catch (x) {
        return x;
      }
    })();
    expect(e).toBeInstanceOf(ConfigError);
    const issues = (e as ConfigError).issues;
    expect(issues.map((i) => i.path)).toEqual(['task.episodeSeconds', 'ga.mutation.rate']);
    expect((e as ConfigError).message).toBe(issues.map((i) => `${i.path}: ${i.message}`).join('\n'));
  });
});
