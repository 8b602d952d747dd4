/**
 * The task config: everything that shapes a candidate's result besides its genome (scene,
 * physics, episode, encoding, fitness). A fitness is a pure function of
 * (genome, task config, engine build, app version); nothing else may influence it.
 *
 * `resolveTask(partial)` = defaults + preset + overrides, validated. Every invariant is checked
 * there once, so the rest of the code can trust a TaskConfig.
 */
import { ENCODINGS } from './control/encodings.ts';
import { PRESET_NAMES, PRESETS } from './presets.ts';
import { defaultTask, parseTask, type TaskConfig } from './task-schema.ts';
import { deepMerge, isPlainObject } from './util/deep-merge.ts';
import { ConfigError } from './validate.ts';

export { ConfigError, finite } from './validate.ts';
// The encoding's and the solver's schemas live with the encodings (control/): re-exported for the
// rest of the code, which knows them as parts of a task.
export { EncodingSchema } from './control/encodings.ts';
export type { EncodingConfig } from './control/encodings.ts';
export { GaitSchema, SolverSchema } from './control/schema.ts';
export type { GaitConfig, SolverConfig } from './control/schema.ts';

// Each fitness term's schema lives in its entry (fitness/terms.ts): re-exported as a part of a task.
export { TermSchema } from './fitness/terms.ts';
export type { TermConfig } from './fitness/terms.ts';

// The schema, defaults and parser (task-schema.ts), the presets (presets.ts) and the merge
// (util/deep-merge.ts), re-exported: a task is read through this module.
export { defaultTask, parseTask, ScenarioSchema, scenarioGenomeIssues, TaskSchema } from './task-schema.ts';
export type { ScenarioConfig, TaskConfig } from './task-schema.ts';
export { PRESET_NAMES, PRESETS } from './presets.ts';
export type { TaskPreset } from './presets.ts';
export { deepMerge } from './util/deep-merge.ts';
export type { DeepPartial } from './util/deep-merge.ts';

/**
 * Defaults, then the named preset (`overrides.preset`, default "reach"), then the overrides;
 * validated. Throws ConfigError naming each bad field, e.g. `task.encoding.holdSteps: ...`.
 */
export function resolveTask(overrides: unknown = {}, where = 'task'): TaskConfig {
  const presetName = isPlainObject(overrides) && typeof overrides.preset === 'string' ? overrides.preset : 'reach';
  const preset = Object.hasOwn(PRESETS, presetName) ? PRESETS[presetName].task : undefined;
  if (!preset)
    throw new ConfigError([
      { path: `${where}.preset`, message: `unknown preset "${presetName}" (known: ${PRESET_NAMES.join(', ')})` },
    ]);
  const merged = deepMerge(deepMerge(defaultTask(), preset), overrides);
  // Solver settings follow the encoding unless the preset or the caller set them.
  const explicit = (key: 'solverIterations' | 'solver') =>
    [preset, overrides].some((o) => isPlainObject(o) && o[key] !== undefined);
  const enc =
    isPlainObject(merged) &&
    isPlainObject(merged.encoding) &&
    typeof merged.encoding.name === 'string' &&
    Object.hasOwn(ENCODINGS, merged.encoding.name)
      ? ENCODINGS[merged.encoding.name]
      : undefined;
  if (enc && !explicit('solverIterations')) merged.solverIterations = enc.solverIterations;
  if (enc && !explicit('solver')) {
    if (enc.solver) merged.solver = { ...enc.solver };
    else delete merged.solver;
  }
  // An encoding's own settings (a gait block, a stand radius) belong to it: the defaults' and the
  // preset's do not follow a change of encoding. The caller's stay, to be refused by name.
  if (enc && isPlainObject(merged.encoding)) {
    const given = isPlainObject(overrides) && isPlainObject(overrides.encoding) ? overrides.encoding : {};
    const e: Record<string, unknown> = merged.encoding;
    for (const k of Object.keys(e)) if (!Object.hasOwn(enc.schema.shape, k) && !Object.hasOwn(given, k)) delete e[k];
  }
  return parseTask(merged, where);
}
