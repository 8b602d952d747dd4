/**
 * Run files: creating, writing and reading them. This module is the format's front door and
 * re-exports the rest (types, codec, validation, rebuild), so callers need one import.
 */
import { parseRunConfig, type RunConfig } from '../search/config.ts';
import { APP_NAME, APP_VERSION } from '../version.ts';
import { RUN_FORMAT, RUN_VERSION, RunFileError, type RunFile } from './types.ts';

export * from './types.ts';
export { encodeGenome, decodeGenome } from './codec.ts';
export { parseRunFile, validateRunFile } from './validate.ts';
export { rebuildGeneration, rebuildGenome } from './rebuild.ts';
export { mergeBest } from './best.ts';

/** A run with no generations yet; the config is validated (a run file must never hold a bad config). */
export function newRunFile(config: RunConfig, seed: number, meta: { engine: string; createdAt: string }): RunFile {
  if (!Number.isSafeInteger(seed) || seed < 0) throw new RunFileError(`seed: expected an integer >= 0, got ${seed}`);
  return {
    format: RUN_FORMAT,
    version: RUN_VERSION,
    app: { name: APP_NAME, version: APP_VERSION },
    engine: meta.engine,
    createdAt: meta.createdAt,
    config: parseRunConfig(config, 'config'),
    seed,
    status: 'running',
    stopReason: null,
    generations: [],
    best: [],
  };
}

/**
 * Compact JSON (numbers as JS writes them, so every float64 reads back exactly), with the
 * header first and one line per generation and per best genome: small, yet a person can still
 * look at a file with `head` and a diff shows which generation changed. Only the format's own
 * fields are written, in a fixed order.
 */
export function serializeRunFile(run: RunFile): string {
  const head = {
    format: run.format,
    version: run.version,
    app: run.app,
    engine: run.engine,
    createdAt: run.createdAt,
    config: run.config,
    seed: run.seed,
    status: run.status,
    stopReason: run.stopReason,
  };
  const json = (x: unknown, where: string) =>
    JSON.stringify(x, (key, v) => {
      // JSON would write NaN/Infinity as null: a file that can never be read back.
      if (typeof v === 'number' && !Number.isFinite(v))
        throw new RunFileError(`${where}${key ? `, field ${key}` : ''}: ${v} cannot be stored in a run file`);
      return v;
    });
  const lines = (xs: readonly unknown[], name: string) =>
    xs.length ? '\n' + xs.map((x, i) => json(x, `${name}[${i}]`)).join(',\n') + '\n' : '';
  const text = json(head, 'run');
  // refusedWorkers only when there are some: files of runs without a refusal stay as they were.
  const refused = run.refusedWorkers?.length ? `,\n"refusedWorkers":${json(run.refusedWorkers, 'refusedWorkers')}` : '';
  const redone = run.redone?.length ? `,\n"redone":${json(run.redone, 'redone')}` : '';
  return `${text.slice(0, -1)},\n"generations":[${lines(run.generations, 'generations')}],"best":[${lines(run.best, 'best')}]${refused}${redone}}\n`;
}
