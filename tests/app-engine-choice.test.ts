// The page's "Physics engine" setting (src/app/model/engine-choice.ts, the form model's engine
// field) and its way to the workers: the evolve controller starts a run on the chosen build, run
// in Node against a real worker_threads pool with the real Rapier builds.
import { afterAll, describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { runEvolution } from '../src/core/search/driver.ts';
import { newRunFile, type RunFile } from '../src/core/runfile/runfile.ts';
import { EvolveController } from '../src/app/model/evolve-controller.ts';
import { engineHelp, engineOptions, parseEngineChoice } from '../src/app/model/engine-choice.ts';
import { defaultValues, FIELD_BY_ID, presetValues, validateForm } from '../src/app/model/form-model.ts';
import { DEFAULT_ENGINE_PACKAGE, ENGINE_BUILDS, enginePackage, loadEngine } from '../src/sim/engines.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import { driverEvaluate } from '../src/workers/evaluator.ts';

const OTHER = ENGINE_BUILDS.find((b) => b.package !== DEFAULT_ENGINE_PACKAGE)!.package;

describe('the engine setting', () => {
  it('offers every registered build, the default first and so labelled, every other one opt-in', () => {
    const opts = engineOptions();
    expect(opts.map((o) => o.value)).toEqual(ENGINE_BUILDS.map((b) => b.package));
    expect(opts[0].value).toBe(DEFAULT_ENGINE_PACKAGE);
    expect(opts[0].label).toBe(`rapier · default · ${DEFAULT_ENGINE_PACKAGE}`);
    expect(opts.find((o) => o.value === OTHER)!.label).toBe(`rapier · opt-in · ${OTHER}`);
    expect(opts.filter((o) => o.label.includes(' default '))).toHaveLength(1);
    ENGINE_BUILDS.forEach((b, i) => expect(opts[i].title).toBe(`${b.description}.`));
    // A build added to the registry reaches the options without naming it here.
    const more = engineOptions([
      ...ENGINE_BUILDS,
      { package: 'other-engine', family: 'other', description: 'a third family' },
    ]);
    expect(more.at(-1)).toEqual({
      value: 'other-engine',
      label: 'other · opt-in · other-engine',
      title: 'a third family.',
    });
    // The default is the registry's, not the first entry's by position.
    expect(engineOptions(ENGINE_BUILDS, OTHER).find((o) => o.value === OTHER)!.label).toBe(
      `rapier · default · ${OTHER}`,
    );
  });

  it('is the form model\'s "Physics engine" select in the run group, with each build in its help', () => {
    const f = FIELD_BY_ID.engine;
    expect(f).toMatchObject({ label: 'Physics engine', kind: 'select', group: 'run' });
    expect(f.options!.map((o) => o.value)).toEqual(ENGINE_BUILDS.map((b) => b.package));
    expect(f.help).toBe(engineHelp());
    for (const b of ENGINE_BUILDS)
      expect(f.help).toContain(
        `${b.package}${b.package === DEFAULT_ENGINE_PACKAGE ? ' (default)' : ''}: ${b.description}`,
      );
  });

  it('reads a form value: empty is the default build, a known package itself, anything else a one-line error naming the builds', () => {
    expect(parseEngineChoice(undefined)).toEqual({ engine: DEFAULT_ENGINE_PACKAGE, error: null });
    expect(parseEngineChoice('  ')).toEqual({ engine: DEFAULT_ENGINE_PACKAGE, error: null });
    expect(parseEngineChoice(OTHER)).toEqual({ engine: OTHER, error: null });
    const bad = parseEngineChoice('jolt');
    expect(bad.error).toBe(`unknown engine build "jolt" (known: ${ENGINE_BUILDS.map((b) => b.package).join(', ')})`);
    expect(bad.error).not.toContain('\n');
  });

  it('defaults to the default build; choosing another changes the engine, not the run config', () => {
    const base = validateForm(defaultValues(2));
    expect(base.ok).toBe(true);
    expect(base.engine).toBe(DEFAULT_ENGINE_PACKAGE);
    const other = validateForm({ ...defaultValues(2), engine: OTHER });
    expect(other.ok).toBe(true);
    expect(other.engine).toBe(OTHER);
    expect(other.config).toEqual(base.config);
    const bad = validateForm({ ...defaultValues(2), engine: 'bullet' });
    expect(bad.ok).toBe(false);
    expect(bad.config).toBeNull();
    expect(Object.keys(bad.errors)).toEqual(['engine']);
    expect(bad.errors.engine).toMatch(/^unknown engine build "bullet"/);
  });

  it('is left alone by a preset (its values carry no engine) and shows a stored run by its package', () => {
    expect(presetValues('walk').engine).toBeUndefined();
    // The form shows a stored run's build by its package (enginePackage of its id).
    expect(enginePackage(`${OTHER}@0.21.0`)).toBe(OTHER);
  });
});

describe('a run started on a chosen build', () => {
  const pool = createNodePool(1);
  afterAll(() => pool.close());
  const config = resolveRunConfig({
    task: { preset: 'walk', episodeSeconds: 1 },
    ga: { population: 4, generations: 2, elitism: 1 },
  });
  const SEED = 5;

  async function startRun(engine?: string): Promise<RunFile> {
    let finish!: (run: RunFile) => void, fail!: (e: Error) => void;
    const done = new Promise<RunFile>((res, rej) => {
      finish = res;
      fail = rej;
    });
    const controller = new EvolveController({
      pool: async () => pool,
      sinks: null,
      events: {
        state() {},
        generationStart() {},
        progress() {},
        evaluated() {},
        generationDone() {},
        finished(run, how, message) {
          if (how === 'complete') finish(run!);
          else fail(new Error(`${how}: ${message}`));
        },
      },
    });
    controller.setSpeed('max');
    await controller.start(config, SEED, 1, engine);
    return done;
  }

  it('records the id the workers report and evolves on that build, bit for bit as the driver does', async () => {
    const otherId = (await loadEngine(OTHER)).id;
    const defaultId = (await loadEngine(DEFAULT_ENGINE_PACKAGE)).id;

    const other = await startRun(OTHER);
    expect(other.engine).toBe(otherId);
    const reference = newRunFile(config, SEED, { engine: otherId, createdAt: 'x' });
    await runEvolution({ run: reference, evaluate: driverEvaluate(pool, undefined, OTHER) });
    expect(other.generations.map((g) => g.fitness)).toEqual(reference.generations.map((g) => g.fitness));
    expect(other.generations.map((g) => g.stateHash)).toEqual(reference.generations.map((g) => g.stateHash));

    // The same settings without a choice: the default build, and other physics.
    const rapier = await startRun();
    expect(rapier.engine).toBe(defaultId);
    expect(rapier.generations[0].genomeHash).toBe(other.generations[0].genomeHash);
    expect(rapier.generations[0].stateHash).not.toEqual(other.generations[0].stateHash);
  }, 120_000);
});
