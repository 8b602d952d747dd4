/**
 * `npm run headless`: batch evolution on every core, resume, and replay. See --help.
 * Exit codes: 0 success, 1 internal failure (or a replay mismatch), 2 bad usage or bad input
 * (the message names the flag or field), 130 interrupted.
 */
import { ConfigError } from '../core/task.ts';
import { RunFileError } from '../core/runfile/index.ts';
import { APP_NAME, APP_VERSION } from '../core/version.ts';
import { engineId, initPhysics } from '../sim/rapier.ts';
import { helpText, parseCommand, UsageError } from './args.ts';
import { resumeRun, startRun, type Io } from './evolve.ts';
import { replay } from './replay.ts';

async function main(argv: readonly string[], io: Io = { stdout: process.stdout, stderr: process.stderr }): Promise<number> {
  try {
    const cmd = parseCommand(argv);
    switch (cmd.kind) {
      case 'help':
        io.stdout.write(helpText() + '\n');
        return 0;
      case 'version':
        await initPhysics();
        io.stdout.write(`${APP_NAME} ${APP_VERSION} (${engineId()})\n`);
        return 0;
      case 'run':
        return await startRun(cmd, io);
      case 'resume':
        return await resumeRun(cmd, io);
      case 'replay':
        return await replay(cmd, io);
    }
  } catch (e) {
    if (e instanceof UsageError || e instanceof ConfigError || e instanceof RunFileError) {
      io.stderr.write(e.message.split('\n').map((l) => `error: ${l}`).join('\n') + '\n');
      return 2;
    }
    io.stderr.write(`internal error: ${e instanceof Error ? (e.stack ?? e.message) : String(e)}\n`);
    return 1;
  }
}

process.exitCode = await main(process.argv.slice(2));
