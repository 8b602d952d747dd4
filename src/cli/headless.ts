/**
 * `npm run headless`: batch evolution on every core, resume, and replay. See --help.
 * Exit codes: 0 success, 1 internal failure (or a replay mismatch), 2 bad usage or bad input
 * (the message names the flag or field), a run file that cannot be written (a full disk), or a
 * farm stop (no trusted worker answers), 128 + the signal when stopped by SIGINT (130), SIGTERM
 * (143) or SIGHUP (129).
 */
import { ConfigError } from '../core/task.ts';
import { RunFileError } from '../core/runfile/index.ts';
import { APP_NAME, APP_VERSION } from '../core/version.ts';
import { loadEngine } from '../sim/engines.ts';
import { helpText, parseCommand, UsageError } from './args.ts';
import { resumeRun, startRun } from './evolve.ts';
import { tolerantStream, type Io } from './signals.ts';
import { replay } from './replay.ts';
import { WriteError } from './store.ts';
import { FarmError } from '../farm/coordinator.ts';
import { safeLines } from '../core/text.ts';

async function main(
  argv: readonly string[],
  // A reader that goes away (`| head -1`) never stops the run: its writes are dropped (EPIPE).
  io: Io = { stdout: tolerantStream(process.stdout), stderr: tolerantStream(process.stderr) },
): Promise<number> {
  try {
    const cmd = parseCommand(argv);
    switch (cmd.kind) {
      case 'help':
        io.stdout.write(helpText() + '\n');
        return 0;
      case 'version':
        io.stdout.write(`${APP_NAME} ${APP_VERSION} (${(await loadEngine()).id})\n`);
        return 0;
      case 'run':
        return await startRun(cmd, io);
      case 'resume':
        return await resumeRun(cmd, io);
      case 'replay':
        return await replay(cmd, io);
    }
  } catch (e) {
    // Every line escaped and bounded: messages quote names and values from files and Redis.
    if (
      e instanceof UsageError ||
      e instanceof ConfigError ||
      e instanceof RunFileError ||
      e instanceof WriteError ||
      e instanceof FarmError
    ) {
      io.stderr.write(
        safeLines(e.message)
          .map((l) => `error: ${l}`)
          .join('\n') + '\n',
      );
      return 2;
    }
    io.stderr.write(
      safeLines(`internal error: ${e instanceof Error ? (e.stack ?? e.message) : String(e)}`).join('\n') + '\n',
    );
    return 1;
  }
}

process.exitCode = await main(process.argv.slice(2));
