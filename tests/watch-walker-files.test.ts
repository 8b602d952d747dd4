// "Watch a walker" reads its two shipped files once per page, ahead of the click
// (src/app/runs/watch-walker.ts), and the page starts its simulation workers while idle
// (src/app/browser-pool.ts) and runs the walker's first second once (warmEngine). Real files from examples/ and src/app/runs/assets/; only the
// network is stood in for.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { knownMotion, loadWalkerRun, WalkerFiles, warmEngine, WARM_SECONDS } from '../src/app/runs/watch-walker.ts';
import { warmWhenIdle } from '../src/app/browser-pool.ts';
import { decodeGenome } from '../src/core/runfile/index.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import type { Evaluator } from '../src/workers/evaluator.ts';

const walkerText = readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8');
const poses = readFileSync(new URL('../src/app/runs/assets/walker-poses.bin', import.meta.url));
const walker = JSON.parse(walkerText) as { best: Array<{ generation: number; candidate: number }> };

/** A fetch that serves the two shipped files by their address, counting requests; `broken` answers 503. */
function server() {
  const asked: string[] = [];
  let broken = true;
  const fetchFn = (async (input: string | URL | Request) => {
    const url = String(input);
    asked.push(url);
    if (broken) return new Response('unavailable', { status: 503, statusText: 'Service Unavailable' });
    if (url.includes('walker-poses')) return new Response(poses);
    if (url.includes('walker')) return new Response(walkerText);
    return new Response('not found', { status: 404 });
  }) as typeof fetch;
  return {
    fetchFn,
    asked,
    heal: () => {
      broken = false;
    },
  };
}

describe('WalkerFiles', () => {
  it('forgets a failed fetch, then fetches each file once and hands every later click the same reading', async () => {
    const s = server();
    const files = new WalkerFiles(s.fetchFn);
    const failed = files.get();
    await expect(failed.run).rejects.toThrow(/HTTP 503/);
    expect(await failed.motion).toBeNull();
    expect(s.asked).toHaveLength(2);

    s.heal();
    const first = files.get();
    expect(first).not.toBe(failed);
    const [w, m] = await Promise.all([first.run, first.motion]);
    expect(s.asked).toHaveLength(4);
    expect([w.generation, w.candidate]).toEqual([walker.best[0].generation, walker.best[0].candidate]);
    // The shipped motion is the run's best candidate's (its task and recorded hash): it plays at once.
    expect(m).not.toBeNull();
    expect(knownMotion(w, m)?.poses.byteLength).toBe(poses.byteLength);

    const again = files.get();
    expect(again).toBe(first);
    expect(await again.run).toBe(w);
    expect(s.asked).toHaveLength(4);
  });
});

describe('warmWhenIdle', () => {
  it('starts the workers from the idle callback, not before, and keeps a failed start quiet', async () => {
    let idle: (() => void) | null = null;
    const calls: string[] = [];
    const win = {
      requestIdleCallback: (cb: () => void) => {
        idle = cb;
        return 1;
      },
      setTimeout: () => {
        throw new Error('setTimeout used although requestIdleCallback exists');
      },
    };
    const pool = {
      warmUp: async () => {
        calls.push('warmUp');
        throw new Error('no engine here');
      },
    };
    warmWhenIdle(pool, win as never);
    expect(calls).toEqual([]);
    expect(idle).not.toBeNull();
    idle!();
    expect(calls).toEqual(['warmUp']);
    // The rejection is handled (an unhandled one would fail this run).
    await new Promise((r) => setTimeout(r, 0));
  });

  it('falls back to a timer where there is no requestIdleCallback', () => {
    const calls: string[] = [];
    let timer: (() => void) | null = null;
    warmWhenIdle(
      {
        warmUp: async () => {
          calls.push('warmUp');
          return [];
        },
      },
      {
        setTimeout: ((cb: () => void) => {
          timer = cb;
          return 1;
        }) as never,
      },
    );
    expect(calls).toEqual([]);
    timer!();
    expect(calls).toEqual(['warmUp']);
  });
});

describe('warmEngine', () => {
  it("simulates the walker's best for its first second on the walker's engine, and the check that follows on that worker gives the recorded bits", async () => {
    const s = server();
    s.heal();
    const w = await loadWalkerRun(s.fetchFn);
    const best = w.run.best[0];
    const real = createNodePool(1);
    const asked: Array<{ seconds: number; genome: Float32Array; engine?: string }> = [];
    const spy = {
      get size() {
        return real.size;
      },
      evaluate: (task, genomes, opts) => {
        asked.push({ seconds: task.episodeSeconds, genome: genomes[0], engine: opts?.engine });
        return real.evaluate(task, genomes, opts as never);
      },
    } as Evaluator;
    try {
      await warmEngine(spy, w);
      expect(asked).toHaveLength(1);
      expect(asked[0].seconds).toBe(WARM_SECONDS);
      expect(asked[0].seconds).toBeLessThan(w.run.config.task.episodeSeconds);
      expect(Array.from(asked[0].genome)).toEqual(Array.from(decodeGenome(best.genome)));
      expect(asked[0].engine).toBe(w.run.engine);
      // The warmed worker's full episode is the run's record, bit for bit.
      const [r] = await real.evaluate(w.run.config.task, [decodeGenome(best.genome)], { engine: w.run.engine });
      expect([r.fitness, r.stateHash]).toEqual([
        w.run.generations[best.generation].fitness[best.candidate],
        w.run.generations[best.generation].stateHash[best.candidate],
      ]);
    } finally {
      await real.close();
    }
  });
});
