/**
 * Physics benchmarks: every engine build (ENGINE_BUILDS: both Rapier builds) side by
 * side with a peer engine, in CPU time (process user + system time around each episode: on a
 * shared, loaded machine wall time mostly measures the other processes):
 * - CPU ms per simulated second of the full evaluate() (controller, sensors, foot contacts, gait
 *   trace, fitness: everything a candidate costs) for each setup the project runs (the walking
 *   setup, the thesis's torque encodings, the closed-loop gait), 10 s episodes of random genomes
 *   run to their end (endOnFall false, so a fall on one engine does not shorten its episode, and
 *   every episode is as long as MuJoCo's), each build at each encoding's solver settings; on the
 *   default build also with the cheaper settings new
 *   presets may adopt (CHEAP_SETTINGS: tests/joint-integrity.test.ts holds them to the joint
 *   limits), and "before": the setup runs used until the SIMD build and the per-encoding solver
 *   settings (deterministic build, 12 solver iterations, engine-default solver settings);
 * - MuJoCo's humanoid (dm_control's model, native rollout, bench/mujoco.ts) in the same run, once
 *   per round between the engines' episodes, and each build's ratio to it and to Rapier SIMD,
 *   read round by round (each round's builds ran the same genomes under the same load);
 * - the raw floor (building the ragdoll and stepping it through the engine contract, no
 *   evaluate() bookkeeping) against the full evaluate() episode, per build.
 * Rounds interleave the builds (the first one rotating) and the table reports medians.
 * `keepFigures` reads the targets against MuJoCo off the result (walking <= 1.5x, torque
 * <= 2.0x). (A second engine family, Jolt, was measured here and not kept: docs/physics.md.)
 */
import { execSync } from 'node:child_process';
import { loadavg } from 'node:os';
import { ENGINE_BUILDS, loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { resolveTask, type SolverConfig, type TaskConfig } from '../src/core/task.ts';
import { episodeSteps, randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { mujocoCpuRound, mujocoSetup, type MujocoSetup } from './mujoco.ts';
import { median } from './stats.ts';

const NEW_BUILD = ENGINE_BUILDS[0].package;
const OLD_BUILD = '@dimforge/rapier3d-deterministic-compat';
const OLD_ITERATIONS = 12;
const EPISODE_SECONDS = 10;
export const DEFAULT_ROUNDS = 9;

/** The setups compared: key, label, task overrides. */
const SETUPS: Array<{ key: string; label: string; over: object }> = [
  { key: 'walking', label: 'walking setup (walk: balance)', over: { preset: 'walk' } },
  {
    key: 'motor',
    label: 'motor (reach, new pose every 0.1 s)',
    over: { preset: 'reach', encoding: { name: 'motor', holdSteps: 6 } },
  },
  { key: 'torque', label: 'torque (reach)', over: { preset: 'reach', encoding: { name: 'torque' } } },
  { key: 'force-torque', label: 'force-torque (reach)', over: { preset: 'reach', encoding: { name: 'force-torque' } } },
  { key: 'gait', label: 'gait (stand-balance)', over: { preset: 'stand-balance' } },
  // The capture controller at its own solver (4 x 8 PGS, armature 0.3: what stops the feet
  // creeping) and at the balance encoding's (4 x 2 PGS, armature 0.02), which it was built to
  // leave: its random genomes stand at their own and fall within about 2 s at the balance one.
  { key: 'capture', label: 'capture (reach)', over: { preset: 'reach' } },
  {
    key: 'capture-old-solver',
    label: "capture (reach) at the balance encoding's solver",
    over: {
      preset: 'reach',
      solver: { pgsIterations: 2, predictionDistance: 0.1, distalArmature: 0.02, motorDamping: 0.12 },
    },
  },
];
export const SETUP_KEYS = SETUPS.map((s) => s.key);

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
  balance: {
    solverIterations: 2,
    solver: {
      pgsIterations: 4,
      predictionDistance: 0.05,
      distalArmature: 0.04,
      motorDamping: 0.12,
      selfContacts: 'lowerLegs',
    },
  },
};

/** The same task as runs made before the per-encoding solver settings simulated it. */
function beforeTask(task: TaskConfig): TaskConfig {
  const { solver: _, ...rest } = task;
  return { ...rest, solverIterations: OLD_ITERATIONS };
}

/** The task with the cheaper contact settings, or null when its encoding has none (or no solver block). */
function cheapTask(task: TaskConfig): TaskConfig | null {
  const over = CHEAP_SETTINGS[task.encoding.name];
  return over && task.solver
    ? {
        ...task,
        solverIterations: over.solverIterations ?? task.solverIterations,
        solver: { ...task.solver, ...over.solver },
      }
    : null;
}

export interface SetupBench {
  key: string;
  label: string;
  iterations: number;
  solver: string;
  cheapSolver: string | null;
  /** CPU ms per simulated second per round, per engine build (ENGINE_BUILDS order), each encoding's settings. */
  builds: number[][];
  /** The default build with CHEAP_SETTINGS, per round; null when the encoding has none. */
  cheap: number[] | null;
  /** The old setup, per round. */
  before: number[];
}

export interface PhysicsBench {
  rounds: number;
  /** Short names of ENGINE_BUILDS, in order. */
  builds: string[];
  setups: SetupBench[];
  /** MuJoCo's CPU ms per simulated second per round (null where a round's timing failed). */
  mujoco: Array<number | null>;
  mujocoSetup: MujocoSetup | { error: string };
  mujocoLine: string;
  /** Per build: raw step µs (zero actions, random torques) and evaluate() µs per step, walk-thesis. */
  raw: Array<{ zeroUs: number; randomUs: number; evaluateUs: number }> | null;
  /** 1-minute load averages at each round's start. */
  loads: number[];
  /** The commit measured, and the source files that differ from it (the tree is shared). */
  commit: string;
}

const cpuMs = (c: NodeJS.CpuUsage): number => (c.user + c.system) / 1000;

/** CPU µs per step of a bare ragdoll on a build: no evaluate() bookkeeping, torques straight from a table. */
function rawStepUs(engine: Engine, task: TaskConfig, torques: Float32Array | null): number {
  const sim = engine.buildRagdoll(task);
  const steps = episodeSteps(task);
  const v = { x: 0, y: 0, z: 0 };
  const c0 = process.cpuUsage();
  for (let s = 0; s < steps; s++) {
    if (torques) {
      for (let i = 0; i < sim.bodies.length; i++) {
        const o = (s * sim.bodies.length + i) * 3;
        v.x = torques[o];
        v.y = torques[o + 1];
        v.z = torques[o + 2];
        sim.bodies[i].applyTorqueImpulse(v, true);
      }
    }
    sim.step();
  }
  const us = (cpuMs(process.cpuUsage(c0)) * 1000) / steps;
  sim.free();
  return us;
}

function episodeMsPerSimSecond(engine: Engine, genome: Float32Array, task: TaskConfig): number {
  const c0 = process.cpuUsage();
  const r = evaluate(genome, task, engine);
  return cpuMs(process.cpuUsage(c0)) / (r.steps / task.stepHz);
}

/** "@dimforge/rapier3d-simd-compat" -> "rapier3d-simd". */
export const shortName = (pkg: string): string => pkg.replace(/^@[^/]+\//, '').replace(/-compat$/, '');

/** HEAD's short hash, with the source files that differ from it in the working tree. */
export function measuredCommit(): string {
  try {
    const head = execSync('git rev-parse --short HEAD', { encoding: 'utf8' }).trim();
    const dirty = execSync('git status --porcelain -- src', { encoding: 'utf8' })
      .split('\n')
      .filter(Boolean)
      .map((l) => l.slice(3));
    return dirty.length ? `${head} with uncommitted ${dirty.join(', ')}` : head;
  } catch {
    return 'unknown (not a git checkout)';
  }
}

export interface PhysicsOptions {
  /** Interleaved rounds (default DEFAULT_ROUNDS). */
  rounds?: number;
  /** Setup keys to run (default all: SETUP_KEYS). */
  setups?: string[];
  /** The raw floor per build (default true). */
  raw?: boolean;
  /** Progress lines (default none). */
  log?: (s: string) => void;
}

export async function benchPhysics(opts: PhysicsOptions = {}): Promise<PhysicsBench> {
  const rounds = opts.rounds ?? DEFAULT_ROUNDS;
  if (!Number.isInteger(rounds) || rounds < 1)
    throw new Error(`bench physics: rounds must be a whole number above 0, got ${rounds}`);
  const unknown = (opts.setups ?? []).filter((k) => !SETUP_KEYS.includes(k));
  if (unknown.length) throw new Error(`bench physics: unknown setup "${unknown[0]}" (known: ${SETUP_KEYS.join(', ')})`);
  const log = opts.log ?? (() => {});
  const commit = measuredCommit();
  const builds = ENGINE_BUILDS.map((b) => b.package);
  const engines = await Promise.all(builds.map((b) => loadEngine(b)));
  const rng = Rng.from(1, 'bench');
  const cases = SETUPS.filter((s) => !opts.setups || opts.setups.includes(s.key)).map(({ key, label, over }) => {
    const task = resolveTask({ ...over, episodeSeconds: EPISODE_SECONDS, endOnFall: false });
    return {
      key,
      label,
      task,
      before: beforeTask(task),
      cheap: cheapTask(task),
      genomes: Array.from({ length: rounds }, () => randomGenome(task, rng)),
      builds: builds.map(() => [] as number[]),
      cheapMs: [] as number[],
      old: [] as number[],
    };
  });
  const setup = mujocoSetup();
  log(`MuJoCo: ${'line' in setup ? setup.line : setup.error}`);
  // Warm-up: the first episodes in a process run several times slower while WASM code is tiered up.
  builds.forEach((build, b) => {
    const engine = engines[b];
    for (const c of cases) {
      episodeMsPerSimSecond(engine, c.genomes[0], c.task);
      if (build === NEW_BUILD && c.cheap) episodeMsPerSimSecond(engine, c.genomes[0], c.cheap);
      if (build === OLD_BUILD) episodeMsPerSimSecond(engine, c.genomes[0], c.before);
    }
  });
  const mujoco: Array<number | null> = [];
  let mujocoLine = 'error' in setup ? setup.error : '';
  const loads: number[] = [];
  for (let r = 0; r < rounds; r++) {
    loads.push(loadavg()[0]);
    // The first build rotates from round to round, and MuJoCo runs in the middle of the round.
    const order = builds.map((_, i) => (i + r) % builds.length);
    for (let k = 0; k < order.length; k++) {
      if (k === Math.floor(order.length / 2) && !('error' in setup)) {
        const m = mujocoCpuRound();
        mujoco.push('error' in m ? null : m.cpuMsPerSimSecond);
        mujocoLine = 'error' in m ? m.error : m.line;
      }
      const b = order[k];
      const engine = engines[b];
      for (const c of cases) {
        c.builds[b].push(episodeMsPerSimSecond(engine, c.genomes[r], c.task));
        if (builds[b] === NEW_BUILD && c.cheap) c.cheapMs.push(episodeMsPerSimSecond(engine, c.genomes[r], c.cheap));
        if (builds[b] === OLD_BUILD) c.old.push(episodeMsPerSimSecond(engine, c.genomes[r], c.before));
      }
    }
    log(
      `round ${r + 1}/${rounds} (load ${loads[r].toFixed(1)}): ${cases.map((c) => `${c.key} ${c.builds.map((xs) => xs[r].toFixed(1)).join('/')}`).join(', ')}${mujoco[r] != null ? `, MuJoCo ${mujoco[r]!.toFixed(1)}` : ''}`,
    );
  }

  return {
    rounds,
    builds: builds.map(shortName),
    setups: cases.map((c) => ({
      key: c.key,
      label: c.label,
      iterations: c.task.solverIterations,
      solver: solverLabel(c.task),
      cheapSolver: c.cheap ? `${c.cheap.solverIterations} iterations, ${solverLabel(c.cheap)}` : null,
      builds: c.builds,
      cheap: c.cheap ? c.cheapMs : null,
      before: c.old,
    })),
    mujoco,
    mujocoSetup: setup,
    mujocoLine,
    raw: opts.raw === false ? null : rawFloor(engines, Math.min(rounds, 5), rng),
    loads,
    commit,
  };
}

/** The raw floor per build, for the thesis's walking task (torques), interleaved across builds. */
function rawFloor(builds: readonly Engine[], reps: number, rng: Rng): PhysicsBench['raw'] {
  const task = resolveTask({ preset: 'walk-thesis', episodeSeconds: EPISODE_SECONDS, endOnFall: false });
  const steps = episodeSteps(task);
  // Random impulses of the same size the torque encoding applies (up to ~0.5 N·m·s per step).
  const torques = new Float32Array(steps * 17 * 3);
  for (let i = 0; i < torques.length; i++) torques[i] = rng.range(-0.3, 0.3);
  const genomes = Array.from({ length: reps }, () => randomGenome(task, rng));
  const got = builds.map(() => ({ zero: [] as number[], rand: [] as number[], evalUs: [] as number[] }));
  for (const b of builds) rawStepUs(b, task, torques);
  for (let r = 0; r < reps; r++) {
    for (let i = 0; i < builds.length; i++) {
      got[i].zero.push(rawStepUs(builds[i], task, null));
      got[i].rand.push(rawStepUs(builds[i], task, torques));
      got[i].evalUs.push((episodeMsPerSimSecond(builds[i], genomes[r], task) * task.episodeSeconds * 1000) / steps);
    }
  }
  return got.map((g) => ({ zeroUs: median(g.zero), randomUs: median(g.rand), evaluateUs: median(g.evalUs) }));
}

function solverLabel(t: TaskConfig): string {
  const s = t.solver;
  if (!s) return 'engine defaults';
  return `PGS ${s.pgsIterations}, prediction ${s.predictionDistance} m, armature ${s.distalArmature}${s.motorDamping !== undefined ? `, motor damping ${s.motorDamping} s` : ''}${s.selfContacts ? `, self contacts ${s.selfContacts}` : ''}`;
}

/** A paired ratio read round by round: the median of a[r] / b[r], and its range; null without pairs. */
export interface Ratio {
  median: number;
  min: number;
  max: number;
}
export function pairedRatio(a: readonly number[], b: ReadonlyArray<number | null>): Ratio | null {
  const rs = a.flatMap((v, r) => (b[r] != null && b[r]! > 0 ? [v / b[r]!] : []));
  return rs.length ? { median: median(rs), min: Math.min(...rs), max: Math.max(...rs) } : null;
}
const fmt = (r: Ratio | null): string => (r ? `${r.median.toFixed(2)}x` : 'n/a');
const fmtRange = (r: Ratio | null): string =>
  r ? `${r.median.toFixed(2)}x (rounds ${r.min.toFixed(2)}-${r.max.toFixed(2)})` : 'n/a';

export function printPhysics(b: PhysicsBench): void {
  const mj = b.mujoco.filter((v): v is number => v !== null);
  console.log(
    `\nPhysics side by side: CPU ms per simulated second of the full evaluate() (median of ${b.rounds} interleaved rounds of ${EPISODE_SECONDS} s episodes run to their end, one thread)`,
  );
  console.log(
    `  commit ${b.commit}; load ${Math.min(...b.loads).toFixed(1)}-${Math.max(...b.loads).toFixed(1)}; every engine build at each encoding's solver settings; "cheaper settings": ${shortName(NEW_BUILD)} with CHEAP_SETTINGS (bench/physics.ts); before: ${shortName(OLD_BUILD)}, ${OLD_ITERATIONS} iterations, engine defaults`,
  );
  const rows: Record<string, Record<string, string>> = {};
  for (const s of b.setups) {
    const row: Record<string, string> = {};
    s.builds.forEach((v, i) => {
      row[b.builds[i]] = `${median(v).toFixed(2)} (${fmt(pairedRatio(v, b.mujoco))})`;
    });
    row['cheaper settings'] = s.cheap ? `${median(s.cheap).toFixed(2)} (${fmt(pairedRatio(s.cheap, b.mujoco))})` : '';
    row.before = s.before.length ? median(s.before).toFixed(2) : '';
    row['speed-up vs before'] = s.before.length
      ? `${(median(s.before) / Math.min(median(s.builds[0]), s.cheap ? median(s.cheap) : Infinity)).toFixed(2)}x`
      : '';
    rows[s.label] = row;
  }
  if (mj.length) rows['MuJoCo humanoid, native (peer)'] = { [b.builds[0]]: `${median(mj).toFixed(2)} (1.00x)` };
  console.table(rows);
  console.log(
    "  (in brackets: the ratio to MuJoCo native in CPU time, the median of the rounds' ratios: MuJoCo ran once in every round)",
  );

  const ratios: Record<string, Record<string, string>> = {};
  for (const s of b.setups) {
    const row: Record<string, string> = {};
    s.builds.forEach((v, i) => {
      row[`${b.builds[i]} / MuJoCo`] = fmt(pairedRatio(v, b.mujoco));
    });
    s.builds.forEach((v, i) => {
      if (i > 0) row[`${b.builds[i]} / ${b.builds[0]}`] = fmtRange(pairedRatio(v, s.builds[0]));
    });
    ratios[s.label] = row;
  }
  console.log("\nRatios, round by round (median; the range over rounds after Rapier SIMD's)");
  console.table(ratios);
  if ('line' in b.mujocoSetup)
    console.log(
      `MuJoCo, wall time (shared script, before the rounds): ${b.mujocoSetup.line}\nMuJoCo, CPU time (last round): ${b.mujocoLine}`,
    );
  else console.log(`MuJoCo: not measured: ${b.mujocoSetup.error}`);
  for (const line of keepFigures(b)) console.log(line);
  for (const s of b.setups)
    console.log(
      `  ${s.label}: ${s.iterations} iterations, ${s.solver}${s.cheapSolver ? `; cheaper settings: ${s.cheapSolver}` : ''}`,
    );
  if (b.raw) {
    console.log('\nRaw floor (walk-thesis, torques, CPU, through the engine contract):');
    b.raw.forEach((r, i) =>
      console.log(
        `  ${b.builds[i]}: raw step ${r.zeroUs.toFixed(1)} µs (zero actions), ${r.randomUs.toFixed(1)} µs (random torques); evaluate() ${r.evaluateUs.toFixed(1)} µs/step = ${(r.evaluateUs / r.randomUs).toFixed(2)}x raw`,
      ),
    );
  }
}

/** The targets against MuJoCo (walking <= 1.5x, torque <= 2.0x), for the setups this run measured. */
export function keepFigures(b: PhysicsBench): string[] {
  const setup = (key: string) => b.setups.find((s) => s.key === key);
  const verdict = (r: Ratio | null, limit: number) => (r ? (r.median <= limit ? 'meets' : 'misses') : 'not measured');
  const out = ["\nTargets against MuJoCo (medians of the rounds' ratios):"];
  for (const key of ['walking', 'torque']) {
    const s = setup(key);
    if (!s) continue;
    const rapier = pairedRatio(s.builds[0], b.mujoco);
    const target = key === 'walking' ? 1.5 : 2.0;
    out.push(
      `  ${b.builds[0]} ${key} / MuJoCo: ${fmt(rapier)} (target <= ${target.toFixed(1)}x: ${verdict(rapier, target)})`,
    );
  }
  return out;
}
