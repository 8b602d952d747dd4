/**
 * Lab: the project's ragdoll on the single-thread WASM SIMD, cross-platform-deterministic Jolt
 * build made by scripts/jolt/build.sh (vendor/jolt/), against Rapier SIMD through the project's
 * own world builder (sim/world.ts), in CPU time per simulated second.
 *
 * Both engines get the same episode: the motor encoding's task (the reach preset with a new pose
 * every 0.1 s, as bench/physics.ts's motor setup), 60 Hz, flat ground, and every 0.1 s new motor
 * targets drawn uniformly within each joint's range from a seeded stream (core/util/rng.ts).
 * The Jolt ragdoll copies what world.ts builds: the 17 parts' shapes, masses, centres and
 * anchors (core/body/model.ts), joint limits (hinges as Jolt hinges, ball joints as six-DOF
 * constraints with pyramid swing limits, which may be asymmetric), position motors with the same
 * stiffness, damping and torque caps (world.ts motorGains and the task's motor strengths), the
 * distal armature, angular damping, friction and no collisions between jointed neighbours. It
 * is a lab, not an engine family: no foot contacts, no controllers, no evaluate().
 *
 * Rounds interleave the engines (same seed within a round), the table gives medians of CPU ms
 * per simulated second; then a determinism check: the final states' hash of each engine twice
 * in this process and once in a second Node process.
 *
 *   nice -n 10 npx tsx bench/jolt-lab.ts [--rounds 18] [--seconds 10] [--seed 1] [--jolt 10/2,4/1]
 *   npx tsx bench/jolt-lab.ts --hashes      (prints the hashes only: the second process)
 */
import { spawnSync } from 'node:child_process';
import { cpus, loadavg } from 'node:os';
import { initPhysics, engineId } from '../src/sim/engines.ts';
import { buildWorld } from '../src/sim/world.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { JOINT_RANGES } from '../src/core/body/joints.ts';
import { JOINTS, PART_COUNT, PARTS } from '../src/core/body/model.ts';
import { Rng } from '../src/core/util/rng.ts';
import { Hasher } from '../src/core/util/hash.ts';
import { median } from './stats.ts';
import { loadJolt, buildJoltRagdoll, JOLT_BUILD, type JoltModule, type JoltSolver } from '../src/sim/jolt/ragdoll.ts';

const arg = (name: string, dflt: number): number => {
  const i = process.argv.indexOf(`--${name}`);
  if (i < 0) return dflt;
  const v = Number(process.argv[i + 1]);
  if (!Number.isFinite(v) || v <= 0) throw new Error(`bench/jolt-lab.ts: --${name} needs a positive number, got "${process.argv[i + 1]}"`);
  return v;
};

const TASK: TaskConfig = resolveTask({ preset: 'reach', encoding: { name: 'motor', holdSteps: 6 } });
const HOLD = 6; // steps between new targets: 0.1 s at 60 Hz

/**
 * Jolt's solver settings tried (--jolt velocity/position,...): by default its own defaults, and
 * Rapier's iteration count for the motor task.
 */
const JOLT_SPEC = process.argv.includes('--jolt') ? process.argv[process.argv.indexOf('--jolt') + 1] ?? '' : `10/2,${TASK.solverIterations}/1`;
const JOLT_SOLVERS: Array<[string, JoltSolver]> = (() => {
  return JOLT_SPEC.split(',').map((pair): [string, JoltSolver] => {
    const m = /^(\d+)\/(\d+)$/.exec(pair);
    if (!m || Number(m[1]) < 1 || Number(m[2]) < 0) throw new Error(`bench/jolt-lab.ts: --jolt takes velocity/position step pairs like 10/2,4/1; got "${pair}"`);
    return [`Jolt SIMD det, ${m[1]} velocity / ${m[2]} position steps`, { velocitySteps: Number(m[1]), positionSteps: Number(m[2]) }];
  });
})();

/** The episode's targets: every HOLD steps a fresh draw within each joint range (3 per part). */
function targetStream(seed: number): (step: number, out: Float32Array) => boolean {
  const rng = Rng.from(seed, 'jolt-lab-targets');
  return (step, out) => {
    if (step % HOLD !== 0) return false;
    for (let k = 0; k < PART_COUNT * 3; k++) out[k] = rng.range(JOINT_RANGES[k * 2], JOINT_RANGES[k * 2 + 1]);
    return true;
  };
}

interface Body { translation(): { x: number; y: number; z: number }; rotation(): { x: number; y: number; z: number; w: number }; linvel(): { x: number; y: number; z: number }; angvel(): { x: number; y: number; z: number } }
interface Sim { bodies: readonly Body[]; setMotorTargets(t: Float32Array): void; step(): void; free(): void }

/** The largest distance between a joint's anchor as its parent and its child carry it. */
function worstAnchorGap(sim: Sim): number {
  let worst = 0;
  for (const j of JOINTS) {
    const end = (i: number): number[] => {
      const b = sim.bodies[i], p = b.translation(), { x, y, z, w } = b.rotation(), c = PARTS[i].center;
      const v = [j.anchor[0] - c[0], j.anchor[1] - c[1], j.anchor[2] - c[2]];
      // v + 2w(q x v) + 2 q x (q x v)
      const cx = y * v[2] - z * v[1], cy = z * v[0] - x * v[2], cz = x * v[1] - y * v[0];
      return [p.x + v[0] + 2 * (w * cx + y * cz - z * cy), p.y + v[1] + 2 * (w * cy + z * cx - x * cz), p.z + v[2] + 2 * (w * cz + x * cy - y * cx)];
    };
    const a = end(j.parent), b = end(j.child);
    worst = Math.max(worst, Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
  }
  return worst;
}

/** Per step, the worst anchor gap over an episode (joint integrity, as tests/joint-integrity.test.ts measures it). */
function gaps(make: () => Sim, seed: number, seconds: number): number[] {
  const next = targetStream(seed), target = new Float32Array(PART_COUNT * 3), out: number[] = [];
  const sim = make();
  for (let s = 0; s < Math.round(seconds * TASK.stepHz); s++) {
    if (next(s, target)) sim.setMotorTargets(target);
    sim.step();
    out.push(worstAnchorGap(sim));
  }
  sim.free();
  return out;
}

/** Hash of every part's position, rotation and velocities (float32 bits). */
function stateHash(sim: Sim): string {
  const h = new Hasher();
  for (const b of sim.bodies) {
    const t = b.translation(), q = b.rotation(), v = b.linvel(), w = b.angvel();
    for (const x of [t.x, t.y, t.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z]) h.f32bits(x);
  }
  return h.hex();
}

/** One episode: CPU ms per simulated second and the final state's hash. */
function episode(make: () => Sim, seed: number, seconds: number): { msPerSimS: number; hash: string } {
  const steps = Math.round(seconds * TASK.stepHz);
  const next = targetStream(seed);
  const target = new Float32Array(PART_COUNT * 3);
  const t0 = process.cpuUsage();
  const sim = make();
  for (let s = 0; s < steps; s++) {
    if (next(s, target)) sim.setMotorTargets(target);
    sim.step();
  }
  const dt = process.cpuUsage(t0);
  const hash = stateHash(sim);
  sim.free();
  return { msPerSimS: (dt.user + dt.system) / 1000 / seconds, hash };
}

type Runner = [string, () => Sim];
async function runners(): Promise<Runner[]> {
  await initPhysics('@dimforge/rapier3d-simd-compat');
  const J: JoltModule = await loadJolt();
  return [
    [`Rapier SIMD (${engineId()}), world.ts`, () => buildWorld(TASK)],
    ...JOLT_SOLVERS.map(([label, solver]): Runner => [label, () => buildJoltRagdoll(J, TASK, solver)]),
  ];
}

function hashes(rs: Runner[], seed: number, seconds: number): string[] {
  return rs.map(([, make]) => episode(make, seed, seconds).hash);
}

async function main(): Promise<void> {
  const rounds = arg('rounds', 18), seconds = arg('seconds', 10), seed = arg('seed', 1);
  const rs = await runners();
  if (process.argv.includes('--hashes')) {
    console.log(JSON.stringify(hashes(rs, seed, seconds)));
    return;
  }
  console.log(`jolt lab: ${rounds} interleaved rounds of ${seconds} s episodes, 60 Hz, new motor targets every 0.1 s; Jolt build ${JOLT_BUILD}`);
  console.log(`load before: ${loadavg().map((l) => l.toFixed(2)).join(' ')} on ${cpus().length} cores`);
  episode(rs[0][1], seed, 1); // warm-up: JIT and first WASM calls
  for (const [, make] of rs.slice(1)) episode(make, seed, 1);
  const ms: number[][] = rs.map(() => []);
  for (let r = 0; r < rounds; r++) {
    // Alternate which engine goes first, so neither always runs on a freshly idle core.
    const order = rs.map((_, i) => i);
    if (r % 2) order.reverse();
    for (const i of order) ms[i].push(episode(rs[i][1], seed + r, seconds).msPerSimS);
  }
  const base = median(ms[0]);
  console.log('\nCPU ms per simulated second (median; min-max):');
  rs.forEach(([label], i) => {
    const m = median(ms[i]);
    console.log(`  ${label.padEnd(58)} ${m.toFixed(2).padStart(6)}  (${Math.min(...ms[i]).toFixed(2)}-${Math.max(...ms[i]).toFixed(2)})  ${(m / base).toFixed(2)}x Rapier`);
  });
  console.log(`load after: ${loadavg().map((l) => l.toFixed(2)).join(' ')}`);

  // Joint integrity: per step the worst anchor gap, over 3 episodes.
  console.log(`\njoint anchor gap per step (3 episodes of ${seconds} s, seeds ${seed}-${seed + 2}): p50 / p99 / worst`);
  for (const [label, make] of rs) {
    const g = [0, 1, 2].flatMap((k) => gaps(make, seed + k, seconds)).sort((x, y) => x - y);
    const q = (f: number) => (g[Math.min(g.length - 1, Math.floor(f * g.length))] * 100).toFixed(2);
    console.log(`  ${label.padEnd(58)} ${q(0.5)} / ${q(0.99)} / ${(g[g.length - 1] * 100).toFixed(2)} cm`);
  }

  // Determinism: the same episode twice here and once in another Node process.
  const a = hashes(rs, seed, seconds), b = hashes(rs, seed, seconds);
  const child = spawnSync(process.execPath, [...process.execArgv, process.argv[1], '--hashes', '--seed', String(seed), '--seconds', String(seconds), '--jolt', JOLT_SPEC], { encoding: 'utf8' });
  if (child.status !== 0) throw new Error(`bench/jolt-lab.ts: the second process failed: ${child.stderr}`);
  const c = JSON.parse(child.stdout.trim().split('\n').pop()!) as string[];
  console.log(`\nfinal-state hashes (seed ${seed}, ${seconds} s): this process twice, then a second process`);
  rs.forEach(([label], i) => {
    const same = a[i] === b[i] && a[i] === c[i];
    console.log(`  ${label.padEnd(58)} ${a[i]} ${b[i]} ${c[i]}  ${same ? 'identical' : 'DIFFER'}`);
  });
  const jolt = rs.slice(1).map((_, k) => a[k + 1]);
  console.log(`  Jolt solver settings give ${new Set(jolt).size === jolt.length ? 'different' : 'some equal'} trajectories (as they should: they are different settings)`);
  if (rs.some((_, i) => a[i] !== b[i] || a[i] !== c[i])) process.exitCode = 1;
}

await main();
