/**
 * Browser module-worker entry for play mode (workers/play-service.ts). Start it with
 *   new Worker(new URL('../../workers/play-worker.browser.ts', import.meta.url), { type: 'module' })
 * No node: imports may reach this file.
 */
import { expose } from 'comlink';
import { createPlayService } from './play-service.ts';

expose(createPlayService());
