/**
 * `npm run judge`'s command line, pure (no Node): flags into Args, every problem a
 * JudgeUsageError naming the flag and value (the judge exits 2 with it, before anything runs).
 * A new section's flag is an entry in FLAGS (with a value) or SWITCHES (without) and a field of
 * Args.
 */
import { JUDGE_BUMP_SEED, JUDGE_PUSH_SEEDS } from '../scenario/judging.ts';
import { safeText } from '../text.ts';
import { ArgvError, numberValue, readArgv } from '../util/argv.ts';
import { DIRECTION_COUNTS, SWEEP_DEFAULTS } from './push-sweep.ts';

/** A problem with the command line or the file: exit 2, nothing judged (the shared reader's error). */
export const JudgeUsageError = ArgvError;
export type JudgeUsageError = ArgvError;
const UsageError = JudgeUsageError;

/** Workers at most per core: more only adds threads that wait. */
export const MAX_WORKERS_PER_CORE = 2;

export interface JudgeArgs {
  file: string;
  generation: number | null;
  candidate: number | null;
  json: boolean;
  episodes: boolean;
  pushSeeds: number[];
  bumpSeed: number;
  pushSweep: boolean;
  directions: number;
  phases: number;
  sweepMax: number;
  sweepTolerance: number;
  surviveSeconds: number;
  settleSeconds: number;
  stand: number | null;
  standPushes: boolean;
  gaitLab: boolean;
  workers: number;
}

export const JUDGE_USAGE =
  'usage: npm run judge -- <run file> [--generation g --candidate i] [--json] [--no-episodes] [--push-seeds 101,102,103] [--bump-seed 7] [--push-sweep [--directions 8] [--phases 4] [--sweep-max 600] [--sweep-tolerance 10] [--survive-seconds 5] [--settle-seconds 4]] [--stand SECONDS] [--stand-pushes] [--gait-lab] [--workers N]';

/** Flags that take a value: how each is read into Args. */
const FLAGS: Record<string, (a: JudgeArgs, v: string, flag: string) => void> = {
  '--generation': (a, v, f) => (a.generation = numberValue(f, v, 0, 1e9, true)),
  '--candidate': (a, v, f) => (a.candidate = numberValue(f, v, 0, 1e9, true)),
  '--push-seeds': (a, v, f) =>
    (a.pushSeeds = v
      .split(',')
      .map((s) => numberValue(`${f} (one of ${JSON.stringify(safeText(v, 40))})`, s, 0, 2 ** 31, true))),
  '--bump-seed': (a, v, f) => (a.bumpSeed = numberValue(f, v, 0, 2 ** 31, true)),
  '--directions': (a, v, f) => {
    const n = numberValue(f, v, 1, 8, true);
    if (!DIRECTION_COUNTS.includes(n)) throw new UsageError(`${f} ${n}: one of ${DIRECTION_COUNTS.join(', ')}`);
    a.directions = n;
  },
  '--phases': (a, v, f) => (a.phases = numberValue(f, v, 1, 8, true)),
  '--sweep-max': (a, v, f) => (a.sweepMax = numberValue(f, v, 1, 5000, false)),
  '--sweep-tolerance': (a, v, f) => (a.sweepTolerance = numberValue(f, v, 0.1, 1000, false)),
  '--survive-seconds': (a, v, f) => (a.surviveSeconds = numberValue(f, v, 0.5, 60, false)),
  '--settle-seconds': (a, v, f) => (a.settleSeconds = numberValue(f, v, 0, 60, false)),
  '--stand': (a, v, f) => (a.stand = numberValue(f, v, 0.25, 120, false)),
  '--workers': (a, v, f) => (a.workers = numberValue(f, v, 1, 1024, true)),
};

/** Flags without a value. */
const SWITCHES: Record<string, (a: JudgeArgs) => void> = {
  '--json': (a) => (a.json = true),
  '--no-episodes': (a) => (a.episodes = false),
  '--push-sweep': (a) => (a.pushSweep = true),
  '--stand-pushes': (a) => (a.standPushes = true),
  '--gait-lab': (a) => (a.gaitLab = true),
};

/** Flags that only mean something with --push-sweep. */
const SWEEP_FLAGS = ['--phases', '--sweep-max', '--sweep-tolerance', '--survive-seconds', '--settle-seconds'];

/** The judge's arguments; `cores` sets the default and the cap of --workers. `help`: print JUDGE_USAGE, exit 0. */
export function parseJudgeArgs(argv: readonly string[], cores: number): JudgeArgs & { notes: string[]; help: boolean } {
  const a: JudgeArgs = {
    file: '',
    generation: null,
    candidate: null,
    json: false,
    episodes: true,
    pushSeeds: [...JUDGE_PUSH_SEEDS],
    bumpSeed: JUDGE_BUMP_SEED,
    pushSweep: false,
    directions: SWEEP_DEFAULTS.directions,
    phases: SWEEP_DEFAULTS.phases,
    sweepMax: SWEEP_DEFAULTS.to,
    sweepTolerance: SWEEP_DEFAULTS.tolerance,
    surviveSeconds: SWEEP_DEFAULTS.surviveSeconds,
    settleSeconds: SWEEP_DEFAULTS.settleSeconds,
    stand: null,
    standPushes: false,
    gaitLab: false,
    workers: cores,
  };
  const { seen, help } = readArgv(argv, a, {
    flags: FLAGS,
    switches: SWITCHES,
    positional: (a, arg) => {
      if (a.file) throw new UsageError(`unexpected argument ${JSON.stringify(safeText(arg, 60))} (one run file only)`);
      a.file = arg;
    },
    unknownHint: `\n${JUDGE_USAGE}`,
  });
  if (help) return { ...a, notes: [], help };
  const notes: string[] = [];
  if (!a.file) throw new UsageError(`no run file given\n${JUDGE_USAGE}`);
  if ((a.generation === null) !== (a.candidate === null))
    throw new UsageError(
      a.generation === null
        ? "--candidate needs --generation: name both (or neither, for the run's best)"
        : "--generation needs --candidate: name both (or neither, for the run's best)",
    );
  const sweepOnly = SWEEP_FLAGS.filter((f) => seen.has(f));
  if (sweepOnly.length && !a.pushSweep) throw new UsageError(`${sweepOnly.join(', ')}: only with --push-sweep`);
  if (seen.has('--directions') && !a.pushSweep && !a.standPushes)
    throw new UsageError('--directions: only with --push-sweep or --stand-pushes');
  if (a.sweepTolerance >= a.sweepMax)
    throw new UsageError(`--sweep-tolerance ${a.sweepTolerance} N: smaller than the bracket (0 to ${a.sweepMax} N)`);
  if (!a.episodes && (seen.has('--push-seeds') || seen.has('--bump-seed')))
    throw new UsageError('--push-seeds and --bump-seed judge the episodes: not with --no-episodes');
  const cap = Math.max(1, cores * MAX_WORKERS_PER_CORE);
  if (a.workers > cap) {
    notes.push(`--workers ${a.workers}: capped at ${cap} (${MAX_WORKERS_PER_CORE} per core on ${cores} cores)`);
    a.workers = cap;
  }
  return { ...a, notes, help: false };
}
