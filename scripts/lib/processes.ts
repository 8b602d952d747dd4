/**
 * Child processes of this checkout for the tools and the tests, each stopped by its pid: the
 * CLI (`node --import tsx src/cli/headless.ts ...`, as a user runs it), farm worker processes
 * (`npm run farm-worker`) and a real redis-server on a free port with no persistence (needs
 * `redis-server` on PATH; .ci/run installs it). The farm tools (scripts/farm-*.ts) and the
 * tests' helpers (tests/cli-helper.ts, farm-helper.ts, redis-helper.ts) share them.
 */
import { spawn, type ChildProcess } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const ENTRY = join(ROOT, 'src/cli/headless.ts');

export interface CliResult {
  code: number | null;
  signal: NodeJS.Signals | null;
  stdout: string;
  stderr: string;
}

/** A tsx entry of this checkout as a child process, its output collected. */
function startEntry(
  entry: string,
  args: readonly string[],
  env: NodeJS.ProcessEnv = process.env,
): { child: ChildProcess; done: Promise<CliResult>; stderrText: () => string } {
  const child = spawn(process.execPath, ['--import', 'tsx', entry, ...args], {
    cwd: ROOT,
    env,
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
  const done = new Promise<CliResult>((resolve, reject) => {
    child.on('error', reject);
    child.on('close', (code, signal) => resolve({ code, signal, stdout, stderr }));
  });
  return { child, done, stderrText: () => stderr };
}

/** `node --import tsx src/cli/headless.ts ...`, as a user runs it. */
export function startCli(
  args: readonly string[],
  env: NodeJS.ProcessEnv = process.env,
): { child: ChildProcess; done: Promise<CliResult>; stderrText: () => string } {
  return startEntry(ENTRY, args, env);
}

export function cli(...args: string[]): Promise<CliResult> {
  return startCli(args).done;
}

/** Another tsx entry of this checkout (`scripts/judge.ts`, `scripts/filmstrip.ts`) run to its end. */
export function runEntry(entry: string, ...args: string[]): Promise<CliResult> {
  return startEntry(join(ROOT, entry), args).done;
}

export function tempDir(): string {
  return mkdtempSync(join(tmpdir(), 'ragdoll-cli-'));
}

const WORKER_ENTRY = join(ROOT, 'src/cli/farm-worker.ts');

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
  const child = spawn(process.execPath, ['--import', 'tsx', WORKER_ENTRY, url, '--workers', String(workers)], {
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
  return startEntry(WORKER_ENTRY, args).done;
}

export interface RedisServer {
  port: number;
  url: string;
  pid: number;
  /** Stops the server (SIGKILL: like a crash; nothing is kept, persistence is off). */
  stop(): Promise<void>;
}

/** A port nobody listens on right now (bound once by the OS, then released). */
export function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const srv = createServer();
    srv.on('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const { port } = srv.address() as { port: number };
      srv.close(() => resolve(port));
    });
  });
}

export async function startRedis(opts: { port?: number; args?: string[] } = {}): Promise<RedisServer> {
  const port = opts.port ?? (await freePort());
  const child: ChildProcess = spawn(
    'redis-server',
    ['--port', String(port), '--bind', '127.0.0.1', '--save', '', '--appendonly', 'no', ...(opts.args ?? [])],
    { stdio: ['ignore', 'pipe', 'pipe'] },
  );
  let out = '';
  await new Promise<void>((resolve, reject) => {
    child.on('error', (e) =>
      reject(new Error(`cannot start redis-server (is it installed? apt-get install -y redis-server): ${e.message}`)),
    );
    child.on('exit', (code) => reject(new Error(`redis-server exited with code ${code}: ${out}`)));
    child.stdout!.setEncoding('utf8').on('data', (s: string) => {
      out += s;
      if (out.includes('Ready to accept connections')) resolve();
    });
  });
  const exited = new Promise<void>((resolve) => child.once('exit', () => resolve()));
  return {
    port,
    url: `redis://127.0.0.1:${port}`,
    pid: child.pid!,
    stop: async () => {
      if (child.exitCode === null && child.signalCode === null) process.kill(child.pid!, 'SIGKILL');
      await exited;
    },
  };
}
