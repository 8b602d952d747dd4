/**
 * What checking the farm's workers costs: the same farm run (two real farm worker processes on
 * a real redis-server, started here and stopped by pid) with `--verify-share 0` and with the
 * default share, in alternating pairs; prints each pair's wall times, the re-simulations the
 * checked run did and their physics steps against the run's (exact: step counts do not depend
 * on the machine's load), split into the kept results (computed from the finished file with the
 * coordinator's own rule, trust.ts keptResults) and the rest (the random share and the young-run
 * rule), and the median wall-time overhead. Listed in docs/farm.md; quote wall times with the
 * machine's load. Not part of the test suite.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { loadavg } from 'node:os';
import { parseRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { keptResults } from '../src/farm/trust.ts';
import { episodePlan } from '../src/farm/job-layout.ts';
import { mergeBest } from '../src/core/runfile/best.ts';
import { rebuildGeneration } from '../src/core/runfile/rebuild.ts';
import { cli, kill, startRedis, startWorkerProcess, tempDir } from './lib/processes.ts';

const USAGE = `usage: npx tsx scripts/farm-verify-cost.ts [pairs=3] [generations=8] [population=32]
         [--task <preset>] [--seed <n>] [--share <x>] [--checked-only]

Runs the same farm run unchecked (--verify-share 0) and checked (the default share, or
--share x), pairs times, alternating, on a redis-server and two farm worker processes it starts
itself; prints each pair's wall times, the checked run's re-simulated results and steps (kept
results and the rest apart) as a share of the run's simulated steps, and the median wall-time
overhead of the check. Without --task: the torque encoding, 2 s episodes; with it, that task
preset (walk, robust-walk, ...) at the population and generations given. --seed: the first
pair's seed (default 500; pair i uses seed + i). --checked-only: no unchecked runs (the step
figures are exact without them; only the wall-time overhead needs them).`;

const argv = process.argv.slice(2);
if (argv.includes('--help') || argv.includes('-h')) {
  console.log(USAGE);
  process.exit(0);
}
const fail = (message: string): never => {
  console.error(`error: ${message}\n${USAGE}`);
  process.exit(2);
};
const flags = new Map<string, string>();
const positional: string[] = [];
for (let i = 0; i < argv.length; i++) {
  const a = argv[i];
  if (a === '--checked-only') flags.set(a, '');
  else if (a === '--task' || a === '--seed' || a === '--share') {
    if (argv[i + 1] === undefined) fail(`${a} needs a value`);
    flags.set(a, argv[++i]);
  } else if (a.startsWith('-')) fail(`unknown flag ${a}`);
  else positional.push(a);
}
const whole = (text: string | undefined, fallback: number, what: string, least = 1): number => {
  const v = Number(text ?? fallback);
  if (!Number.isInteger(v) || v < least) fail(`${what} must be a whole number >= ${least}, got "${text}"`);
  return v;
};
const pairs = whole(positional[0], 3, 'pairs');
const generations = String(whole(positional[1], 8, 'generations'));
const population = String(whole(positional[2], 32, 'population'));
const firstSeed = whole(flags.get('--seed'), 500, '--seed', 0);
const share = flags.get('--share');
if (share !== undefined && !(Number(share) > 0 && Number(share) <= 1))
  fail(`--share must be in (0, 1], got "${share}"`);
const task = flags.get('--task');
const RUN = [
  ...(task ? ['--task', task] : ['--encoding', 'torque', '--episode-seconds', '2']),
  '--population',
  population,
  '--generations',
  generations,
  '--quiet',
];

/**
 * The kept results of every generation of a finished run (as the coordinator chose them) and
 * their steps. With scenarios a candidate is several results (its episodes: the first scenario,
 * and every later one if it passed the gate), each checked: `results` counts episodes.
 */
function keptCost(run: RunFile): {
  candidates: number;
  results: number;
  steps: number;
  simulated: number;
  episodes: number;
} {
  const replay: RunFile = { ...run, generations: [], best: [] };
  const plan = episodePlan(run.config.task);
  const first = run.config.task.scenarios?.[0]?.name;
  let candidates = 0,
    results = 0,
    steps = 0,
    simulated = 0,
    episodes = 0;
  run.generations.forEach((g, k) => {
    const todo = g.fitness.flatMap((_, i) => (g.elite[i] ? [] : [i]));
    const kept = keptResults(
      replay,
      k,
      todo.map((i) => g.fitness[i]),
    );
    const units = (i: number) => (first === undefined ? 1 : 1 + plan.later(g.scenarioFitness![first][i]).length);
    candidates += kept.length;
    for (const j of kept) {
      steps += g.steps![todo[j]];
      results += units(todo[j]);
    }
    for (const i of todo) simulated += g.steps![i];
    for (const i of todo) episodes += units(i);
    replay.generations.push(g);
    replay.best = mergeBest(
      replay.best,
      g,
      rebuildGeneration(run, k).map((c) => c.genome),
    );
  });
  return { candidates, results, steps, simulated, episodes };
}

const pct = (a: number, b: number) => `${((100 * a) / Math.max(b, 1)).toFixed(1)} %`;
const dir = tempDir();
const redis = await startRedis();
const workers = [await startWorkerProcess(redis.url, 1), await startWorkerProcess(redis.url, 1)];
const overheads: number[] = [];
try {
  for (let i = 0; i < pairs; i++) {
    const seed = String(firstSeed + i);
    const times: number[] = [];
    let line = '';
    for (const mode of flags.has('--checked-only') ? ['checked'] : ['0', 'checked']) {
      const file = join(dir, `${mode}-${i}.json`);
      const t = performance.now();
      const r = await cli(
        ...RUN,
        '--seed',
        seed,
        '--farm',
        redis.url,
        ...(mode === 'checked' ? (share ? ['--verify-share', share] : []) : ['--verify-share', mode]),
        '--out',
        file,
      );
      times.push((performance.now() - t) / 1000);
      if (r.code !== 0) throw new Error(`run failed (${r.code}): ${r.stderr}`);
      if (mode !== 'checked') continue;
      const m = /^checks: (\d+) results re-simulated here \(([\d.]+) %/m.exec(r.stdout);
      if (!m) throw new Error(`no checks line in: ${r.stdout}`);
      const run = parseRunFile(readFileSync(file, 'utf8'), file);
      const k = keptCost(run);
      const total = Number(m[1]);
      // The summary's share, back in steps (its one decimal is all the summary says).
      const checkedSteps = Math.round((Number(m[2]) / 100) * k.simulated);
      line =
        `seed ${seed}: ${run.generations.length} generations, ${k.episodes} episodes simulated (${k.simulated} steps); ` +
        `checks ${total} results, ${m[2]} %: kept ${k.results}${k.results !== k.candidates ? ` (episodes of ${k.candidates} candidates)` : ''} (${k.steps} steps, ${pct(k.steps, k.simulated)}), ` +
        `the rest ${total - k.results} (~${Math.max(0, checkedSteps - k.steps)} steps, ~${pct(Math.max(0, checkedSteps - k.steps), k.simulated)})` +
        `${run.refusedWorkers?.length ? `; refused ${run.refusedWorkers.map((x) => x.worker).join(', ')}` : ''}`;
    }
    const wall =
      times.length === 2
        ? `unchecked ${times[0].toFixed(1)} s, checked ${times[1].toFixed(1)} s: ${(((times[1] - times[0]) / times[0]) * 100).toFixed(1)} %`
        : `checked ${times[0].toFixed(1)} s`;
    if (times.length === 2) overheads.push((times[1] - times[0]) / times[0]);
    process.stdout.write(`pair ${i + 1}: ${line}; wall ${wall}; load ${loadavg()[0].toFixed(1)}\n`);
  }
} finally {
  await Promise.all(workers.map((w) => kill(w)));
  await redis.stop();
}
if (overheads.length) {
  overheads.sort((a, b) => a - b);
  process.stdout.write(
    `median overhead of the check: ${(overheads[overheads.length >> 1] * 100).toFixed(1)} % of wall time\n`,
  );
}
