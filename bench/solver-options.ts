/**
 * `npx tsx bench/solver-options.ts [rounds]`: what each task.solver option buys and costs.
 * Per variant of the walking and torque setups (bench/physics.ts's genomes, 10 s episodes, no
 * early stop): CPU ms per simulated second (process CPU time, not wall time, so a loaded shared
 * machine skews it less; variants interleaved round by round; median), the joint-integrity
 * figures of tests/joint-integrity.test.ts's hard episodes (per-step worst anchor gap, p99 and
 * max, cm), and for the walking setup whether the shipped walker (examples/walker.json, best)
 * still walks (fitness, gait report distance and steps). A variant is the setup's own solver
 * settings with some fields replaced.
 */
import { readFileSync } from 'node:fs';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate, FRAME_FLOATS } from '../src/sim/evaluate.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { JOINTS } from '../src/core/body/model.ts';
import { decodeGenome } from '../src/core/runfile/codec.ts';
import { jointSeparation } from '../tests/fixtures/pose-math.ts';
import { median } from './stats.ts';

let engine: Engine;

type Over = Record<string, unknown>;
const VARIANTS: Array<[string, Over]> = [
  ['as now', {}],
  ['lowerLegs, prediction 0.05', { selfContacts: 'lowerLegs', predictionDistance: 0.05 }],
  // solverIterations is the task's own field (not task.solver): `iterations` replaces it.
  [
    'lowerLegs, prediction 0.05, 2 x 4 PGS',
    { selfContacts: 'lowerLegs', predictionDistance: 0.05, iterations: 2, pgsIterations: 4 },
  ],
  [
    'lowerLegs, prediction 0.05, 2 x 4 PGS, armature 0.04',
    { selfContacts: 'lowerLegs', predictionDistance: 0.05, iterations: 2, pgsIterations: 4, distalArmature: 0.04 },
  ],
  [
    'lowerLegs, prediction 0.07, 2 x 4 PGS',
    { selfContacts: 'lowerLegs', predictionDistance: 0.07, iterations: 2, pgsIterations: 4 },
  ],
  [
    'lowerLegs, prediction 0.05, 2 x 5 PGS',
    { selfContacts: 'lowerLegs', predictionDistance: 0.05, iterations: 2, pgsIterations: 5 },
  ],
  [
    'lowerLegs, prediction 0.05, 2 x 4 PGS, motor damping 0.16',
    { selfContacts: 'lowerLegs', predictionDistance: 0.05, iterations: 2, pgsIterations: 4, motorDamping: 0.16 },
  ],
];
const SETUPS: Array<[string, object, Array<{ task: object; seeds: number[] }>]> = [
  [
    'walking (walk: balance)',
    { preset: 'walk', endOnFall: false },
    [{ task: { preset: 'walk', endOnFall: false }, seeds: [1, 2, 3] }],
  ],
  [
    'motor (reach, 0.1 s poses)',
    { preset: 'reach', encoding: { name: 'motor', holdSteps: 6 } },
    [
      { task: { preset: 'walk', endOnFall: false, encoding: { name: 'motor', holdSteps: 6 } }, seeds: [1, 2, 3] },
      { task: { preset: 'walk', endOnFall: false, encoding: { name: 'motor', holdSteps: 1 } }, seeds: [1, 2] },
    ],
  ],
  [
    'torque (reach)',
    { preset: 'reach', encoding: { name: 'torque' } },
    [{ task: { preset: 'reach', encoding: { name: 'torque' } }, seeds: [1, 2, 3] }],
  ],
];

function withSolver(task: TaskConfig, over: Over): TaskConfig {
  const { iterations, ...solver } = over;
  return {
    ...task,
    solverIterations: iterations === undefined ? task.solverIterations : Number(iterations),
    solver: { ...task.solver!, ...solver } as TaskConfig['solver'],
  };
}

function cpuMsPerSimSecond(genome: Float32Array, task: TaskConfig): number {
  const c0 = process.cpuUsage();
  const r = evaluate(genome, task, engine);
  const c = process.cpuUsage(c0);
  return (c.user + c.system) / 1000 / (r.steps / task.stepHz);
}

function gaps(episodes: Array<{ task: object; seeds: number[] }>, over: Over): { p99: number; max: number } {
  const all: number[] = [];
  for (const e of episodes) {
    const task = withSolver(resolveTask({ ...e.task, episodeSeconds: 3 }), over);
    for (const seed of e.seeds) {
      const r = evaluate(randomGenome(task, Rng.from(seed)), task, engine, { record: true });
      for (let f = 1; f < r.poses.length / FRAME_FLOATS; f++) {
        let worst = 0;
        for (const j of JOINTS) worst = Math.max(worst, jointSeparation(r.poses, f, j));
        all.push(worst);
      }
    }
  }
  all.sort((a, b) => a - b);
  return { p99: all[Math.floor(0.99 * all.length)], max: all[all.length - 1] };
}

const rounds = Number(process.argv[2] ?? 5);
engine = await loadEngine();
const walker = JSON.parse(readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8'));
const walkerGenome = decodeGenome(walker.best[0].genome);
const rng = Rng.from(1, 'bench');
for (const [label, setup, hard] of SETUPS) {
  if (process.env.ONLY && !label.startsWith(process.env.ONLY)) continue;
  const base = resolveTask({ ...setup, episodeSeconds: 10 });
  const genomes = Array.from({ length: rounds }, () => randomGenome(base, rng));
  const tasks = VARIANTS.map(([, over]) => withSolver(base, over));
  for (const t of tasks) cpuMsPerSimSecond(genomes[0], t);
  const ms: number[][] = tasks.map(() => []);
  for (let r = 0; r < rounds; r++) tasks.forEach((t, i) => ms[i].push(cpuMsPerSimSecond(genomes[r], t)));
  const rows: Record<string, Record<string, string>> = {};
  const ref = median(ms[0]);
  VARIANTS.forEach(([name, over], i) => {
    const g = gaps(hard, over);
    const row: Record<string, string> = {
      'CPU ms/sim-s': median(ms[i]).toFixed(2),
      'vs now': `${(median(ms[i]) / ref).toFixed(2)}x`,
      'gap p99 cm': (g.p99 * 100).toFixed(2),
      'gap max cm': (g.max * 100).toFixed(2),
    };
    if (label.startsWith('walking')) {
      // The run file's task as stored (resolveTask would merge today's walk preset into it).
      const t = withSolver(walker.config.task as TaskConfig, over);
      const w = evaluate(walkerGenome, t, engine);
      row['walker fitness'] = w.fitness.toFixed(3);
      row['walker gait'] = `${w.gait.distance.toFixed(2)} m, ${w.gait.steps} steps`;
    }
    rows[name] = row;
  });
  console.log(
    `\n${label}: ${rounds} interleaved rounds; solver as now: ${JSON.stringify(base.solver)}, ${base.solverIterations} iterations`,
  );
  console.table(rows);
}
