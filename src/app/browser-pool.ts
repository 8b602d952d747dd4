/**
 * The simulation pool of the page: SimPool with Web Workers. Each worker is an ES module worker
 * (it imports Rapier with its WASM inlined); Vite bundles it from the `new URL(...)` below.
 * The page has one pool for the evolution, the live view and replays (each call cancels on its
 * own and says its priority); its workers start when the page is idle (warmWhenIdle) or on first
 * use, and stop when idle.
 */
import type { TaskConfig } from '../core/task.ts';
import type { EvalResult } from '../sim/evaluate.ts';
import { SimPool, type WorkerHandle } from '../workers/pool.ts';

export function spawnBrowserWorker(): WorkerHandle {
  const worker = new Worker(new URL('../workers/sim-worker.browser.ts', import.meta.url), {
    type: 'module',
    name: 'ragdoll-sim',
  });
  let crashed: ((err: Error) => void) | null = null;
  let terminated = false;
  const report = (err: Error) => {
    if (terminated || !crashed) return;
    const cb = crashed;
    crashed = null; // once
    cb(err);
  };
  worker.addEventListener('error', (e) => {
    // Handled here (the pool replaces the worker and retries): keep it off the console as an uncaught error.
    e.preventDefault();
    report(new Error(`simulation worker failed: ${e.message || 'error while loading or running the worker'}`));
  });
  worker.addEventListener('messageerror', () =>
    report(new Error('simulation worker sent a message that could not be read')),
  );
  return {
    endpoint: worker,
    terminate() {
      terminated = true;
      worker.terminate();
    },
    onCrash(cb) {
      crashed = cb;
    },
  };
}

export function createBrowserPool(size: number, engine?: string): SimPool {
  return new SimPool({ size, spawn: spawnBrowserWorker, engine });
}

/**
 * Starts the pool's workers and their engine once the page has settled (an idle moment, or 2 s at
 * the latest), so the first replay or run does not wait for them: a module worker that compiles
 * Rapier's WASM takes 2-3 s on a loaded 2-core machine, most of "Watch a walker"'s verdict time on
 * a fresh page. They stop again when left idle (SimPool's idleMs). A failure here is left to the
 * first real call, which reports it where the person sees it.
 */
export function warmWhenIdle(
  pool: Pick<SimPool, 'warmUp'>,
  win: Pick<Window, 'setTimeout'> & Partial<Pick<Window, 'requestIdleCallback'>> = window,
): void {
  // The marks let the page's timings (bench/page.ts) say whether a click waited for the workers.
  const warm = () => {
    performance.mark('ragdoll:workers-warming');
    pool.warmUp().then(
      () => performance.mark('ragdoll:workers-ready'),
      () => {},
    );
  };
  if (win.requestIdleCallback) win.requestIdleCallback(warm, { timeout: 2000 });
  else win.setTimeout(warm, 500);
}

export interface WorkerEvaluation {
  /** The engine id every worker reported. */
  engines: string[];
  /** Per item, in order. */
  results: EvalResult[];
  /** Wall time of each pass over the items (ms), after the workers started. */
  passMs: number[];
}

/**
 * Evaluates (task, genome) items `passes` times on a fresh pool of this page's workers with an
 * engine build: what the browser benchmark times and the cross-engine test compares with Node
 * (window.__ragdoll.evaluateInWorkers). Items with equal tasks go to the pool as one call, so it
 * batches them as it does a generation. Genomes come as plain arrays (exact: every float32 is a
 * double).
 */
export async function evaluateInWorkers(
  items: Array<{ task: TaskConfig; genome: number[] }>,
  opts: { workers: number; engine?: string; passes?: number },
): Promise<WorkerEvaluation> {
  const groups = new Map<string, { task: TaskConfig; at: number[]; genomes: Float32Array[] }>();
  items.forEach((it, i) => {
    const key = JSON.stringify(it.task);
    let g = groups.get(key);
    if (!g) groups.set(key, (g = { task: it.task, at: [], genomes: [] }));
    g.at.push(i);
    g.genomes.push(Float32Array.from(it.genome));
  });
  const pool = createBrowserPool(opts.workers, opts.engine);
  try {
    const engines = await pool.warmUp();
    const passMs: number[] = [];
    const results: EvalResult[] = new Array(items.length);
    for (let p = 0; p < (opts.passes ?? 1); p++) {
      const t0 = performance.now();
      await Promise.all(
        [...groups.values()].map(async (g) => {
          const out = await pool.evaluate(g.task, g.genomes);
          out.forEach((r, k) => {
            results[g.at[k]] = r;
          });
        }),
      );
      passMs.push(performance.now() - t0);
    }
    return { engines, results, passMs };
  } finally {
    await pool.close();
  }
}
