/** Farm worker processes for tests: `npm run farm-worker` as a child process, stopped by pid. */
import { spawn, type ChildProcess } from 'node:child_process';
import { join } from 'node:path';
import { ROOT, type CliResult } from './cli-helper.ts';

const ENTRY = join(ROOT, 'src/cli/farm-worker.ts');

export interface FarmWorkerProcess {
  child: ChildProcess;
  pid: number;
  log: () => string;
  /** Resolves with the exit code (null when killed by a signal). */
  exited: Promise<number | null>;
}

/** Starts a worker; resolves once it is connected and its pool is warm. */
export async function startWorkerProcess(
  url: string,
  workers = 1,
  env: NodeJS.ProcessEnv = process.env,
): Promise<FarmWorkerProcess> {
  const child = spawn(process.execPath, ['--import', 'tsx', ENTRY, url, '--workers', String(workers)], {
    cwd: ROOT,
    env,
    stdio: ['ignore', 'ignore', 'pipe'],
  });
  let log = '';
  const exited = new Promise<number | null>((resolve) => child.on('close', (code) => resolve(code)));
  await new Promise<void>((resolve, reject) => {
    child.stderr!.setEncoding('utf8').on('data', (s: string) => {
      log += s;
      if (/^farm worker /m.test(log)) resolve();
    });
    void exited.then((code) => reject(new Error(`farm worker exited with ${code} before it was ready: ${log}`)));
  });
  return { child, pid: child.pid!, log: () => log, exited };
}

export async function kill(w: FarmWorkerProcess, signal: NodeJS.Signals = 'SIGKILL'): Promise<void> {
  if (w.child.exitCode === null && w.child.signalCode === null) process.kill(w.pid, signal);
  await w.exited;
}

/** Runs `npm run farm-worker -- ...` to its end (for usage errors). */
export function workerCli(...args: string[]): Promise<CliResult> {
  const child = spawn(process.execPath, ['--import', 'tsx', ENTRY, ...args], {
    cwd: ROOT,
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let stdout = '',
    stderr = '';
  child.stdout!.setEncoding('utf8').on('data', (s: string) => {
    stdout += s;
  });
  child.stderr!.setEncoding('utf8').on('data', (s: string) => {
    stderr += s;
  });
  return new Promise((resolve, reject) => {
    child.on('error', reject);
    child.on('close', (code, signal) => resolve({ code, signal, stdout, stderr }));
  });
}
