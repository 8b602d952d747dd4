/**
 * What the page starts before its own modules run: main.ts imports this first, so its body runs
 * before those of the page's parts (three.js, the views, the form), which take seconds on a
 * loaded machine. The page's pool is made here, and a page opened by a walker or run link starts
 * that link's episode on it at once (share/early-link.ts): the worker's start and the episode
 * then overlap the rest of the page's start instead of following it.
 */
import { createBrowserPool } from './browser-pool.ts';
import { defaultWorkers } from './model/form-model.ts';
import { startEarlyLink } from './share/early-link.ts';

export const workers = defaultWorkers(navigator.hardwareConcurrency);
export const pool = createBrowserPool(workers);
export const early = startEarlyLink(location.search, location.href, pool, workers);
