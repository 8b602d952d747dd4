import { describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/search/config.ts';
import {
  CUSTOM,
  FIELDS,
  FIELD_BY_ID,
  configToValues,
  defaultValues,
  defaultWorkers,
  presetOption,
  routeIssues,
  validateForm,
  type FormValues,
} from '../src/app/model/form-model.ts';
import { ENCODINGS } from '../src/core/control/encodings.ts';
import { TERM_DESCRIPTIONS } from '../src/core/fitness/terms.ts';
import { PRESET_NAMES } from '../src/core/task.ts';
import { humanIssue } from '../src/app/model/issue-text.ts';

describe('controls form model', () => {
  it('defaults are valid and are the walk preset as the CLI runs it', () => {
    const r = validateForm(defaultValues(4));
    expect(r.errors).toEqual({});
    expect(r.ok).toBe(true);
    expect(r.config!.task.preset).toBe('walk');
    expect(r.config!.task.encoding.name).toBe('balance');
    // What `npm run headless -- --task walk --seed 1` runs: the same config, so the page evolves what the CLI does.
    expect(r.config).toEqual(resolveRunConfig({ task: { preset: 'walk' } }));
    expect(r.workers).toBe(4);
    expect(r.seed).toBe(1);
  });

  it('workers default to every hardware thread, at least 1', () => {
    expect(defaultWorkers(1)).toBe(1);
    expect(defaultWorkers(2)).toBe(2);
    expect(defaultWorkers(8)).toBe(8);
    expect(defaultWorkers(undefined)).toBe(2);
  });

  it('each bad value is reported on its own field, by the same validation as the CLI', () => {
    const v = {
      ...defaultValues(2),
      population: '1',
      elitism: '0',
      tournamentSize: '1',
      crossoverRate: '1.5',
      episodeSeconds: '',
      seed: '-3',
      workers: 'x',
    };
    const r = validateForm(v);
    expect(r.ok).toBe(false);
    expect(r.config).toBeNull();
    expect(r.errors.population).toMatch(/2/);
    expect(r.errors.crossoverRate).toMatch(/1/);
    expect(r.errors.episodeSeconds).toBe('required');
    expect(r.errors.seed).toBe('must be a whole number from 0 to 4294967295');
    expect(r.errors.workers).toMatch(/not a number/);
    expect(Object.keys(r.errors).sort()).toEqual(['crossoverRate', 'episodeSeconds', 'population', 'seed', 'workers']);
  });

  it('cross-field rules land on the field they name', () => {
    expect(validateForm({ ...defaultValues(2), population: '4', elitism: '4' }).errors.elitism).toMatch(
      /less than population/,
    );
    expect(validateForm({ ...defaultValues(2), population: '4', tournamentSize: '9' }).errors.tournamentSize).toMatch(
      /at most population/,
    );
    expect(validateForm({ ...defaultValues(2), episodeSeconds: '1.01' }).errors.episodeSeconds).toMatch(
      /whole number of steps/,
    );
    expect(validateForm({ ...defaultValues(2), population: '2.5' }).errors.population).toMatch(/whole number/);
  });

  it('a custom mix of terms needs no rebuild: weights become the task fitness, zero weights drop out', () => {
    const r = validateForm({
      ...defaultValues(2),
      preset: CUSTOM,
      w_reach: '2',
      w_headHeight: '1',
      w_thesisWalk: '0',
      w_gaitWalk: '0',
      reachMode: 'mean',
    });
    expect(r.ok).toBe(true);
    expect(r.config!.task.preset).toBe(CUSTOM);
    expect(r.config!.task.fitness.terms).toEqual([
      { term: 'reach', weight: 2, mode: 'mean' },
      { term: 'headHeight', weight: 1 },
    ]);
    const none = validateForm({
      ...defaultValues(2),
      preset: CUSTOM,
      w_reach: '0',
      w_headHeight: '0',
      w_thesisWalk: '0',
      w_gaitWalk: '0',
    });
    expect(none.ok).toBe(false);
    expect(none.errors.w_reach).toMatch(/weight above 0/);
  });

  it('hidden fields are not validated (tournament size only for tournament selection)', () => {
    const r = validateForm({
      ...defaultValues(2),
      selection: 'rank',
      tournamentSize: 'junk',
      mutation: 'whole-gene',
      sigma: '',
    });
    expect(r.ok).toBe(true);
  });

  it('a stored run config shows in the form as it was (presets recognised, custom mixes kept)', () => {
    const c = resolveRunConfig({
      task: { preset: 'stand', episodeSeconds: 2 },
      ga: { population: 6, elitism: 1, mutation: { kind: 'gaussian', sigma: 0.3 } },
    });
    const v = configToValues(c, 42);
    expect(v.preset).toBe('stand');
    const back = validateForm({ ...v, workers: '1' });
    expect(back.config).toEqual(c);
    expect(back.seed).toBe(42);
    const custom = validateForm({ ...defaultValues(2), preset: CUSTOM, w_reach: '1', w_thesisWalk: '3' }).config!;
    const v2 = configToValues(custom, 1);
    expect(v2.preset).toBe(CUSTOM);
    expect(validateForm({ ...v2, workers: '1' }).config).toEqual(custom);
  });

  it('the strategy picker: CMA-ES hides the GA-only settings, validates its sigma, and a CMA-ES config round-trips', () => {
    expect(FIELD_BY_ID.strategy.options!.map((o) => o.value)).toEqual(['ga', 'cma-es']);
    expect(defaultValues(2).strategy).toBe('ga');
    const v = { ...defaultValues(2), strategy: 'cma-es', cmaSigma: '0.4', elitism: 'junk', mutationRate: '' };
    for (const id of [
      'elitism',
      'selection',
      'tournamentSize',
      'crossover',
      'crossoverRate',
      'mutation',
      'mutationRate',
      'sigma',
    ])
      expect(FIELD_BY_ID[id].when!(v)).toBe(false);
    expect(FIELD_BY_ID.cmaSigma.when!(v)).toBe(true);
    expect(FIELD_BY_ID.cmaSigma.when!(defaultValues(2))).toBe(false);
    const r = validateForm(v);
    expect(r.errors).toEqual({});
    expect(r.config!.ga.strategy).toBe('cma-es');
    expect(r.config!.ga.cmaes.sigma).toBe(0.4);
    expect(validateForm(configToValues(r.config!, 1)).config).toEqual(r.config);
    expect(validateForm({ ...v, cmaSigma: '0' }).errors.cmaSigma).toBe('must be more than 0');
  });

  it('routes every error line by the longest matching field path; unknown paths go to the general slot', () => {
    expect(
      routeIssues([
        { path: 'ga.selection.tournamentSize', message: 'too big' },
        { path: 'ga.selection.kind', message: 'bad' },
        { path: 'whatever', message: 'x' },
      ]),
    ).toEqual([
      ['tournamentSize', 'too big'],
      ['selection', 'bad'],
      ['', 'whatever: x'],
    ]);
    expect(routeIssues([{ path: 'task.fitness.terms[1].weight', message: 'must be >= 0' }])).toEqual([
      ['w_reach', 'must be >= 0'],
    ]);
  });

  it('every field has hover help and a unique id', () => {
    expect(new Set(FIELDS.map((f) => f.id)).size).toBe(FIELDS.length);
    for (const f of FIELDS) expect(f.help.length).toBeGreaterThan(10);
  });

  it('every preset explains itself from its own config: terms and encoding as the core describes them', () => {
    const options = FIELD_BY_ID.preset.options!;
    for (const p of PRESET_NAMES) {
      const task = resolveRunConfig({ task: { preset: p } }).task;
      const o = presetOption(p);
      expect(options).toContainEqual(o);
      expect(o.label).toMatch(new RegExp(`^${p} — .{10,}`));
      for (const t of task.fitness.terms) expect(o.title).toContain(TERM_DESCRIPTIONS[t.term]);
      expect(o.title).toContain(ENCODINGS[task.encoding.name].description);
      expect(FIELD_BY_ID.preset.help).toContain(`${p} = `);
    }
    expect(presetOption('stand-balance').label).toContain('closed-loop gait encoding: ankle reflexes');
    // The walk preset's label says what it uses and how it is judged, with its own numbers.
    expect(presetOption('walk').label).toContain('balance controller walks toward a target 10 m ahead');
    expect(presetOption('walk').label).not.toMatch(/gait/);
  });

  it('islands: the counts go into the config and come back from it; a population that does not share out is refused on the field', () => {
    const r = validateForm({ ...defaultValues(2), population: '24', islands: '3', migrateEvery: '4', migrants: '2' });
    expect(r.ok).toBe(true);
    expect(r.config!.ga.islands).toEqual({ count: 3, migrateEvery: 4, migrants: 2 });
    expect(configToValues(r.config!, 1)).toMatchObject({ islands: '3', migrateEvery: '4', migrants: '2' });
    expect(FIELD_BY_ID.migrants.when!({ ...defaultValues(2), islands: '1' })).toBe(false);
    expect(validateForm({ ...defaultValues(2), population: '12', islands: '5' }).errors.islands).toMatch(
      /5 islands cannot share a population of 12/,
    );
  });

  it("each number a catalogue setting's field shows goes to that setting's own config path", () => {
    for (const strategy of ['ga', 'cma-es']) {
      const base = { ...defaultValues(2), strategy, population: '24', islands: '2' };
      for (const f of FIELDS) {
        if (!f.configPath || f.kind === 'select' || (f.when && !f.when(base))) continue;
        const at = (c: unknown) => f.configPath!.reduce((o, k) => (o as Record<string, unknown>)[k], c);
        const before = Number(at(validateForm(base).config!));
        // A value other than the one it has, within its range (+2 keeps a population shared by 2 islands).
        const changed = f.kind === 'int' ? before + 2 : before * 0.5;
        const r = validateForm({ ...base, [f.id]: String(changed) });
        expect(r.errors, f.id).toEqual({});
        expect(at(r.config!), f.id).toBe(changed);
      }
    }
  });
});

describe('the form says what is wrong in plain words, at the field that is wrong', () => {
  const allZero = () => {
    const v: FormValues = { ...defaultValues(2), preset: CUSTOM };
    for (const f of FIELDS) if (f.term?.key === 'weight') v[f.id] = '0';
    return v;
  };

  it('a range as a rule, not the validator text', () => {
    const v = defaultValues(2);
    expect(validateForm({ ...v, population: '1' }).errors.population).toBe('must be at least 2');
    expect(validateForm({ ...v, crossoverRate: '2' }).errors.crossoverRate).toBe('must be at most 1');
    expect(validateForm({ ...v, generations: '0' }).errors.generations).toBe('must be at least 1');
    expect(validateForm({ ...v, episodeSeconds: '0' }).errors.episodeSeconds).toBe('must be at least 0.25');
    // No field's message anywhere keeps the validator's own wording.
    const bads: FormValues[] = [
      { population: '1' },
      { mutationRate: '-1' },
      { selection: 'tournament', tournamentSize: '0' },
    ];
    for (const bad of bads) {
      const r = validateForm({ ...v, ...bad });
      expect(Object.values(r.errors).join(' | ')).not.toMatch(/Too small|Too big|Invalid input|expected/);
      expect(r.ok).toBe(false);
    }
    expect(humanIssue('Too small: expected number to be >0')).toBe('must be more than 0');
    expect(humanIssue('Too big: expected number to be <1')).toBe('must be less than 1');
    expect(humanIssue('Too small: expected array to have >=1 items')).toBe('needs at least 1 items');
    expect(humanIssue('Invalid input: expected int, received number')).toBe('must be a whole number');
    expect(humanIssue('Invalid option: expected one of "a"|"b"')).toBe('must be one of a, b');
    expect(humanIssue('must be less than population (16)')).toBe('must be less than population (16)');
  });

  it('a negative weight is refused at its own field, never read as 0', () => {
    const withReach = { ...allZero(), w_reach: '1', w_walk: '-1' };
    const r = validateForm(withReach);
    expect(r.ok).toBe(false);
    expect(r.errors).toEqual({ w_walk: 'must be 0 or more (0 leaves the term out)' });
    const only = validateForm({ ...allZero(), w_walk: '-0.5' });
    expect(only.errors.w_walk).toBe('must be 0 or more (0 leaves the term out)');
    expect(only.errors.w_reach).toBeUndefined();
    expect(validateForm({ ...withReach, w_walk: '0' }).ok).toBe(true);
  });

  it('no weight above 0: said under the weight just set to 0 (the first one when none was edited)', () => {
    const v = allZero();
    expect(validateForm(v, 'w_walk').errors).toEqual({ w_walk: 'at least one term needs a weight above 0' });
    expect(validateForm(v, 'w_effort').errors).toEqual({ w_effort: 'at least one term needs a weight above 0' });
    expect(validateForm(v).errors).toEqual({ w_reach: 'at least one term needs a weight above 0' });
    expect(validateForm(v, 'population').errors).toEqual({ w_reach: 'at least one term needs a weight above 0' });
  });
});
