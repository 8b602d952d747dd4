/**
 * Builds a new run's config from --config and the flags: file first, flags over it, then
 * resolveRunConfig (the one place defaults and validation live). Each validation issue is
 * labelled with the flag (or file) that set the bad field, so "--population -3" reports
 * "--population: ga.population: ...".
 */
import { readTextFile } from './files.ts';
import { resolveRunConfig, type RunConfig } from '../core/search/config.ts';
import { deepMerge } from '../core/task.ts';
import { parseSeed } from '../core/seed.ts';
import { ConfigError, pathSegments, type ConfigIssue } from '../core/validate.ts';
import { flagForPath, flagOverrides, UsageError, type RunCommand } from './args.ts';
import { quoteText, safeText } from '../core/text.ts';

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
  const text = readTextFile(file, 'config');
  let x: unknown;
  try {
    x = JSON.parse(text);
  } catch (e) {
    throw new UsageError(`--config ${file}: not valid JSON (${(e as Error).message})`);
  }
  if (typeof x !== 'object' || x === null || Array.isArray(x))
    throw new UsageError(`--config ${file}: expected a JSON object like {"task": {...}, "ga": {...}}`);
  const extra = Object.keys(x).filter((k) => !['task', 'ga', 'seed'].includes(k));
  if (extra.length)
    throw new UsageError(
      `--config ${file}: unknown key${extra.length > 1 ? 's' : ''} ${extra
        .slice(0, 10)
        .map((k) => quoteText(k, 80))
        .join(', ')}${extra.length > 10 ? ` and ${extra.length - 10} more` : ''} (expected task, ga, seed)`,
    );
  const hidden = hiddenKey(x);
  if (hidden) throw new UsageError(`--config ${file}: ${hidden.path}: unknown key ${JSON.stringify(hidden.key)}`);
  return x as ConfigFile;
}

/** Keys the merge drops for safety (deepMerge): reported like any unknown key rather than ignored. */
const HIDDEN_KEYS = ['__proto__', 'constructor', 'prototype'];

/**
 * The first object inside task or ga (at any depth) with an own "__proto__", "constructor" or
 * "prototype" key, and its path. Walked with an explicit stack: a file may nest 200,000 levels.
 */
function hiddenKey(x: object): { path: string; key: string } | null {
  const stack: Array<{ v: unknown; path: string }> = [];
  for (const k of ['ga', 'task'])
    if (Object.hasOwn(x, k)) stack.push({ v: (x as Record<string, unknown>)[k], path: k });
  let seen = 0;
  while (stack.length && seen++ < 1_000_000) {
    const { v, path } = stack.pop()!;
    if (typeof v !== 'object' || v === null) continue;
    if (Array.isArray(v)) {
      for (let i = v.length - 1; i >= 0; i--) stack.push({ v: v[i], path: `${path}[${i}]` });
      continue;
    }
    const keys = Object.keys(v);
    const bad = keys.find((k) => HIDDEN_KEYS.includes(k));
    if (bad) return { path, key: bad };
    // Paths are built only for what is walked; a key name is bounded before it joins one.
    for (let i = keys.length - 1; i >= 0; i--)
      stack.push({ v: (v as Record<string, unknown>)[keys[i]], path: `${path}.${safeText(keys[i], 60)}` });
  }
  return null;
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
      throw new UsageError(`--config ${cmd.config}: seed: ${e.issues[0].message}, got ${describeValue(file.seed)}`);
    }
  }
  return { config, seed };
}

/** A value from the file in a message: a string quoted and bounded, anything else as short JSON. */
function describeValue(v: unknown): string {
  if (typeof v === 'string') return quoteText(v, 80);
  let text: string;
  try {
    text = JSON.stringify(v) ?? String(v);
  } catch {
    text = typeof v;
  }
  return safeText(text, 80);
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
