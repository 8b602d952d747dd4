/**
 * The command-line reading shared by the tools that take a file and flags (`npm run judge`,
 * `npm run filmstrip`), pure (no Node): flags with a value (`--flag v` or `--flag=v`), switches,
 * positional arguments and `--help`; every problem an ArgvError of one line naming the flag and
 * the value (the tools exit 2 with it, before anything runs). `npm run headless` has its own
 * reader (src/cli/args.ts) because its flags come from the settings catalogue.
 */
import { safeText } from '../text.ts';

/** A problem with the command line: exit 2, nothing run. */
export class ArgvError extends Error {
  override name = 'UsageError';
}

/** A number flag's value: finite, in [min, max], whole when asked. */
export function numberValue(flag: string, v: string, min: number, max: number, whole: boolean): number {
  const n = v.trim() === '' ? NaN : Number(v);
  if (!Number.isFinite(n) || n < min || n > max || (whole && !Number.isInteger(n)))
    throw new ArgvError(
      `${flag} ${JSON.stringify(safeText(v, 40))}: ${whole ? 'a whole number' : 'a number'} from ${min} to ${max}`,
    );
  return n;
}

export interface ArgvSpec<A> {
  /** Flags that take a value: how each is read into A (throwing ArgvError on a bad one). */
  flags: Record<string, (a: A, v: string, flag: string) => void>;
  /** Flags without a value. */
  switches: Record<string, (a: A) => void>;
  /** A positional argument (throwing ArgvError on one too many). */
  positional: (a: A, arg: string) => void;
  /** Appended to the unknown-flag message (e.g. the usage line, or "(see --help)"). */
  unknownHint: string;
}

/**
 * Reads argv into `a` by the spec; the flags given (each at most once). `help` when --help or -h
 * came (reading stops there: the tool prints its usage and exits 0).
 */
export function readArgv<A>(argv: readonly string[], a: A, spec: ArgvSpec<A>): { seen: Set<string>; help: boolean } {
  const seen = new Set<string>();
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    const eq = arg.startsWith('--') ? arg.indexOf('=') : -1;
    const k = eq > 0 ? arg.slice(0, eq) : arg;
    if (Object.hasOwn(spec.flags, k)) {
      const v = eq > 0 ? arg.slice(eq + 1) : argv[++i];
      // A following --flag means the value was forgotten ("-3" is a value, refused or not by the flag).
      if (v === undefined || (eq < 0 && v.startsWith('--'))) throw new ArgvError(`${k} needs a value`);
      if (seen.has(k)) throw new ArgvError(`${k} given twice`);
      spec.flags[k](a, v, k);
      seen.add(k);
    } else if (Object.hasOwn(spec.switches, k)) {
      if (eq > 0) throw new ArgvError(`${k} takes no value`);
      spec.switches[k](a);
      seen.add(k);
    } else if (k === '--help' || k === '-h') {
      return { seen, help: true };
    } else if (k.startsWith('-') && k !== '-') {
      throw new ArgvError(`unknown flag ${JSON.stringify(safeText(k, 60))}${spec.unknownHint}`);
    } else spec.positional(a, arg);
  }
  return { seen, help: false };
}
