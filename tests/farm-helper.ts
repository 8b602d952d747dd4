/** Farm worker processes for tests: `npm run farm-worker` as a child process, stopped by pid (scripts/lib/processes.ts). */
export { kill, startWorkerProcess, workerCli, type FarmWorkerProcess } from '../scripts/lib/processes.ts';
