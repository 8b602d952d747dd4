/**
 * Builds a new run's config from --config and the flags: file first, flags over it, then
 * resolveRunConfig (the one place defaults and validation live). Each validation issue is
 * labelled with the flag (or file) that set the bad field, so "--population -3" reports
 * "--population: ga.population: ...".
 */
import { readFileSync } from 'node:fs';
import { resolveRunConfig, type RunConfig } from '../core/search/config.ts';
import { deepMerge } from '../core/task.ts';
import { parseSeed } from '../core/seed.ts';
import { ConfigError, pathSegments, type ConfigIssue } from '../core/validate.ts';
import { flagForPath, flagOverrides, UsageError, type RunCommand } from './args.ts';

export interface NewRunSettings {
  config: RunConfig;
  /** From --seed, else from the config file, else null (the caller draws one). */
  seed: number | null;
}

interface ConfigFile {
  task?: unknown;
  ga?: unknown;
  seed?: unknown;
}

function readConfigFile(file: string): ConfigFile {
  let text: string;
  try {
    text = readFileSync(file, 'utf8');
  } catch (e) {
    throw new UsageError(`--config ${file}: cannot read the file (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
  let x: unknown;
  try {
    x = JSON.parse(text);
  } catch (e) {
    throw new UsageError(`--config ${file}: not valid JSON (${(e as Error).message})`);
  }
  if (typeof x !== 'object' || x === null || Array.isArray(x)) throw new UsageError(`--config ${file}: expected a JSON object like {"task": {...}, "ga": {...}}`);
  const extra = Object.keys(x).filter((k) => !['task', 'ga', 'seed'].includes(k));
  if (extra.length) throw new UsageError(`--config ${file}: unknown key${extra.length > 1 ? 's' : ''} ${extra.map((k) => JSON.stringify(k)).join(', ')} (expected task, ga, seed)`);
  return x as ConfigFile;
}

function hasPath(o: unknown, path: string[]): boolean {
  let x = o;
  for (const k of path) {
    if (typeof x !== 'object' || x === null || !(k in x)) return false;
    x = (x as Record<string, unknown>)[k];
  }
  return true;
}

export function newRunSettings(cmd: RunCommand): NewRunSettings {
  const file = cmd.config ? readConfigFile(cmd.config) : {};
  const fromFile = { task: file.task ?? {}, ga: file.ga ?? {} };
  const fromFlags = flagOverrides(cmd.flags);
  let config: RunConfig;
  try {
    config = resolveRunConfig(deepMerge(fromFile, fromFlags));
  } catch (e) {
    if (!(e instanceof ConfigError)) throw e;
    throw new UsageError(e.issues.map((issue) => label(issue, fromFlags, fromFile, cmd)).join('\n'));
  }
  let seed = cmd.seed;
  if (seed === null && file.seed !== undefined) {
    try {
      seed = parseSeed(file.seed);
    } catch (e) {
      if (!(e instanceof ConfigError)) throw e;
      throw new UsageError(`--config ${cmd.config}: seed: ${e.issues[0].message}, got ${JSON.stringify(file.seed)}`);
    }
  }
  return { config, seed };
}

/** One issue as a line, prefixed with the flag or file its value came from. */
function label(issue: ConfigIssue, fromFlags: object, fromFile: object, cmd: RunCommand): string {
  const line = `${issue.path}: ${issue.message}`;
  const parts = pathSegments(issue.path);
  for (let n = parts.length; n > 0; n--) {
    const prefix = parts.slice(0, n);
    const flag = flagForPath(prefix.join('.'));
    if (flag && hasPath(fromFlags, prefix)) return `--${flag.name}: ${line}`;
  }
  if (cmd.config && hasPath(fromFile, parts.slice(0, 2))) return `--config ${cmd.config}: ${line}`;
  return line;
}
