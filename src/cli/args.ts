/**
 * Command-line parsing for `npm run headless`. Hand-written rather than node:util parseArgs
 * because parseArgs refuses `--population -3` as "ambiguous" before the value can be validated,
 * and the message for a bad value should name the flag and the config field it sets.
 *
 * This module only turns argv into a Command; reading --config, merging and validating through
 * resolveRunConfig happen in run-config.ts so every default has one source (the core).
 */
import { defaultGaConfig } from '../core/search/config.ts';
import { defaultTask } from '../core/task.ts';
import { rangeText, SETTING_BY_ID, SETTING_FIELDS, type SettingField } from '../core/fields.ts';
import { ConfigError } from '../core/validate.ts';
import { parseSeed } from '../core/seed.ts';
import { DEFAULT_STALL_MS, DEFAULT_VERIFY_SHARE, YOUNG_GENERATIONS } from '../farm/verify.ts';
import { chooseEngine, DEFAULT_ENGINE_PACKAGE, engineChoices } from '../sim/engines.ts';

/** Bad usage: exit code 2, message names the flag. */
export class UsageError extends Error {
  override name = 'UsageError';
}

type Kind = 'number' | 'number-or-none' | 'string' | 'boolean';

export interface FlagSpec {
  name: string;
  kind: Kind;
  /** Field of the run config this flag sets, e.g. ['ga', 'population']. */
  path?: readonly string[];
  /** Placeholder shown in --help. */
  arg?: string;
  help: string;
  /** Default shown in --help when there is no config path to read it from. */
  defaultText?: string;
  /** Which commands accept it. */
  modes: readonly Mode[];
}

type Mode = 'run' | 'resume' | 'replay';
const RUN: readonly Mode[] = ['run'];

/** A setting's flag: its config path (none for the seed, which is stored beside the config) and help. */
function settingFlag(f: SettingField, modes: readonly Mode[], extra = ''): FlagSpec {
  const only = f.onlyWith
    ? ` (only with ${f.onlyWith.map((o) => `--${SETTING_BY_ID[o.id].flag} ${o.value}`).join(' and ')})`
    : '';
  return {
    name: f.flag,
    kind: f.kind === 'choice' ? 'string' : f.kind === 'number-or-none' ? 'number-or-none' : 'number',
    path: f.path[0] === 'seed' ? undefined : f.path,
    arg: f.arg,
    help: `${f.help}${rangeText(f)}${only}${extra}`,
    defaultText: f.path[0] === 'seed' ? 'random, recorded in the run file' : undefined,
    modes,
  };
}

export const FLAGS: readonly FlagSpec[] = [
  ...SETTING_FIELDS.map((f) =>
    f.id === 'generations'
      ? settingFlag(f, ['run', 'resume'], '; with --resume: extend the run to n')
      : settingFlag(f, RUN),
  ),
  {
    name: 'config',
    kind: 'string',
    arg: 'file.json',
    help: 'JSON {"task": {...}, "ga": {...}, "seed": n}; flags override it',
    defaultText: 'none',
    modes: RUN,
  },
  {
    name: 'engine',
    kind: 'string',
    arg: 'build',
    help: `physics engine build of a new run, recorded in its run file (${engineChoices()})`,
    defaultText: DEFAULT_ENGINE_PACKAGE,
    modes: RUN,
  },
  {
    name: 'workers',
    kind: 'number',
    arg: 'n',
    help: 'simulation worker threads',
    defaultText: 'available cores',
    modes: ['run', 'resume'],
  },
  {
    name: 'farm',
    kind: 'string',
    arg: 'redis-url',
    help: 'simulate on farm workers through Redis (start `npm run farm-worker -- <redis-url>` on each machine)',
    defaultText: 'none: local threads',
    modes: ['run', 'resume'],
  },
  {
    name: 'farm-chunk',
    kind: 'number',
    arg: 'n',
    help: 'with --farm: at least n genomes per job (fewer, larger jobs for big farms; see docs/farm.md)',
    defaultText: 'about 4 jobs per farm worker',
    modes: ['run', 'resume'],
  },
  {
    name: 'verify-share',
    kind: 'number',
    arg: 'x',
    help: "with --farm: share (0-1) of the workers' results simulated again here, besides every result the run keeps (a new elite or best); a worker whose result differs is refused and its results simulated again (0: no random checks)",
    defaultText: `${DEFAULT_VERIFY_SHARE}, and at least one of each worker's results in each of its first ${YOUNG_GENERATIONS} generations`,
    modes: ['run', 'resume'],
  },
  {
    name: 'farm-stall',
    kind: 'number',
    arg: 's',
    help: 'with --farm: stop (exit 2, resumable) when refused workers answer and no trusted worker has for s seconds',
    defaultText: `${DEFAULT_STALL_MS / 1000}`,
    modes: ['run', 'resume'],
  },
  {
    name: 'out',
    kind: 'string',
    arg: 'file',
    help: 'run file to write (refuses to overwrite)',
    defaultText: 'runs/<timestamp>-<id>.json',
    modes: RUN,
  },
  {
    name: 'quiet',
    kind: 'boolean',
    help: 'one plain progress line per generation, even on a terminal',
    defaultText: 'off',
    modes: ['run', 'resume'],
  },
  {
    name: 'resume',
    kind: 'string',
    arg: 'file',
    help: 'continue the run in file after its last generation (written in place)',
    defaultText: 'none',
    modes: ['resume'],
  },
  {
    name: 'replay',
    kind: 'string',
    arg: 'file',
    help: 're-simulate one candidate of a run file and compare',
    defaultText: 'none',
    modes: ['replay'],
  },
  {
    name: 'generation',
    kind: 'number',
    arg: 'g',
    help: 'with --replay: generation index (0-based)',
    defaultText: 'required',
    modes: ['replay'],
  },
  {
    name: 'candidate',
    kind: 'number',
    arg: 'i',
    help: 'with --replay: candidate index (0-based)',
    defaultText: 'required',
    modes: ['replay'],
  },
  { name: 'help', kind: 'boolean', help: 'show this help', modes: [] },
  { name: 'version', kind: 'boolean', help: 'print the app and engine versions', modes: [] },
];

const BY_NAME = new Map(FLAGS.map((f) => [f.name, f]));

export type FlagValue = string | number | boolean | null;

/** argv as flag name -> value, in the order given (later repeats win). */
export type ParsedFlags = Map<string, FlagValue>;

export function parseFlags(argv: readonly string[]): ParsedFlags {
  const out: ParsedFlags = new Map();
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '-h') {
      out.set('help', true);
      continue;
    }
    if (!a.startsWith('--') || a === '--')
      throw new UsageError(`unexpected argument ${JSON.stringify(a)}: every option is a --flag (see --help)`);
    const eq = a.indexOf('=');
    const name = a.slice(2, eq < 0 ? undefined : eq);
    const spec = BY_NAME.get(name);
    if (!spec) throw new UsageError(`unknown flag --${name} (see --help)`);
    let raw: string | undefined;
    if (eq >= 0) raw = a.slice(eq + 1);
    if (spec.kind === 'boolean') {
      if (raw !== undefined) throw new UsageError(`--${name} takes no value`);
      out.set(name, true);
      continue;
    }
    if (raw === undefined) {
      const next = argv[i + 1];
      // A following --flag means the value was forgotten; "-3" is a value (and then refused by validation).
      if (next === undefined || next.startsWith('--'))
        throw new UsageError(`--${name} needs a value (${spec.arg ?? 'value'})`);
      raw = next;
      i++;
    }
    out.set(name, convert(spec, raw));
  }
  return out;
}

function convert(spec: FlagSpec, raw: string): FlagValue {
  if (spec.kind === 'string') {
    if (raw === '') throw new UsageError(`--${spec.name} needs a non-empty value`);
    return raw;
  }
  if (spec.kind === 'number-or-none' && raw === 'none') return null;
  const n = raw.trim() === '' ? NaN : Number(raw);
  if (!Number.isFinite(n))
    throw new UsageError(
      `--${spec.name}: expected a number${spec.kind === 'number-or-none' ? ' or "none"' : ''}, got ${JSON.stringify(raw)}`,
    );
  return n;
}

export interface RunCommand {
  kind: 'run';
  flags: ParsedFlags;
  seed: number | null;
  workers: number | null;
  out: string | null;
  config: string | null;
  quiet: boolean;
  /** Redis URL of an evaluation farm, or null for local threads. */
  farm: string | null;
  /** With a farm: the least genomes per job (null: automatic). */
  farmChunk: number | null;
  /** With a farm: the share of results re-simulated (null: the default). */
  verifyShare: number | null;
  /** With a farm: seconds without a trusted answer (while refused workers answer) before the run stops (null: the default). */
  farmStall: number | null;
  /** The engine build's package (--engine; null: the default build). */
  engine: string | null;
}
export interface ResumeCommand {
  kind: 'resume';
  file: string;
  generations: number | null;
  workers: number | null;
  quiet: boolean;
  farm: string | null;
  farmChunk: number | null;
  verifyShare: number | null;
  farmStall: number | null;
}
export interface ReplayCommand {
  kind: 'replay';
  file: string;
  generation: number;
  candidate: number;
}
export type Command = { kind: 'help' } | { kind: 'version' } | RunCommand | ResumeCommand | ReplayCommand;

/** Parses argv into one command; UsageError on anything unknown, missing or misplaced. */
export function parseCommand(argv: readonly string[]): Command {
  const flags = parseFlags(argv);
  if (flags.get('help')) return { kind: 'help' };
  if (flags.get('version')) return { kind: 'version' };
  if (flags.has('resume') && flags.has('replay')) throw new UsageError('--resume and --replay cannot be combined');
  const mode: Mode = flags.has('replay') ? 'replay' : flags.has('resume') ? 'resume' : 'run';
  for (const name of flags.keys()) {
    const spec = BY_NAME.get(name)!;
    if (spec.modes.includes(mode)) continue;
    if (mode === 'run') throw new UsageError(`--${name} is only used with --${spec.modes[0]}`);
    if (mode === 'resume')
      throw new UsageError(
        `--${name} cannot be used with --resume (a resumed run keeps its config; only --generations, --workers, --farm, --farm-chunk, --verify-share, --farm-stall and --quiet apply; it keeps its engine build too)`,
      );
    throw new UsageError(`--${name} cannot be used with --replay (it takes only --generation and --candidate)`);
  }
  const workers = optionalCount(flags, 'workers', 1);
  if (mode === 'replay') {
    const need = (n: string) => {
      if (!flags.has(n)) throw new UsageError(`--replay needs --${n}`);
      return optionalCount(flags, n, 0)!;
    };
    return {
      kind: 'replay',
      file: flags.get('replay') as string,
      generation: need('generation'),
      candidate: need('candidate'),
    };
  }
  const quiet = flags.get('quiet') === true;
  const farm = (flags.get('farm') as string | undefined) ?? null;
  if (farm !== null && workers !== null)
    throw new UsageError(
      '--workers cannot be used with --farm: each machine sets its own with npm run farm-worker -- <redis-url> --workers N',
    );
  const farmChunk = optionalCount(flags, 'farm-chunk', 1);
  if (farmChunk !== null && farm === null) throw new UsageError('--farm-chunk is only used with --farm');
  let verifyShare: number | null = null;
  if (flags.has('verify-share')) {
    const v = flags.get('verify-share') as number;
    if (farm === null) throw new UsageError('--verify-share is only used with --farm');
    if (!(Number.isFinite(v) && v >= 0 && v <= 1))
      throw new UsageError(`--verify-share: expected a share from 0 to 1 (e.g. 0.03), got ${v}`);
    verifyShare = v;
  }
  let farmStall: number | null = null;
  if (flags.has('farm-stall')) {
    const v = flags.get('farm-stall') as number;
    if (farm === null) throw new UsageError('--farm-stall is only used with --farm');
    if (!(Number.isFinite(v) && v > 0 && v <= 86_400))
      throw new UsageError(`--farm-stall: expected seconds above 0 (e.g. 60), got ${v}`);
    farmStall = v;
  }
  if (mode === 'resume') {
    return {
      kind: 'resume',
      file: flags.get('resume') as string,
      generations: optionalCount(flags, 'generations', 1),
      workers,
      quiet,
      farm,
      farmChunk,
      verifyShare,
      farmStall,
    };
  }
  const seed = flags.has('seed') ? flagSeed(flags.get('seed')) : null;
  let engine: string | null = null;
  if (flags.has('engine')) {
    try {
      engine = chooseEngine(flags.get('engine') as string);
    } catch (e) {
      throw new UsageError(`--engine: ${(e as Error).message}`);
    }
  }
  return {
    kind: 'run',
    flags,
    seed,
    workers,
    out: (flags.get('out') as string | undefined) ?? null,
    config: (flags.get('config') as string | undefined) ?? null,
    quiet,
    farm,
    farmChunk,
    verifyShare,
    farmStall,
    engine,
  };
}

function flagSeed(v: FlagValue | undefined): number {
  try {
    return parseSeed(v);
  } catch (e) {
    if (!(e instanceof ConfigError)) throw e;
    throw new UsageError(`--seed: ${e.issues[0].message}, got ${v}`);
  }
}

function optionalCount(flags: ParsedFlags, name: string, min: number): number | null {
  if (!flags.has(name)) return null;
  const v = flags.get(name) as number;
  if (!Number.isSafeInteger(v) || v < min)
    throw new UsageError(`--${name}: expected a whole number >= ${min}, got ${v}`);
  return v;
}

/** The run-config overrides the flags spell out, as { task: {...}, ga: {...} }. */
export function flagOverrides(flags: ParsedFlags): Record<string, unknown> {
  const out: Record<string, unknown> = {};
  for (const [name, value] of flags) {
    const path = BY_NAME.get(name)?.path;
    if (!path) continue;
    let o = out;
    for (const k of path.slice(0, -1)) o = (o[k] ??= {}) as Record<string, unknown>;
    o[path[path.length - 1]] = value;
  }
  return out;
}

/** Config path ("ga.population") -> flag that sets it, to name the flag in validation errors. */
export function flagForPath(path: string): FlagSpec | undefined {
  return FLAGS.find((f) => f.path && f.path.join('.') === path);
}

export function helpText(): string {
  const defaults = { task: defaultTask(), ga: defaultGaConfig() } as unknown as Record<string, unknown>;
  const rows = FLAGS.map((f) => {
    const left = `  --${f.name}${f.arg ? ` <${f.arg}>` : ''}`;
    const d = f.path ? show(getPath(defaults, f.path)) : f.defaultText;
    return [left, `${f.help}${d !== undefined ? ` (default: ${d})` : ''}`];
  });
  const width = Math.max(...rows.map(([l]) => l.length)) + 2;
  return [
    'Usage: npm run headless -- [flags]',
    '',
    'Evolves a ragdoll motion on every core and writes a run file (JSON) after every generation.',
    '  npm run headless                                   default run (reach task)',
    '  npm run headless -- --task stand --population 64   choose parameters',
    '  npm run headless -- --strategy cma-es              CMA-ES instead of the GA',
    '  npm run headless -- --resume runs/x.json           continue a stopped run',
    '  npm run headless -- --replay runs/x.json --generation 3 --candidate 0',
    '',
    'Flags:',
    ...rows.map(([l, r]) => l.padEnd(width) + r),
    '',
    'Exit codes: 0 success (replay: bit-for-bit match), 1 internal failure or replay mismatch,',
    '2 bad usage or bad input (also a run file that cannot be written, or a farm stop), 130 interrupted (Ctrl-C; 143 SIGTERM, 129 SIGHUP)',
    '(the run file keeps every finished generation).',
  ].join('\n');
}

function getPath(o: Record<string, unknown>, path: readonly string[]): unknown {
  let x: unknown = o;
  for (const k of path) x = (x as Record<string, unknown>)?.[k];
  return x;
}

function show(v: unknown): string {
  return v === null ? 'none' : String(v);
}
