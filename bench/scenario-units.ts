/**
 * A scenario task's generation on 2 workers, scheduled whole (one candidate, all its scenarios,
 * on one worker) and as (candidate, scenario) units (the pool's default): wall time of the same
 * genomes, runs interleaved (whole, units, whole, units, ...) so that load on the shared machine
 * hits both alike. The genomes: the first `n` candidates of the robust-walk preset's generation 0
 * (its GA starts near a walker, so some pass the gate and walk 70 simulated seconds, others do
 * not). The results of both are checked to be identical before any time is reported.
 *
 *   npx tsx bench/scenario-units.ts [candidates=8] [repeats=3] [seed=1]
 */
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { initialPopulation } from '../src/core/search/ga/breed.ts';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { hashString } from '../src/core/util/hash.ts';
import { canonicalJson } from '../src/farm/protocol.ts';
import { createNodePool, spawnNodeWorker } from '../src/workers/node-pool.ts';
import type { WorkerHandle } from '../src/workers/pool.ts';

const [n = 8, repeats = 3, seed = 1] = process.argv.slice(2, 5).map(Number);
const from = process.argv[5] ?? 'gen0';
if (from !== 'gen0' && from !== 'walker')
  throw new Error(`bench/scenario-units.ts: the 4th argument is gen0 or walker (got ${from})`);
const walker = (
  JSON.parse(readFileSync(new URL('../examples/robust-walker.json', import.meta.url), 'utf8')) as {
    best: { genome: string }[];
  }
).best.at(-1)!.genome;
const config = resolveRunConfig({
  task: { preset: 'robust-walk' },
  ...(from === 'walker' ? { ga: { init: { genome: walker, spread: 0.02 } } } : {}),
});
const task = config.task;
const genomes = initialPopulation(config, seed)
  .slice(0, n)
  .map((c) => c.genome);
/** Simulated steps each worker returned in the current run (from the results it sends back). */
let busy: number[] = [];
/** A worker whose answers are counted into `busy` (a slot index per spawn, in spawn order of the pool). */
function counted(): () => WorkerHandle {
  let next = 0;
  return () => {
    const h = spawnNodeWorker(),
      slot = next++ % 2,
      ep = h.endpoint;
    const on = ep.addEventListener.bind(ep);
    ep.addEventListener = (type: string, listener: EventListenerOrEventListenerObject) =>
      on(type, (ev: Event) => {
        const v = (ev as MessageEvent).data?.value;
        if (Array.isArray(v)) for (const r of v) if (typeof r?.steps === 'number') busy[slot] += r.steps;
        (typeof listener === 'function' ? listener : listener.handleEvent.bind(listener))(ev);
      });
    return h;
  };
}
const whole = createNodePool(2, { units: false, spawn: counted() });
const units = createNodePool(2, { spawn: counted() });
const load = loadavg()[0];
try {
  await Promise.all([whole.warmUp(), units.warmUp()]);
  const times: Record<'whole' | 'units', number[]> = { whole: [], units: [] };
  const share: Record<'whole' | 'units', number> = { whole: 0, units: 0 };
  let reference: string | null = null;
  let simulated = 0,
    passed = 0;
  for (let r = 0; r < repeats; r++) {
    for (const [name, pool] of [
      ['whole', whole],
      ['units', units],
    ] as const) {
      busy = [0, 0];
      const t0 = performance.now();
      const out = await pool.evaluate(task, genomes);
      times[name].push((performance.now() - t0) / 1000);
      share[name] = Math.max(...busy) / task.stepHz;
      const h = hashString(
        canonicalJson(out.map((x) => ({ f: x.fitness, t: x.terms, h: x.stateHash, s: x.steps, sc: x.scenarios }))),
      );
      if (reference !== null && h !== reference)
        throw new Error(`the ${name} run's results differ from the first run's`);
      reference = h;
      simulated = out.reduce((s, x) => s + x.steps, 0) / task.stepHz;
      passed = out.filter((x) => !x.scenarios!.slice(1).some((s) => s.skipped)).length;
    }
  }
  const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  const fmt = (xs: number[]) => xs.map((x) => x.toFixed(1)).join(', ');
  console.log(
    `robust-walk ${from === 'walker' ? 'generation around examples/robust-walker.json' : 'generation 0'} (seed ${seed}), ${n} candidates (${passed} past the gate, ${simulated.toFixed(0)} simulated s in all), 2 workers, load ${load.toFixed(1)} at the start`,
  );
  console.log(
    `  whole candidates: ${fmt(times.whole)} s (median ${median(times.whole).toFixed(1)}); busiest worker ${share.whole.toFixed(0)} simulated s`,
  );
  console.log(
    `  scenario units:   ${fmt(times.units)} s (median ${median(times.units).toFixed(1)}); busiest worker ${share.units.toFixed(0)} simulated s`,
  );
  console.log(
    `  results identical (hash ${reference}); units / whole = ${(median(times.units) / median(times.whole)).toFixed(2)}`,
  );
} finally {
  await Promise.all([whole.close(), units.close()]);
}
