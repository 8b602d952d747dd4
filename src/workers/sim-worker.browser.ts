/**
 * Browser module-worker entry: exposes the simulation service on the worker's global scope.
 * Start it with
 *   new Worker(new URL('../workers/sim-worker.browser.ts', import.meta.url), { type: 'module' })
 * so Vite bundles it. No node: imports may reach this file.
 */
import { expose } from 'comlink';
import { createSimService } from './sim-service.ts';

expose(createSimService());
