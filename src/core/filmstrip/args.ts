/**
 * `npm run filmstrip`'s command line, pure (no Node), read by the judge's reader (core/util/argv.ts):
 * every problem an ArgvError of one line naming the flag and the value (exit 2, nothing drawn).
 */
import { directionName } from '../judge/push-sweep.ts';
import { JUDGE_BUMP_SEED } from '../scenario/judging.ts';
import { safeText } from '../text.ts';
import { ArgvError, numberValue, readArgv } from '../util/argv.ts';

export interface FilmstripArgs {
  file: string;
  out: string;
  generation: number | null;
  candidate: number | null;
  /** Seconds between drawn poses. */
  every: number;
  /** The judge's pushed episode of this push seed (core/scenario/judging.ts), or null. */
  pushSeed: number | null;
  /** The judge's unpushed episode of this kind (flat, uphill, bumps), or null. */
  judged: JudgedKind | null;
  /** Heights seed of the judged bumps. */
  bumpSeed: number;
  /** The judge's pushed stand from this direction (degrees, 0 forward, 90 left), or null. */
  standPush: number | null;
  /** A scenario (index) of the run's task, or null (the first, as the run records it). */
  scenario: number | null;
  /** The drawn episode's length (s) instead of its own, or null. */
  seconds: number | null;
  /** Metres added between drawn poses (0: each where it is; a stand's poses otherwise overlap). */
  spread: number;
}

/** The judge's episodes without pushes (core/scenario/judging.ts). */
export const JUDGED_KINDS = ['flat', 'uphill', 'bumps'] as const;
export type JudgedKind = (typeof JUDGED_KINDS)[number];

export const FILMSTRIP_USAGE = [
  'usage: npm run filmstrip -- <run file> <out.png> [flags]',
  '',
  "A side view of one candidate (default: the run's best) as a stick figure every --every seconds, through",
  'the episode and, in orange, the judging second after it; pushes in red. The caption (stdout and the',
  "picture's title) says what it shows. One of --push-seed, --judged, --stand-push, --scenario picks the episode:",
  '  --generation g --candidate i   that candidate instead of the best (both or neither)',
  '  --every s                      seconds between poses, 0.05 to 10 (default 0.5)',
  "  --push-seed n                  the judge's pushed episode of that push seed: 4 pushes of 250 N x 0.2 s to",
  '                                 the pelvis in 3-27 s of 30 s, on flat ground (npm run judge -- --push-seeds n)',
  "  --judged kind                  the judge's flat (30 s), uphill (5°, 20 s) or bumps (3 cm, 20 s) episode",
  "  --bump-seed n                  with --judged bumps: the bumps' heights seed (default the judge's, 7)",
  "  --stand-push dir               the judge's pushed stand (--stand-pushes) pushed toward dir: forward, fwd-left,",
  '                                 left, back-left, back, back-right, right, fwd-right or degrees (0, 45, ..., 315)',
  "  --scenario k                   the run's scenario k (0-based) instead of its first",
  '  --seconds s                    the episode that long instead (0.25 to 120; the pushes stay when they were)',
  '  --spread m                     metres added between poses, 0 to 5 (default 0; a stand wants 0.5)',
  '  --help                         this text',
  'Exit codes: 0 drawn, 1 internal failure, 2 bad usage or a file that cannot be read or written.',
].join('\n');

const DIRECTION_DEGREES = [0, 45, 90, 135, 180, 225, 270, 315];

/** A direction by name (directionName's) or by degrees (a multiple of 45). */
function directionValue(flag: string, v: string): number {
  const byName = DIRECTION_DEGREES.find((d) => directionName(d) === v.trim());
  if (byName !== undefined) return byName;
  const n = v.trim() === '' ? NaN : Number(v);
  if (DIRECTION_DEGREES.includes(n)) return n;
  throw new ArgvError(
    `${flag} ${JSON.stringify(safeText(v, 40))}: one of ${DIRECTION_DEGREES.map(directionName).join(', ')} or degrees 0, 45, ..., 315`,
  );
}

const FLAGS: Record<string, (a: FilmstripArgs, v: string, flag: string) => void> = {
  '--generation': (a, v, f) => (a.generation = numberValue(f, v, 0, 1e9, true)),
  '--candidate': (a, v, f) => (a.candidate = numberValue(f, v, 0, 1e9, true)),
  '--every': (a, v, f) => (a.every = numberValue(f, v, 0.05, 10, false)),
  '--push-seed': (a, v, f) => (a.pushSeed = numberValue(f, v, 0, 2 ** 31, true)),
  '--stand-push': (a, v, f) => (a.standPush = directionValue(f, v)),
  '--judged': (a, v, f) => {
    const k = JUDGED_KINDS.find((x) => x === v.trim());
    if (!k) throw new ArgvError(`${f} ${JSON.stringify(safeText(v, 40))}: one of ${JUDGED_KINDS.join(', ')}`);
    a.judged = k;
  },
  '--bump-seed': (a, v, f) => (a.bumpSeed = numberValue(f, v, 0, 2 ** 31, true)),
  '--scenario': (a, v, f) => (a.scenario = numberValue(f, v, 0, 63, true)),
  '--seconds': (a, v, f) => (a.seconds = numberValue(f, v, 0.25, 120, false)),
  '--spread': (a, v, f) => (a.spread = numberValue(f, v, 0, 5, false)),
};

/** The filmstrip's arguments; `help`: print FILMSTRIP_USAGE, exit 0. */
export function parseFilmstripArgs(argv: readonly string[]): FilmstripArgs & { help: boolean } {
  const a: FilmstripArgs = {
    file: '',
    out: '',
    generation: null,
    candidate: null,
    every: 0.5,
    pushSeed: null,
    judged: null,
    bumpSeed: JUDGE_BUMP_SEED,
    standPush: null,
    scenario: null,
    seconds: null,
    spread: 0,
  };
  const { seen, help } = readArgv(argv, a, {
    flags: FLAGS,
    switches: {},
    positional: (a, arg) => {
      if (!a.file) a.file = arg;
      else if (!a.out) a.out = arg;
      else
        throw new ArgvError(
          `unexpected argument ${JSON.stringify(safeText(arg, 60))} (a run file and an out.png only)`,
        );
    },
    unknownHint: ' (see --help)',
  });
  if (help) return { ...a, help };
  if (!a.file) throw new ArgvError('no run file given (see --help)');
  if (!a.out) throw new ArgvError('no out.png given (see --help)');
  if ((a.generation === null) !== (a.candidate === null))
    throw new ArgvError(
      a.generation === null
        ? "--candidate needs --generation: name both (or neither, for the run's best)"
        : "--generation needs --candidate: name both (or neither, for the run's best)",
    );
  const episode = ['--push-seed', '--judged', '--stand-push', '--scenario'].filter((f) => seen.has(f));
  if (episode.length > 1) throw new ArgvError(`${episode.join(' and ')}: one episode at a time`);
  if (seen.has('--bump-seed') && a.judged !== 'bumps') throw new ArgvError('--bump-seed: only with --judged bumps');
  return { ...a, help };
}
