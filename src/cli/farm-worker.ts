/**
 * `npm run farm-worker -- redis://host:6379 [--workers N]`: one process per machine that
 * simulates a farm coordinator's jobs on N threads (default: every core). Ctrl-C finishes the
 * running jobs and exits; a second Ctrl-C exits at once (its jobs go back to the queue after a
 * few seconds). Exit codes: 0 stopped, 1 internal failure, 2 bad usage or unusable Redis.
 */
import { startFarmWorker } from '../farm/worker.ts';
import { FarmUrlError } from '../farm/connection.ts';
import { defaultPoolSize } from '../workers/node-pool.ts';
import { safeLine } from '../core/text.ts';
import { availableParallelism } from 'node:os';
import { THREADS_PER_CORE } from './run-evaluator.ts';

const HELP = `Usage: npm run farm-worker -- <redis-url> [--workers N]

Simulates evaluation jobs of farm coordinators (npm run headless -- --farm <redis-url> ...).
  <redis-url>    redis://[user:password@]host:6379[/db], or rediss:// for TLS
                 (password also from RAGDOLL_REDIS_PASSWORD; CA file via NODE_EXTRA_CA_CERTS)
  --workers N    simulation threads (default: available cores, ${defaultPoolSize()} here)`;

class UsageError extends Error {}

function parseWorkerArgs(argv: readonly string[]): { url: string; workers: number } | 'help' {
  let url: string | null = null;
  let workers = defaultPoolSize();
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--help' || a === '-h') return 'help';
    if (a === '--workers' || a.startsWith('--workers=')) {
      const raw = a.includes('=') ? a.slice(a.indexOf('=') + 1) : argv[++i];
      const n = Number(raw);
      if (raw === undefined || !Number.isSafeInteger(n) || n < 1)
        throw new UsageError(`--workers: expected a whole number >= 1, got ${JSON.stringify(raw ?? '')}`);
      workers = n;
    } else if (a.startsWith('--')) {
      throw new UsageError(`unknown flag ${a} (see --help)`);
    } else if (url === null) {
      url = a;
    } else {
      throw new UsageError(`unexpected argument ${JSON.stringify(a)}: give one Redis URL`);
    }
  }
  if (url === null) throw new UsageError('missing the Redis URL, e.g. npm run farm-worker -- redis://127.0.0.1:6379');
  return { url, workers };
}

async function main(argv: readonly string[]): Promise<number> {
  let args;
  try {
    args = parseWorkerArgs(argv);
  } catch (e) {
    if (!(e instanceof UsageError)) throw e;
    process.stderr.write(`error: ${e.message}\n`);
    return 2;
  }
  if (args === 'help') {
    process.stdout.write(HELP + '\n');
    return 0;
  }
  const log = (line: string) => process.stderr.write(safeLine(line) + '\n');
  // Each thread holds an engine: far more than the cores only adds memory and switching.
  const cap = THREADS_PER_CORE * availableParallelism();
  if (args.workers > cap) {
    log(
      `--workers ${args.workers}: using ${cap} (${THREADS_PER_CORE} per core on ${availableParallelism()} cores; more threads would only wait)`,
    );
    args = { ...args, workers: cap };
  }
  let worker;
  try {
    worker = await startFarmWorker({ ...args, log });
  } catch (e) {
    const usage = e instanceof FarmUrlError;
    process.stderr.write(`${usage ? 'error' : 'internal error'}: ${safeLine((e as Error).message)}\n`);
    return usage ? 2 : 1;
  }
  const w = worker;
  await new Promise<void>((resolve) => {
    let stopping = false;
    const stop = () => {
      if (stopping) process.exit(130);
      stopping = true;
      log('stopping: finishing running jobs (Ctrl-C again to quit at once)');
      void w.close().then(resolve);
    };
    process.on('SIGINT', stop);
    process.on('SIGTERM', stop);
  });
  return 0;
}

process.exitCode = await main(process.argv.slice(2));
