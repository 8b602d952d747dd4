/**
 * Pool throughput: episodes per second in-process, on 1 worker and on 2, after warm-up; the
 * scaling ratio (2 workers / 1) and the pool's overhead (1 worker vs in-process on the same
 * genomes). Medians of a few repeats: the machine is shared, so single timings are noisy.
 * Targets: overhead <= 10%, 2 workers >= 1.8x one worker.
 */
import { availableParallelism, loadavg } from 'node:os';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool } from '../src/workers/node-pool.ts';

let engine: Engine;

export interface PoolBench {
  genomes: number;
  episodeSeconds: number;
  repeats: number;
  /** Episodes per second (medians). */
  inProcess: number;
  oneWorker: number;
  twoWorkers: number;
  /** twoWorkers / oneWorker. */
  scaling: number;
  /** oneWorker time / inProcess time - 1 (0.05 = 5% slower through the pool). */
  overhead: number;
  /** 1-minute load average before the bench started, and the core count: context for the figures. */
  load: number;
  cores: number;
  /**
   * The same from process CPU time (all threads) instead of wall time: less sensitive to other
   * load on a shared machine, and it counts the pool's own work (packing, messages, waking up).
   */
  cpuOverhead: number;
  /**
   * CPU time / wall time while 2 workers ran: about 2 when both really ran at once. Below that,
   * the OS gave this process less than two cores (other load), which caps `scaling`.
   */
  twoWorkersCores: number;
}

const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

export async function benchPool(
  opts: { genomes?: number; repeats?: number; task?: TaskConfig; print?: (s: string) => void } = {},
): Promise<PoolBench> {
  const load = loadavg()[0];
  const task = opts.task ?? resolveTask({ encoding: { name: 'torque' } });
  const n = opts.genomes ?? 16;
  const repeats = opts.repeats ?? 3;
  const print = opts.print ?? ((s: string) => console.log(s));
  const rng = Rng.from(1, 'bench-pool');
  const genomes = Array.from({ length: n }, () => randomGenome(task, rng));

  engine = await loadEngine();
  evaluate(genomes[0], task, engine); // warm the in-process JIT too
  const one = createNodePool(1);
  const two = createNodePool(2);
  const times = { inProcess: [] as number[], oneWorker: [] as number[], twoWorkers: [] as number[] };
  const cpu = { inProcess: [] as number[], oneWorker: [] as number[], twoWorkers: [] as number[] };
  const cpuMs = (since: NodeJS.CpuUsage) => {
    const u = process.cpuUsage(since);
    return (u.user + u.system) / 1000;
  };
  try {
    await Promise.all([one.warmUp(), two.warmUp()]);
    // Warm-up pass: JIT inside the workers, first-use allocations.
    await one.evaluate(task, genomes.slice(0, 2));
    await two.evaluate(task, genomes.slice(0, 4));
    for (let r = 0; r < repeats; r++) {
      let t = performance.now();
      let c = process.cpuUsage();
      for (const g of genomes) evaluate(g, task, engine);
      times.inProcess.push(performance.now() - t);
      cpu.inProcess.push(cpuMs(c));
      t = performance.now();
      c = process.cpuUsage();
      await one.evaluate(task, genomes);
      times.oneWorker.push(performance.now() - t);
      cpu.oneWorker.push(cpuMs(c));
      t = performance.now();
      c = process.cpuUsage();
      await two.evaluate(task, genomes);
      times.twoWorkers.push(performance.now() - t);
      cpu.twoWorkers.push(cpuMs(c));
    }
  } finally {
    await one.close();
    await two.close();
  }
  const eps = (ms: number[]) => n / (median(ms) / 1000);
  const res: PoolBench = {
    genomes: n,
    episodeSeconds: task.episodeSeconds,
    repeats,
    inProcess: eps(times.inProcess),
    oneWorker: eps(times.oneWorker),
    twoWorkers: eps(times.twoWorkers),
    scaling: median(times.oneWorker) / median(times.twoWorkers),
    overhead: median(times.oneWorker) / median(times.inProcess) - 1,
    cpuOverhead: median(cpu.oneWorker) / median(cpu.inProcess) - 1,
    twoWorkersCores: median(cpu.twoWorkers.map((c, k) => c / times.twoWorkers[k])),
    load,
    cores: availableParallelism(),
  };
  print(
    `pool: ${n} episodes of ${task.episodeSeconds} s (${task.preset}, ${task.encoding.name}), median of ${repeats}; load average before: ${res.load.toFixed(1)} on ${res.cores} cores`,
  );
  if (res.load > 0.5)
    print('  (other processes compete for the cores: wall-clock figures, the scaling above all, are unreliable now)');
  print(`  ${'in-process'.padEnd(12)} ${res.inProcess.toFixed(2).padStart(7)} episodes/s`);
  print(
    `  ${'1 worker'.padEnd(12)} ${res.oneWorker.toFixed(2).padStart(7)} episodes/s   overhead ${(res.overhead * 100).toFixed(1)}% wall, ${(res.cpuOverhead * 100).toFixed(1)}% CPU (target <= 10%)`,
  );
  print(
    `  ${'2 workers'.padEnd(12)} ${res.twoWorkers.toFixed(2).padStart(7)} episodes/s   scaling ${res.scaling.toFixed(2)}x (target >= 1.8x), ${res.twoWorkersCores.toFixed(2)} cores busy`,
  );
  return res;
}
