/**
 * Physics benchmarks, side by side with a peer engine, in CPU time (process user + system time
 * around each episode: on a shared, loaded machine wall time mostly measures the other processes):
 * - CPU ms per simulated second for each setup the project runs (the walking setup, the thesis's
 *   torque encodings, the closed-loop gait) on every engine build (ENGINE_BUILDS), each with its
 *   encoding's solver settings; on the default build also with the cheaper settings new presets may
 *   adopt (CHEAP_SETTINGS: tests/joint-integrity.test.ts holds them to the joint limits), and "before": the setup runs used until the SIMD build and the per-encoding solver
 *   settings (deterministic build, 12 solver iterations, engine-default solver settings);
 * - MuJoCo's humanoid (dm_control's model, native rollout) in the same run: the shared
 *   `../shared/bench/mujoco_humanoid.sh` (its own wall-time line; it makes the venv and fetches
 *   the model on first use), then the same rollouts again timed in CPU time
 *   (bench/mujoco_cpu.py), and each setup's ratio to that;
 * - the raw floor (building a world and stepping it) against the full evaluate() episode.
 * Rounds interleave the setups and builds, and the table reports medians: the ratios mean more
 * than the absolute figures.
 */
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { ENGINE_BUILDS, initPhysics } from '../src/sim/engines.ts';
import { buildWorld } from '../src/sim/world.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { resolveTask, type SolverConfig, type TaskConfig } from '../src/core/task.ts';
import { episodeSteps, getEncoding, randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { median } from './stats.ts';

const NEW_BUILD = ENGINE_BUILDS[0].package;
const OLD_BUILD = '@dimforge/rapier3d-deterministic-compat';
const OLD_ITERATIONS = 12;
const EPISODE_SECONDS = 10;

/** The setups compared: [label, task overrides]. */
const SETUPS: Array<[string, object]> = [
  ['walking setup (walk: balance)', { preset: 'walk', endOnFall: false }],
  ['motor (reach, new pose every 0.1 s)', { preset: 'reach', encoding: { name: 'motor', holdSteps: 6 } }],
  ['torque (reach)', { preset: 'reach', encoding: { name: 'torque' } }],
  ['force-torque (reach)', { preset: 'reach', encoding: { name: 'force-torque' } }],
  ['gait (stand-balance)', { preset: 'stand-balance' }],
];

/**
 * The cheaper settings a new preset of each encoding may adopt (task.solver fields replaced, and
 * solverIterations when given; tests/joint-integrity.test.ts checks them): motors take 5 cm
 * prediction and only the lower legs' self contacts. The torque encodings have none: under
 * sustained maximal torque (tests/model.test.ts's limits) 'lowerLegs' lets a ball joint turn
 * 1.65 rad past its limit (the arm no longer stops against the torso), and fewer iterations
 * (4-6 of 2-6 PGS) twist an elbow 0.34-0.46 rad off its axis (docs/physics.md). The balance
 * encoding's are 2 x 4 PGS with armature 0.04 on top: 0.67x the CPU time, but walkers evolved
 * under them took longer on two seeds of three and stooped (docs/physics.md), so no preset
 * uses them.
 */
export const CHEAP_SETTINGS: Record<string, { solverIterations?: number; solver: Partial<SolverConfig> }> = {
  motor: { solver: { selfContacts: 'lowerLegs', predictionDistance: 0.05 } },
  balance: { solverIterations: 2, solver: { pgsIterations: 4, predictionDistance: 0.05, distalArmature: 0.04, motorDamping: 0.12, selfContacts: 'lowerLegs' } },
};

/** The same task as runs made before the per-encoding solver settings simulated it. */
function beforeTask(task: TaskConfig): TaskConfig {
  const { solver: _, ...rest } = task;
  return { ...rest, solverIterations: OLD_ITERATIONS };
}

/** The task with the cheaper contact settings, or null when its encoding has none (or no solver block). */
function cheapTask(task: TaskConfig): TaskConfig | null {
  const over = CHEAP_SETTINGS[task.encoding.name];
  return over && task.solver ? { ...task, solverIterations: over.solverIterations ?? task.solverIterations, solver: { ...task.solver, ...over.solver } } : null;
}

export interface SetupBench {
  label: string;
  iterations: number;
  solver: string;
  cheapSolver: string | null;
  /** CPU ms per simulated second per engine build (ENGINE_BUILDS order), each encoding's settings. */
  builds: number[];
  /** The default build with CHEAP_SETTINGS; null when the encoding has none. */
  cheap: number | null;
  /** The old setup. */
  before: number;
}

export interface MujocoBench { wallMsPerSimSecond: number; cpuMsPerSimSecond: number | null; line: string; cpuLine: string }

export interface PhysicsBench {
  setups: SetupBench[];
  mujoco: MujocoBench | { error: string };
  rawZeroUs: number;
  rawRandomUs: number;
  evaluateUsPerStep: number;
  ratio: number;
}

const cpuMs = (c: NodeJS.CpuUsage): number => (c.user + c.system) / 1000;

/** CPU µs per step of a bare world: no evaluate() bookkeeping, torques applied straight from a table. */
function rawStepUs(task: TaskConfig, torques: Float32Array | null): number {
  const rw = buildWorld(task);
  const steps = episodeSteps(task);
  const v = { x: 0, y: 0, z: 0 };
  const c0 = process.cpuUsage();
  for (let s = 0; s < steps; s++) {
    if (torques) {
      for (let i = 0; i < rw.bodies.length; i++) {
        const o = (s * rw.bodies.length + i) * 3;
        v.x = torques[o]; v.y = torques[o + 1]; v.z = torques[o + 2];
        rw.bodies[i].applyTorqueImpulse(v, true);
      }
    }
    rw.step();
  }
  const us = (cpuMs(process.cpuUsage(c0)) * 1000) / steps;
  rw.free();
  return us;
}

function episodeMsPerSimSecond(genome: Float32Array, task: TaskConfig): number {
  const c0 = process.cpuUsage();
  const r = evaluate(genome, task);
  return cpuMs(process.cpuUsage(c0)) / (r.steps / task.stepHz);
}

/**
 * The peer: runs the shared MuJoCo script (it makes its own venv under /tmp on first use, which
 * takes a minute or two) and reads its "N ms per 10 s episode" line (wall time), then times the
 * same rollouts in CPU time with that venv's Python (bench/mujoco_cpu.py).
 */
export function benchMujoco(): MujocoBench | { error: string } {
  const script = new URL('../../shared/bench/mujoco_humanoid.sh', import.meta.url).pathname;
  if (!existsSync(script)) return { error: `${script} not found` };
  const r = spawnSync('bash', [script], { encoding: 'utf8', timeout: 900_000 });
  const m = /mujoco humanoid: (\d+(?:\.\d+)?) ms per 10 s episode.*/.exec(r.stdout ?? '');
  if (!m) return { error: `Python/mujoco not available (${r.error?.message ?? `exit ${r.status}`}): ${(r.stderr || r.stdout || '').trim().split('\n').slice(-2).join(' ')}` };
  const cpu = spawnSync('/tmp/mjenv/bin/python', [new URL('./mujoco_cpu.py', import.meta.url).pathname], { cwd: '/tmp/mjmodel', encoding: 'utf8', timeout: 900_000 });
  const c = /mujoco humanoid: (\d+(?:\.\d+)?) ms CPU per 10 s episode.*/.exec(cpu.stdout ?? '');
  return { wallMsPerSimSecond: Number(m[1]) / 10, cpuMsPerSimSecond: c ? Number(c[1]) / 10 : null, line: m[0], cpuLine: c ? c[0] : `CPU timing failed: ${(cpu.stderr || '').trim().split('\n').slice(-1)[0]}` };
}

export async function benchPhysics(reps = 5): Promise<PhysicsBench> {
  const builds = ENGINE_BUILDS.map((b) => b.package);
  await Promise.all(builds.map((b) => initPhysics(b)));
  const rng = Rng.from(1, 'bench');
  const cases = SETUPS.map(([label, over]) => {
    const task = resolveTask({ ...over, episodeSeconds: EPISODE_SECONDS });
    return {
      label, task, before: beforeTask(task), cheap: cheapTask(task),
      genomes: Array.from({ length: reps }, () => randomGenome(task, rng)),
      builds: builds.map(() => [] as number[]), cheapMs: [] as number[], old: [] as number[],
    };
  });
  // Warm-up: the first episodes in a process run several times slower while WASM code is tiered up.
  for (const build of builds) {
    await initPhysics(build);
    for (const c of cases) { episodeMsPerSimSecond(c.genomes[0], c.task); episodeMsPerSimSecond(c.genomes[0], c.before); }
  }
  for (let r = 0; r < reps; r++) {
    for (const c of cases) {
      for (let b = 0; b < builds.length; b++) {
        await initPhysics(builds[b]);
        c.builds[b].push(episodeMsPerSimSecond(c.genomes[r], c.task));
        if (builds[b] === NEW_BUILD && c.cheap) c.cheapMs.push(episodeMsPerSimSecond(c.genomes[r], c.cheap));
        if (builds[b] === OLD_BUILD) c.old.push(episodeMsPerSimSecond(c.genomes[r], c.before));
      }
    }
  }

  // The raw floor, on the build new runs use, for the thesis's walking task (torques).
  await initPhysics(NEW_BUILD);
  const task = resolveTask({ preset: 'walk-thesis', episodeSeconds: EPISODE_SECONDS });
  const steps = episodeSteps(task);
  // Random impulses of the same size the torque encoding applies (up to ~0.5 N·m·s per step).
  const torques = new Float32Array(steps * 17 * 3);
  for (let i = 0; i < torques.length; i++) torques[i] = rng.range(-0.3, 0.3);
  const genomes = Array.from({ length: reps }, () => randomGenome(task, rng));
  rawStepUs(task, torques);
  const zero = [], rand = [], evalUs = [];
  for (let r = 0; r < reps; r++) {
    zero.push(rawStepUs(task, null));
    rand.push(rawStepUs(task, torques));
    evalUs.push((episodeMsPerSimSecond(genomes[r], task) * task.episodeSeconds * 1000) / steps);
  }
  const rawRandomUs = median(rand), evaluateUsPerStep = median(evalUs);

  const mujoco = benchMujoco();
  return {
    setups: cases.map((c) => ({
      label: c.label, iterations: c.task.solverIterations, solver: solverLabel(c.task), cheapSolver: c.cheap ? `${c.cheap.solverIterations} iterations, ${solverLabel(c.cheap)}` : null,
      builds: c.builds.map(median), cheap: c.cheap ? median(c.cheapMs) : null, before: median(c.old),
    })),
    mujoco,
    rawZeroUs: median(zero),
    rawRandomUs,
    evaluateUsPerStep,
    ratio: evaluateUsPerStep / rawRandomUs,
  };
}

function solverLabel(t: TaskConfig): string {
  const s = t.solver;
  if (!s) return 'engine defaults';
  return `PGS ${s.pgsIterations}, prediction ${s.predictionDistance} m, armature ${s.distalArmature}${s.motorDamping !== undefined ? `, motor damping ${s.motorDamping} s` : ''}${s.selfContacts ? `, self contacts ${s.selfContacts}` : ''}`;
}

/** "@dimforge/rapier3d-simd-compat" -> "rapier3d-simd". */
const shortName = (pkg: string): string => pkg.replace(/^@[^/]+\//, '').replace(/-compat$/, '');

export function printPhysics(b: PhysicsBench): void {
  const mj = 'cpuMsPerSimSecond' in b.mujoco ? b.mujoco.cpuMsPerSimSecond ?? b.mujoco.wallMsPerSimSecond : null;
  const builds = ENGINE_BUILDS.map((e) => shortName(e.package));
  console.log(`\nPhysics side by side: CPU ms per simulated second (median of interleaved ${EPISODE_SECONDS} s episodes, one thread)`);
  console.log(`  every engine build at each encoding's solver settings; "cheaper settings": ${shortName(NEW_BUILD)} with CHEAP_SETTINGS (bench/physics.ts); before: ${shortName(OLD_BUILD)}, ${OLD_ITERATIONS} iterations, engine defaults`);
  const rows: Record<string, Record<string, string>> = {};
  const x = (v: number | null) => (v !== null && mj ? `${(v / mj).toFixed(2)}x` : 'n/a');
  for (const s of b.setups) {
    const row: Record<string, string> = {};
    s.builds.forEach((v, i) => { row[builds[i]] = `${v.toFixed(2)} (${x(v)})`; });
    row['cheaper settings'] = s.cheap !== null ? `${s.cheap.toFixed(2)} (${x(s.cheap)})` : '';
    row.before = s.before.toFixed(2);
    row['speed-up vs before'] = `${(s.before / Math.min(s.builds[0], s.cheap ?? Infinity)).toFixed(2)}x`;
    rows[s.label] = row;
  }
  if (mj) rows['MuJoCo humanoid, native (peer)'] = { [builds[0]]: `${mj.toFixed(2)} (1.00x)` };
  console.table(rows);
  console.log('  (in brackets: the ratio to MuJoCo native in CPU time, measured in this run)');
  if ('line' in b.mujoco) console.log(`MuJoCo, wall time: ${b.mujoco.line}\nMuJoCo, CPU time: ${b.mujoco.cpuLine}`);
  else console.log(`MuJoCo: not measured: ${b.mujoco.error}`);
  for (const s of b.setups) console.log(`  ${s.label}: ${s.iterations} iterations, ${s.solver}${s.cheapSolver ? `; cheaper settings: ${s.cheapSolver}` : ''}`);
  console.log(`\nRaw floor (walk-thesis, torques, CPU): raw step ${b.rawZeroUs.toFixed(1)} µs (zero actions), ${b.rawRandomUs.toFixed(1)} µs (random torques); evaluate() ${b.evaluateUsPerStep.toFixed(1)} µs/step = ${b.ratio.toFixed(2)}x raw`);
}
