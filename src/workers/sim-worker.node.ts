/**
 * Node worker_threads entry: exposes the simulation service over comlink's Node adapter.
 * Spawn it through node-pool.ts, which also takes care of loading TypeScript in the worker.
 */
import { parentPort } from 'node:worker_threads';
import { expose } from 'comlink';
import nodeEndpoint from 'comlink/dist/esm/node-adapter.mjs';
import { createSimService } from './sim-service.ts';

if (!parentPort) throw new Error('sim-worker.node.ts must be started as a worker thread');
expose(createSimService(), nodeEndpoint(parentPort));
