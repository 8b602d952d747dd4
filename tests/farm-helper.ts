/** Farm worker processes for tests: `npm run farm-worker` as a child process, stopped by pid (scripts/lib/processes.ts). */
import { Worker, type Job } from 'bullmq';
import { QUEUE } from '../src/farm/protocol.ts';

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
