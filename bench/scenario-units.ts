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
import { loadavg } from 'node:os';
import { initialPopulation } from '../src/core/search/ga/breed.ts';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { hashString } from '../src/core/util/hash.ts';
import { canonicalJson } from '../src/farm/protocol.ts';
import { createNodePool } from '../src/workers/node-pool.ts';

const [n = 8, repeats = 3, seed = 1] = process.argv.slice(2).map(Number);
const config = resolveRunConfig({ task: { preset: 'robust-walk' } });
const task = config.task;
const genomes = initialPopulation(config, seed).slice(0, n).map((c) => c.genome);
const whole = createNodePool(2, { units: false });
const units = createNodePool(2);
const load = loadavg()[0];
try {
  await Promise.all([whole.warmUp(), units.warmUp()]);
  const times: Record<'whole' | 'units', number[]> = { whole: [], units: [] };
  let reference: string | null = null;
  let simulated = 0, passed = 0;
  for (let r = 0; r < repeats; r++) {
    for (const [name, pool] of [['whole', whole], ['units', units]] as const) {
      const t0 = performance.now();
      const out = await pool.evaluate(task, genomes);
      times[name].push((performance.now() - t0) / 1000);
      const h = hashString(canonicalJson(out.map((x) => ({ f: x.fitness, t: x.terms, h: x.stateHash, s: x.steps, sc: x.scenarios }))));
      if (reference !== null && h !== reference) throw new Error(`the ${name} run's results differ from the first run's`);
      reference = h;
      simulated = out.reduce((s, x) => s + x.steps, 0) / task.stepHz;
      passed = out.filter((x) => !x.scenarios!.slice(1).some((s) => s.skipped)).length;
    }
  }
  const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  const fmt = (xs: number[]) => xs.map((x) => x.toFixed(1)).join(', ');
  console.log(`robust-walk generation 0 (seed ${seed}), ${n} candidates (${passed} past the gate, ${simulated.toFixed(0)} simulated s in all), 2 workers, load ${load.toFixed(1)} at the start`);
  console.log(`  whole candidates: ${fmt(times.whole)} s (median ${median(times.whole).toFixed(1)})`);
  console.log(`  scenario units:   ${fmt(times.units)} s (median ${median(times.units).toFixed(1)})`);
  console.log(`  results identical (hash ${reference}); units / whole = ${(median(times.units) / median(times.whole)).toFixed(2)}`);
} finally {
  await Promise.all([whole.close(), units.close()]);
}
