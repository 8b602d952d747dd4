/** Farm worker processes for tests: `npm run farm-worker` as a child process, stopped by pid (scripts/lib/processes.ts). */
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { Worker, type Job } from 'bullmq';
import { QUEUE } from '../src/farm/protocol.ts';
import { freePort, startRedis, type RedisServer } from '../scripts/lib/processes.ts';

export { kill, startWorkerProcess, workerCli, type FarmWorkerProcess } from '../scripts/lib/processes.ts';

/**
 * A BullMQ worker in the test's own process on the farm's queue, calling itself `name` and
 * answering every job with `answer(job)`: the stand-in for a worker that lies, refuses or
 * answers malformed. Stop it with `close(true)`.
 */
export function fakeFarmWorker(port: number, name: string, concurrency: number, answer: (job: Job) => unknown): Worker {
  const w = new Worker(QUEUE, async (job) => answer(job), {
    connection: { host: '127.0.0.1', port },
    concurrency,
    name,
  });
  w.on('error', () => {});
  return w;
}

/**
 * A real redis-server speaking TLS only (its plain port off) on a free port, with a self-signed
 * certificate for localhost made by openssl in `dir` (cert.pem, key.pem): what a farm on
 * rediss:// talks to. Trust the certificate with NODE_EXTRA_CA_CERTS=<cert>.
 */
export async function startTlsRedis(dir: string): Promise<RedisServer & { cert: string }> {
  const key = join(dir, 'key.pem'),
    cert = join(dir, 'cert.pem');
  execFileSync(
    'openssl',
    [
      'req',
      '-x509',
      '-newkey',
      'rsa:2048',
      '-nodes',
      '-keyout',
      key,
      '-out',
      cert,
      '-days',
      '1',
      '-subj',
      '/CN=localhost',
      '-addext',
      'subjectAltName=DNS:localhost',
    ],
    { stdio: 'ignore' },
  );
  const port = await freePort();
  const server = await startRedis({
    port,
    args: [
      '--port',
      '0',
      '--tls-port',
      String(port),
      '--tls-cert-file',
      cert,
      '--tls-key-file',
      key,
      '--tls-auth-clients',
      'no',
    ],
  });
  return { ...server, cert };
}
