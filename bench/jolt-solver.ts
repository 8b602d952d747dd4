/**
 * Jolt's solver settings per encoding (src/sim/jolt/engine.ts JOLT_SOLVERS): for a grid of
 * (velocity, position) steps, per encoding,
 *  - the joint-integrity checks of tests/joint-integrity.test.ts: on the encoding's hard episodes
 *    (3 s, random genomes at full strength) the per-step worst anchor gap's p50, p99 and worst
 *    (pass: p99 <= 2 cm, worst <= 12 cm), and on the same episodes the joint limits (hinges past
 *    their limits, ball joints past theirs: p95 and worst);
 *  - the torque encoding: the limit check of tests/model.test.ts (every part at its maximal
 *    torque about a diagonal axis for 4 s, both signs; pass: hinges within 0.25 rad of their
 *    limits and of their axis, ball joints' p95 excursion < 0.15 rad and worst < 1.2, anchor gaps
 *    p99 < 1 cm and worst < 6 cm);
 *  - CPU ms per simulated second (process.cpuUsage) of full evaluate() on the encoding's first
 *    hard task, 10 s episodes run to their end (endOnFall off), in interleaved rounds: each round
 *    visits every setting in a rotated order with that round's genome (a seeded stream).
 * Then the pick: per encoding the cheapest setting (median CPU) whose figures pass every check
 * with margin (each within 0.8 of its bound) and whose gaps do so on ten more genome seeds of the
 * same hard tasks (4-13); when no setting passes every check, the gaps alone decide. Everything on the vendored Jolt build through
 * evaluate(), the setting applied with withJoltSolver (measurement only).
 *
 *   nice -n 10 npx tsx bench/jolt-solver.ts [--grid 4/1,8/2,10/2x2,...] [--rounds 5]
 *     [--encodings motor,balance,...] [--seconds 10]
 */
import { loadavg } from 'node:os';
import { randomGenome, ENCODING_NAMES } from '../src/core/control/encodings.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { Rng } from '../src/core/util/rng.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { initPhysics } from '../src/sim/engines.ts';
import { JOLT_PACKAGE, JOLT_SOLVERS, withJoltSolver, type JoltSteps } from '../src/sim/jolt/engine.ts';
import { HARD_EPISODES, maxTorqueReports, quantile, stepGaps, type LimitReport } from '../tests/fixtures/joint-checks.ts';
import { median } from './stats.ts';

/** Iterations alone, then substeps (v/p x n: n Jolt steps of 1 / (60 n) s per physics step). */
const DEFAULT_GRID = '4/1,6/1,8/2,10/2,12/3,20/4,30/6,40/8,60/12,2/1x2,4/1x2,6/1x2,8/2x2,10/2x2,4/1x3,8/2x3,10/2x3,8/2x4';
const argOf = (name: string): string | undefined => {
  const i = process.argv.indexOf(`--${name}`);
  return i < 0 ? undefined : process.argv[i + 1] ?? '';
};
const GRID: JoltSteps[] = (argOf('grid') ?? DEFAULT_GRID).split(',').map((pair) => {
  const m = /^(\d+)\/(\d+)(?:x(\d+))?$/.exec(pair);
  if (!m || Number(m[1]) < 1 || (m[3] !== undefined && Number(m[3]) < 1)) throw new Error(`bench/jolt-solver.ts: --grid takes velocity/position steps, optionally x substeps, like 8/2,10/2x2; got "${pair}"`);
  return { velocitySteps: Number(m[1]), positionSteps: Number(m[2]), substeps: m[3] === undefined ? 1 : Number(m[3]) };
});
const ROUNDS = Number(argOf('rounds') ?? 5);
const SECONDS = Number(argOf('seconds') ?? 10);
if (!Number.isInteger(ROUNDS) || ROUNDS < 1) throw new Error(`bench/jolt-solver.ts: --rounds needs a whole number above 0, got "${argOf('rounds')}"`);
if (!(SECONDS > 0)) throw new Error(`bench/jolt-solver.ts: --seconds needs a positive number, got "${argOf('seconds')}"`);
const ENCODINGS = (argOf('encodings') ?? ENCODING_NAMES.join(',')).split(',');
for (const e of ENCODINGS) if (!HARD_EPISODES[e]) throw new Error(`bench/jolt-solver.ts: --encodings: no hard episodes for "${e}" (known: ${Object.keys(HARD_EPISODES).join(', ')})`);

const label = (s: JoltSteps): string => `${s.velocitySteps}/${s.positionSteps}${s.substeps > 1 ? `x${s.substeps}` : ''}`;
const cm = (m: number): string => (m * 100).toFixed(2);
const MARGIN = 0.8;
/** Genome seeds the tests do not run: the pick must hold its gaps with margin there too. */
const HELD_OUT = [4, 5, 6, 7, 8, 9, 10, 11, 12, 13];

interface Checks { p50: number; p99: number; max: number; hard: LimitReport; torque: LimitReport | null }

/** The worst of each field over several reports. */
function worstOf(rs: LimitReport[]): LimitReport {
  const w = { ...rs[0] };
  for (const r of rs) {
    for (const k of ['hingeOver', 'offAxis', 'ballOverP95', 'ballOverMax', 'sepP99', 'sepMax'] as const) w[k] = Math.max(w[k], r[k]);
  }
  return w;
}

/** Each figure's share of its bound (>= 1 fails); margin asks for all <= MARGIN. */
function shares(c: Checks): number[] {
  const s = [c.p99 / 0.02, c.max / 0.12];
  if (c.torque) {
    const t = c.torque;
    s.push(t.hingeOver / 0.25, t.offAxis / 0.25, t.ballOverP95 / 0.15, t.ballOverMax / 1.2, t.sepP99 / 0.01, t.sepMax / 0.06);
  }
  return s;
}

await initPhysics(JOLT_PACKAGE);
const checks = new Map<string, Checks>();
for (const enc of ENCODINGS) {
  for (const s of GRID) {
    const reports: LimitReport[] = [];
    const gaps = withJoltSolver(s, () => stepGaps(HARD_EPISODES[enc], {}, reports));
    const torque = enc === 'torque' ? worstOf(withJoltSolver(s, () => maxTorqueReports())) : null;
    checks.set(`${enc} ${label(s)}`, { p50: quantile(gaps, 0.5), p99: quantile(gaps, 0.99), max: gaps[gaps.length - 1], hard: worstOf(reports), torque });
  }
}

// CPU time: per encoding its first hard task at SECONDS, run to its end.
const tasks: Record<string, TaskConfig> = Object.fromEntries(ENCODINGS.map((e) => [e, resolveTask({ ...HARD_EPISODES[e][0].task, endOnFall: false, episodeSeconds: SECONDS })]));
const cpu = new Map<string, number[]>();
const loads: number[] = [];
for (const enc of ENCODINGS) withJoltSolver(GRID[0], () => evaluate(randomGenome(tasks[enc], Rng.from(0, 'warm-up')), tasks[enc]));
for (let r = 0; r < ROUNDS; r++) {
  loads.push(loadavg()[0]);
  for (let k = 0; k < GRID.length; k++) {
    const s = GRID[(k + r) % GRID.length];
    for (const enc of ENCODINGS) {
      const genome = randomGenome(tasks[enc], Rng.from(r + 1, 'jolt-solver'));
      const t0 = process.cpuUsage();
      withJoltSolver(s, () => evaluate(genome, tasks[enc]));
      const t = process.cpuUsage(t0);
      const key = `${enc} ${label(s)}`;
      if (!cpu.has(key)) cpu.set(key, []);
      cpu.get(key)!.push((t.user + t.system) / 1000 / SECONDS);
    }
  }
}

console.log(`Jolt (${JOLT_PACKAGE}) per encoding and solver setting: hard-episode anchor gaps (cm), limits (rad), CPU ms per simulated second (median of ${ROUNDS} interleaved rounds, ${SECONDS} s episodes); load ${Math.min(...loads).toFixed(1)}-${Math.max(...loads).toFixed(1)}`);
console.log('');
console.log('| encoding | vel/pos | gap p50 | gap p99 | gap worst | hard: hinge past limit / ball p95 / ball worst | max torque: hinge / off-axis / ball p95 / ball worst / gap p99 / gap worst | checks | CPU ms/sim-s |');
console.log('|---|---|---|---|---|---|---|---|---|');
const picks: Record<string, string> = {};
for (const enc of ENCODINGS) {
  const all: Array<{ s: JoltSteps; ms: number; every: boolean }> = [];
  for (const s of GRID) {
    const key = `${enc} ${label(s)}`;
    const c = checks.get(key)!, ms = median(cpu.get(key)!);
    const sh = shares(c), worst = Math.max(...sh);
    const verdict = worst >= 1 ? 'fail' : worst > MARGIN ? `pass (${(worst * 100).toFixed(0)} % of a bound)` : `pass, margin (${(worst * 100).toFixed(0)} %)`;
    if (Math.max(sh[0], sh[1]) <= MARGIN) all.push({ s, ms, every: worst <= MARGIN });
    const h = c.hard, t = c.torque;
    const tq = t ? `${t.hingeOver.toFixed(2)} / ${t.offAxis.toFixed(2)} / ${t.ballOverP95.toFixed(3)} / ${t.ballOverMax.toFixed(2)} / ${cm(t.sepP99)} / ${cm(t.sepMax)}` : '-';
    console.log(`| ${enc} | ${label(s)} | ${cm(c.p50)} | ${cm(c.p99)} | ${cm(c.max)} | ${h.hingeOver.toFixed(2)} / ${h.ballOverP95.toFixed(3)} / ${h.ballOverMax.toFixed(2)} | ${tq} | ${verdict} | ${ms.toFixed(2)} |`);
  }
  // The cheapest candidate whose gaps also hold with margin on seeds the tests do not run;
  // when no setting passes every check, the gaps alone decide (and the pick says so).
  const every = all.some((a) => a.every);
  const candidates = all.filter((a) => a.every === every || !every).sort((a, b) => a.ms - b.ms);
  const tried: string[] = [];
  let pick = 'none';
  for (const a of candidates) {
    const gaps = withJoltSolver(a.s, () => stepGaps(HARD_EPISODES[enc].map((e) => ({ task: e.task, seeds: HELD_OUT })), {}));
    const p99 = quantile(gaps, 0.99), max = gaps[gaps.length - 1];
    tried.push(`${label(a.s)} p99 ${cm(p99)} worst ${cm(max)}`);
    if (p99 / 0.02 <= MARGIN && max / 0.12 <= MARGIN) { pick = `${label(a.s)} (${a.ms.toFixed(2)} ms/sim-s)`; break; }
  }
  picks[enc] = `${every ? '' : 'no setting passes every check with margin; by the gaps alone: '}${pick}; seeds ${HELD_OUT[0]}-${HELD_OUT[HELD_OUT.length - 1]}: ${tried.join(', ')}`;
}
console.log('');
console.log('Cheapest passing with margin, also on the held-out seeds, per encoding, against JOLT_SOLVERS:');
for (const enc of ENCODINGS) console.log(`  ${enc}: ${picks[enc]}   [JOLT_SOLVERS: ${label(JOLT_SOLVERS[enc as keyof typeof JOLT_SOLVERS])}]`);
