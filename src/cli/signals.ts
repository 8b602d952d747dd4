/**
 * How a run ends when it is asked to: SIGINT (Ctrl-C), SIGTERM (kill, a service manager) and
 * SIGHUP (the terminal closed) all stop it the same way: the generation in flight is given up,
 * the file records `stopped` and says how to resume, and the exit code is 128 + the signal's
 * number (130, 143, 129). A second signal exits at once. And the run's output never stops the
 * run: a closed stdout or stderr (`| head -1`) makes writes fail with EPIPE, which are dropped
 * from then on while the run goes on and its file is finished.
 */
import { constants } from 'node:os';

export interface Io {
  stdout: { write(s: string): unknown };
  stderr: { write(s: string): unknown; isTTY?: boolean; columns?: number };
}

const SIGNALS = ['SIGINT', 'SIGTERM', 'SIGHUP'] as const;
type StopSignal = (typeof SIGNALS)[number];

export interface StopSignals {
  /** The first signal received, or null. */
  readonly signal: StopSignal | null;
  /** 128 + that signal's number (130 when none: an abort from elsewhere). */
  exitCode(): number;
  dispose(): void;
}

export function onStopSignals(io: Io, stop: () => void): StopSignals {
  let got: StopSignal | null = null;
  const handlers = SIGNALS.map((sig) => {
    const h = () => {
      if (got) {
        io.stderr.write(`\n${sig} again: exiting now\n`);
        process.exit(128 + constants.signals[sig]);
      }
      got = sig;
      const what = sig === 'SIGINT' ? 'interrupted' : `${sig} received`;
      const again = sig === 'SIGINT' ? 'Ctrl-C again' : `${sig} again`;
      io.stderr.write(`\n${what}: stopping (finished generations are kept; ${again} to quit at once)\n`);
      stop();
    };
    process.on(sig, h);
    return [sig, h] as const;
  });
  return {
    get signal() {
      return got;
    },
    exitCode: () => 128 + constants.signals[got ?? 'SIGINT'],
    dispose: () => {
      for (const [sig, h] of handlers) process.off(sig, h);
    },
  };
}

/**
 * A process stream that never throws or emits an unhandled error when its reader has gone:
 * after the first failed write (EPIPE), later writes are dropped.
 */
export function tolerantStream<S extends NodeJS.WriteStream>(stream: S): Io['stderr'] {
  let closed = false;
  stream.on('error', () => {
    closed = true;
  });
  return {
    write(s: string) {
      if (closed || stream.destroyed) return false;
      try {
        return stream.write(s);
      } catch {
        closed = true;
        return false;
      }
    },
    get isTTY() {
      return stream.isTTY;
    },
    get columns() {
      return stream.columns;
    },
  };
}
