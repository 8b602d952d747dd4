/**
 * `npm run judge -- <run file> [--generation g --candidate i] [--push-seeds 101,102,103] [--bump-seed 7]`:
 * judges one candidate (default: the run's best) the way the robust-walking targets read, on
 * episodes it was not scored on: the run's own task with its scenarios removed, the target 100 m
 * straight ahead (never reached), episodes ending at a fall, and
 *   flat    30 s on flat ground (+ the judging second): upright, speed >= 0.9 m/s, >= 40 steps,
 *           < 10 % flight, mean torso pitch within 10 degrees;
 *   pushed  30 s with 4 pushes of 250 N for 0.2 s to the pelvis, from directions and at times
 *           (3-27 s) drawn from each push seed: upright;
 *   uphill  20 s up a 5 degree slope: upright;
 *   bumps   20 s over 3 cm bumps (another heights seed than the preset's): upright.
 * Prints a line per episode and a verdict; exit 0 when every episode passes, 1 otherwise.
 */
import { readFileSync } from 'node:fs';
import { decodeGenome, parseRunFile, rebuildGenome } from '../src/core/runfile/index.ts';
import { formatGaitReport } from '../src/core/fitness/gait-report.ts';
import { emptyGaitQuality, formatGaitQuality } from '../src/core/fitness/gait-quality.ts';
import { resolvePushes } from '../src/core/scenario/pushes.ts';
import { parseTask, type TaskConfig } from '../src/core/task.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { initPhysics } from '../src/sim/rapier.ts';

interface Args { file: string; generation: number | null; candidate: number | null; pushSeeds: number[]; bumpSeed: number }

function args(argv: string[]): Args {
  const a: Args = { file: '', generation: null, candidate: null, pushSeeds: [101, 102, 103], bumpSeed: 7 };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const val = () => { const v = argv[++i]; if (v === undefined) throw new Error(`${k} needs a value`); return v; };
    if (k === '--generation') a.generation = Number(val());
    else if (k === '--candidate') a.candidate = Number(val());
    else if (k === '--push-seeds') a.pushSeeds = val().split(',').map(Number);
    else if (k === '--bump-seed') a.bumpSeed = Number(val());
    else if (k.startsWith('--')) throw new Error(`unknown flag ${k}`);
    else if (!a.file) a.file = k;
    else throw new Error(`unexpected argument ${k}`);
  }
  if (!a.file) throw new Error('usage: npm run judge -- <run file> [--generation g --candidate i] [--push-seeds 101,102,103] [--bump-seed 7]');
  if (a.pushSeeds.some((s) => !Number.isInteger(s) || s < 0)) throw new Error('--push-seeds: whole numbers >= 0, comma-separated');
  return a;
}

/** The run's task as one plain episode, the target far ahead along the start's +x. */
export function judgeTask(base: TaskConfig, over: Partial<TaskConfig>): TaskConfig {
  const { scenarios: _s, aggregate: _a, scenarioGate: _g, waypoints: _w, pushes: _p, ground: _gr, ...rest } = base;
  const enc = { ...rest.encoding };
  // Standing needs a flag nearby; walking on for ever does not.
  delete enc.standRadius;
  return parseTask({
    ...rest, encoding: enc, endOnFall: true,
    target: { x: base.start.x + 100, z: base.start.z, radius: 0.5 },
    fitness: { terms: [{ term: 'robustWalk', weight: 1, speed: 1.2, torsoDegrees: 10 }] },
    ...over,
  });
}

async function main(): Promise<void> {
  const a = args(process.argv.slice(2));
  const run = parseRunFile(readFileSync(a.file, 'utf8'), a.file);
  const genome = a.generation !== null && a.candidate !== null ? rebuildGenome(run, a.generation, a.candidate) : decodeGenome(run.best[0].genome);
  await initPhysics(run.engine);
  const base = run.config.task;
  const episodes: Array<{ name: string; task: TaskConfig; seconds: number; walkGoals: boolean }> = [
    { name: 'flat', task: judgeTask(base, { episodeSeconds: 30 }), seconds: 30, walkGoals: true },
    ...a.pushSeeds.map((seed) => ({ name: `pushed (seed ${seed})`, task: judgeTask(base, { episodeSeconds: 30, pushes: { seed, count: 4, newtons: 250, seconds: 0.2, parts: ['pelvis'], from: 3, to: 27 } }), seconds: 30, walkGoals: false })),
    { name: 'uphill 5°', task: judgeTask(base, { episodeSeconds: 20, ground: { kind: 'slope', degrees: 5 } }), seconds: 20, walkGoals: false },
    { name: `bumps 3 cm (seed ${a.bumpSeed})`, task: judgeTask(base, { episodeSeconds: 20, ground: { kind: 'bumps', amplitude: 0.03, wavelength: 0.8, seed: a.bumpSeed } }), seconds: 20, walkGoals: false },
  ];
  let pass = true;
  for (const e of episodes) {
    const r = evaluate(genome, e.task);
    const q = r.quality ?? emptyGaitQuality();
    const problems: string[] = [];
    if (!r.gait.upright) problems.push(`fell at ${(r.gait.fallSeconds ?? r.gait.seconds).toFixed(1)} s`);
    if (e.walkGoals) {
      if (q.speed < 0.9) problems.push(`speed ${q.speed.toFixed(2)} < 0.9 m/s`);
      if (r.gait.steps < 40) problems.push(`${r.gait.steps} < 40 steps`);
      if (r.gait.flight >= 0.1) problems.push(`flight ${(r.gait.flight * 100).toFixed(1)} % >= 10 %`);
      if (Math.abs(q.torsoPitchMean) > 10) problems.push(`torso ${q.torsoPitchMean.toFixed(1)}° > 10°`);
    }
    const pushes = e.task.pushes ? ` pushes at ${resolvePushes(e.task.pushes).map((p) => `${p.at.toFixed(1)} s`).join(', ')};` : '';
    console.log(`${problems.length ? 'FAIL' : 'pass'}  ${e.name.padEnd(22)} ${formatGaitReport(r.gait)}; ${formatGaitQuality(q)};${pushes}${problems.length ? ` — ${problems.join(', ')}` : ''}`);
    if (problems.length) pass = false;
  }
  console.log(pass ? 'verdict: meets every robust-walking target' : 'verdict: misses at least one target');
  process.exitCode = pass ? 0 : 1;
}

main().catch((e: unknown) => {
  console.error(`error: ${e instanceof Error ? e.message : String(e)}`);
  process.exitCode = 2;
});
