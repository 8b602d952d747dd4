/**
 * Physics benchmarks, side by side with a peer engine:
 * - ms of wall time per simulated second for each setup the project runs (the walking setup, the
 *   thesis's torque encodings, the closed-loop gait), now and before: "before" is the setup runs
 *   used until the SIMD build and the per-encoding solver settings (deterministic build, 12
 *   solver iterations, engine-default solver settings), measured in the same process;
 * - MuJoCo's humanoid (dm_control's model, native rollout, `../shared/bench/mujoco_humanoid.sh`)
 *   in the same run, when Python and `mujoco` can be installed, and each setup's ratio to it;
 * - the raw floor (building a world and stepping it) against the full evaluate() episode.
 * Rounds interleave the setups, and the table reports medians: the machine is shared and noisy,
 * so the ratios mean more than the absolute figures.
 */
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { ENGINE_BUILDS, initPhysics } from '../src/sim/rapier.ts';
import { buildWorld } from '../src/sim/world.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { episodeSteps, randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { median, now } from './stats.ts';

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

/** The same task as runs made before the per-encoding solver settings simulated it. */
function beforeTask(task: TaskConfig): TaskConfig {
  const { solver: _, ...rest } = task;
  return { ...rest, solverIterations: OLD_ITERATIONS };
}

export interface SetupBench {
  label: string;
  iterations: number;
  solver: string;
  /** ms per simulated second: this build and settings, and the old setup. */
  now: number;
  before: number;
}

export interface MujocoBench { msPerSimSecond: number; line: string }

export interface PhysicsBench {
  setups: SetupBench[];
  mujoco: MujocoBench | { error: string };
  rawZeroUs: number;
  rawRandomUs: number;
  evaluateUsPerStep: number;
  ratio: number;
}

/** µs per step of a bare world: no evaluate() bookkeeping, torques applied straight from a table. */
function rawStepUs(task: TaskConfig, torques: Float32Array | null): number {
  const rw = buildWorld(task);
  const steps = episodeSteps(task);
  const v = { x: 0, y: 0, z: 0 };
  const t0 = now();
  for (let s = 0; s < steps; s++) {
    if (torques) {
      for (let i = 0; i < rw.bodies.length; i++) {
        const o = (s * rw.bodies.length + i) * 3;
        v.x = torques[o]; v.y = torques[o + 1]; v.z = torques[o + 2];
        rw.bodies[i].applyTorqueImpulse(v, true);
      }
    }
    rw.world.step();
  }
  const us = ((now() - t0) * 1000) / steps;
  rw.world.free();
  return us;
}

function episodeMsPerSimSecond(genome: Float32Array, task: TaskConfig): number {
  const t0 = now();
  const r = evaluate(genome, task);
  return (now() - t0) / (r.steps / task.stepHz);
}

/**
 * The peer: runs the shared MuJoCo script (it makes its own venv under /tmp on first use, which
 * takes a minute or two) and reads its "N ms per 10 s episode" line.
 */
export function benchMujoco(): MujocoBench | { error: string } {
  const script = new URL('../../shared/bench/mujoco_humanoid.sh', import.meta.url).pathname;
  if (!existsSync(script)) return { error: `${script} not found` };
  const r = spawnSync('bash', [script], { encoding: 'utf8', timeout: 900_000 });
  const m = /mujoco humanoid: (\d+(?:\.\d+)?) ms per 10 s episode.*/.exec(r.stdout ?? '');
  if (!m) return { error: `Python/mujoco not available (${r.error?.message ?? `exit ${r.status}`}): ${(r.stderr || r.stdout || '').trim().split('\n').slice(-2).join(' ')}` };
  return { msPerSimSecond: Number(m[1]) / 10, line: m[0] };
}

export async function benchPhysics(reps = 5): Promise<PhysicsBench> {
  await Promise.all([initPhysics(OLD_BUILD), initPhysics(NEW_BUILD)]);
  const rng = Rng.from(1, 'bench');
  const cases = SETUPS.map(([label, over]) => {
    const task = resolveTask({ ...over, episodeSeconds: EPISODE_SECONDS });
    return { label, task, before: beforeTask(task), genomes: Array.from({ length: reps }, () => randomGenome(task, rng)), now: [] as number[], old: [] as number[] };
  });
  // Warm-up: the first episodes in a process run several times slower while WASM code is tiered up.
  for (const build of [OLD_BUILD, NEW_BUILD]) {
    await initPhysics(build);
    for (const c of cases) episodeMsPerSimSecond(c.genomes[0], c.task);
  }
  for (let r = 0; r < reps; r++) {
    for (const c of cases) {
      await initPhysics(NEW_BUILD);
      c.now.push(episodeMsPerSimSecond(c.genomes[r], c.task));
      await initPhysics(OLD_BUILD);
      c.old.push(episodeMsPerSimSecond(c.genomes[r], c.before));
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
    setups: cases.map((c) => ({ label: c.label, iterations: c.task.solverIterations, solver: solverLabel(c.task), now: median(c.now), before: median(c.old) })),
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
  return `PGS ${s.pgsIterations}, prediction ${s.predictionDistance} m, armature ${s.distalArmature}${s.motorDamping !== undefined ? `, motor damping ${s.motorDamping} s` : ''}`;
}

export function printPhysics(b: PhysicsBench): void {
  const mj = 'msPerSimSecond' in b.mujoco ? b.mujoco.msPerSimSecond : null;
  console.log(`\nPhysics side by side: ms of wall time per simulated second (median of interleaved ${EPISODE_SECONDS} s episodes, one thread)`);
  console.log(`  now: ${NEW_BUILD}, each encoding's solver settings; before: ${OLD_BUILD}, ${OLD_ITERATIONS} iterations, engine defaults`);
  const rows: Record<string, Record<string, string>> = {};
  for (const s of b.setups) {
    rows[s.label] = {
      'now ms/sim-s': s.now.toFixed(2),
      iterations: String(s.iterations),
      'before ms/sim-s': s.before.toFixed(2),
      'speed-up': `${(s.before / s.now).toFixed(2)}x`,
      'vs MuJoCo': mj ? `${(s.now / mj).toFixed(2)}x` : 'n/a',
    };
  }
  if (mj) rows['MuJoCo humanoid (peer)'] = { 'now ms/sim-s': mj.toFixed(2), iterations: '', 'before ms/sim-s': '', 'speed-up': '', 'vs MuJoCo': '1.00x' };
  console.table(rows);
  console.log('MuJoCo' + ('line' in b.mujoco ? `: ${b.mujoco.line}` : `: not measured: ${b.mujoco.error}`));
  for (const s of b.setups) console.log(`  ${s.label}: ${s.solver}`);
  console.log(`\nRaw floor (walk-thesis, torques): raw step ${b.rawZeroUs.toFixed(1)} µs (zero actions), ${b.rawRandomUs.toFixed(1)} µs (random torques); evaluate() ${b.evaluateUsPerStep.toFixed(1)} µs/step = ${b.ratio.toFixed(2)}x raw`);
}
