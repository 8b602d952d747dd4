/**
 * Why a reach best that stands through the judging second falls later (issue 18): simulates a run
 * file's best (or a generation/candidate) for `--seconds` (default 30) with the run's own task and
 * flag, in evaluate()'s order (sim/evaluate.ts: controller every period, then the step), and
 * prints every 0.5 s the controller's state, the feet, the centre of mass and its capture point,
 * and the torso; then a summary: when it fell, how often standing gave way to a step (the
 * capture-point step-out), how far the planted feet crept while standing, how the centre of mass
 * drifted against the feet. A diagnosis, not a test; it changes nothing.
 *
 *   npx tsx scripts/reach-hold.ts <run.json> [--seconds 30] [--every 0.5] [--generation g --candidate i]
 *        [--iterations N --pgs-iterations M]   (solver settings instead of the task's)
 *        [--quiet]                                  (summary only)
 */
import { readFileSync } from 'node:fs';
import { decodeGenome, parseRunFile, rebuildGenome } from '../src/core/runfile/index.ts';
import { getEncoding } from '../src/core/control/encodings.ts';
import { createSensors } from '../src/core/control/controller.ts';
import { PART, STANDING_HEAD_Y } from '../src/core/body/model.ts';
import { UPRIGHT_FRACTION } from '../src/core/fitness/gait-report.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine } from '../src/sim/engines.ts';
import { Episode } from '../src/sim/episode.ts';
import type { TaskConfig } from '../src/core/task.ts';
import { scenarioTasks } from '../src/core/scenario/scenarios.ts';

const argv = process.argv.slice(2);
const VALUED = new Set(['seconds', 'every', 'generation', 'candidate', 'iterations', 'pgs-iterations']);
const o = new Map<string, string>();
let file = '';
let quiet = false;
for (let i = 0; i < argv.length; i++) {
  const a = argv[i];
  if (a === '--quiet') quiet = true;
  else if (a.startsWith('--')) {
    if (!VALUED.has(a.slice(2))) fail(`unknown option ${a}`);
    if (i + 1 >= argv.length) fail(`${a} needs a value`);
    o.set(a.slice(2), argv[++i]);
  } else if (!file) file = a;
  else fail(`unexpected argument ${a}`);
}
if (!file)
  fail(
    'usage: npx tsx scripts/reach-hold.ts <run.json> [--seconds 30] [--every 0.5] [--generation g --candidate i] [--iterations N --pgs-iterations M] [--quiet]',
  );
const seconds = Number(o.get('seconds') ?? '30');
const every = Number(o.get('every') ?? '0.5');
if (!(seconds > 0 && seconds <= 120)) fail(`--seconds must be in (0, 120] (got ${o.get('seconds')})`);
if (!(every > 0)) fail(`--every must be > 0 (got ${o.get('every')})`);

function fail(msg: string): never {
  console.error(`reach-hold: ${msg}`);
  process.exit(2);
}

const STATE_NAMES = ['swing', 'landing', 'standing'];
/** The controller's private state, read for the diagnosis only (balance.ts keeps it private). */
interface Peek {
  state: number;
  swing: number;
  leg: number;
}

async function main(): Promise<void> {
  const run = parseRunFile(readFileSync(file, 'utf8'), file);
  const g = o.has('generation') ? Number(o.get('generation')) : null,
    c = o.has('candidate') ? Number(o.get('candidate')) : null;
  const genome = g !== null && c !== null ? rebuildGenome(run, g, c) : decodeGenome(run.best[0].genome);
  // A task with scenarios (a held stand among them): its first scenario's task, held for `seconds`.
  const base = scenarioTasks(run.config.task)[0];
  let task: TaskConfig = { ...base, episodeSeconds: seconds };
  if (o.has('iterations')) task = { ...task, solverIterations: Number(o.get('iterations')) };
  if (o.has('pgs-iterations'))
    task = { ...task, solver: { ...task.solver!, pgsIterations: Number(o.get('pgs-iterations')) } };
  const engine = await loadEngine(run.engine);
  // The recorded score, and the same candidate's gait report held for `seconds` (evaluate's own).
  const judged = evaluate(genome, base, engine),
    held = evaluate(genome, task, engine);
  console.log(
    `${file}: fitness ${judged.fitness.toFixed(4)} (recorded ${run.best[0].fitness.toFixed(4)}); target (${base.target.x}, ${base.target.z}) r ${base.target.radius}; standRadius ${(base.encoding as { standRadius?: number }).standRadius}; targetSpeed ${(base.encoding as { targetSpeed?: number }).targetSpeed}; solver ${task.solverIterations} iterations ${JSON.stringify(task.solver ?? {})}`,
  );
  console.log(
    `held ${seconds} s by evaluate(): fitness ${held.fitness.toFixed(4)}, upright ${held.gait.upright}${held.gait.upright ? '' : `, fell at ${(held.gait.fallSeconds ?? held.gait.seconds).toFixed(2)} s`}, ${held.steps} steps simulated`,
  );

  const enc = getEncoding(task.encoding.name);
  const controller = enc.controller(genome, task);
  const episode = new Episode(engine, task, controller),
    rw = episode.sim;
  const peek = controller as unknown as Peek;
  const sensors = createSensors();
  const hz = task.stepHz,
    total = Math.round(seconds * hz) + hz,
    printEvery = Math.max(1, Math.round(every * hz));
  const tx = base.target.x,
    tz = base.target.z;
  const fallY = UPRIGHT_FRACTION * STANDING_HEAD_Y;
  let fellAt = -1,
    stepOuts = 0,
    standings = 0,
    lastState = -1,
    standStart = -1;
  let creep = 0,
    creepTime = 0;
  // The feet and the pelvis when standing first began, and when it last stood before any fall.
  let standFrom: number[] | null = null,
    standTo: number[] | null = null;
  const prevFeet = [
    { x: NaN, z: NaN },
    { x: NaN, z: NaN },
  ];
  const first: { t: number; com: number; feet: number; d: number } = { t: -1, com: 0, feet: 0, d: 0 };
  if (!quiet)
    console.log(
      '   t  state    sw  footL (x, z)    footR (x, z)    feet apart  com-mid fwd/side  v fwd  cp-front  torso°  head  pelvis→flag',
    );
  for (let s = 0; s < total; s++) {
    episode.step();
    if (s % controller.period === 0) {
      if (peek.state !== lastState) {
        if (lastState === 2 && peek.state !== 2) stepOuts++;
        if (peek.state === 2) {
          standings++;
          standStart = s;
        }
        lastState = peek.state;
      }
    }
    const fl = rw.bodies[PART.footL].translation(),
      fr = rw.bodies[PART.footR].translation();
    // Creep: how far the feet slide while it stands in double support (both feet touching).
    if (peek.state === 2 && rw.touchesGround(PART.footL) && rw.touchesGround(PART.footR)) {
      if (Number.isFinite(prevFeet[0].x)) {
        creep +=
          Math.hypot(fl.x - prevFeet[0].x, fl.z - prevFeet[0].z) +
          Math.hypot(fr.x - prevFeet[1].x, fr.z - prevFeet[1].z);
        creepTime += 1 / hz;
      }
      prevFeet[0] = { x: fl.x, z: fl.z };
      prevFeet[1] = { x: fr.x, z: fr.z };
    } else prevFeet[0] = prevFeet[1] = { x: NaN, z: NaN };
    const head = rw.bodies[PART.head].translation();
    if (peek.state === 2 && fellAt < 0) {
      const pl = rw.bodies[PART.pelvis].translation();
      const now = [(s + 1) / hz, fl.x, fl.z, fr.x, fr.z, pl.x, pl.z, head.y];
      standFrom ??= now;
      standTo = now;
    }
    if (fellAt < 0 && head.y < fallY) fellAt = (s + 1) / hz;
    if ((s + 1) % printEvery === 0 || (fellAt > 0 && fellAt === (s + 1) / hz)) {
      episode.readSensors(sensors);
      const com = sensors.com,
        v = sensors.comVel;
      // The heading frame: the pelvis's forward direction on the ground.
      const pr = rw.bodies[PART.pelvis].rotation();
      let hx = 1 - 2 * (pr.y * pr.y + pr.z * pr.z),
        hz2 = 2 * (pr.x * pr.z - pr.w * pr.y);
      const hn = Math.hypot(hx, hz2) || 1;
      hx /= hn;
      hz2 /= hn;
      const fwd = (x: number, z: number) => x * hx + z * hz2,
        side = (x: number, z: number) => -x * hz2 + z * hx;
      const mx = (fl.x + fr.x) / 2,
        mz = (fl.z + fr.z) / 2;
      const cp = fwd(com[0], com[2]) + fwd(v[0], v[2]) * Math.sqrt(com[1] / 9.81);
      const front = Math.max(fwd(fl.x, fl.z), fwd(fr.x, fr.z));
      // Torso pitch: the torso's up axis tipped forward (+) or back (-), in degrees (a report, not a control path).
      const tr = rw.bodies[PART.chest].rotation();
      const ux = 2 * (tr.x * tr.y - tr.w * tr.z),
        uy = 1 - 2 * (tr.x * tr.x + tr.z * tr.z),
        uz = 2 * (tr.y * tr.z + tr.w * tr.x);
      const torso = (Math.atan2(fwd(ux, uz), uy) * 180) / Math.PI;
      const pel = rw.bodies[PART.pelvis].translation();
      const d = Math.hypot(pel.x - tx, pel.z - tz);
      const apart = Math.hypot(fl.x - fr.x, fl.z - fr.z);
      if (peek.state === 2 && first.t < 0) {
        first.t = (s + 1) / hz;
        first.com = fwd(com[0] - mx, com[2] - mz);
        first.feet = apart;
        first.d = d;
      }
      if (!quiet)
        console.log(
          `${((s + 1) / hz).toFixed(1).padStart(5)}  ${STATE_NAMES[peek.state].padEnd(8)} ${peek.swing ? 'R' : 'L'}  (${fl.x.toFixed(2)}, ${fl.z.toFixed(2)})  (${fr.x.toFixed(2)}, ${fr.z.toFixed(2)})  ${apart.toFixed(2).padStart(5)}  ${fwd(
            com[0] - mx,
            com[2] - mz,
          )
            .toFixed(3)
            .padStart(7)} ${side(com[0] - mx, com[2] - mz)
            .toFixed(3)
            .padStart(
              7,
            )}  ${fwd(v[0], v[2]).toFixed(2).padStart(5)}  ${(cp - front).toFixed(3).padStart(7)}  ${torso.toFixed(1).padStart(6)}  ${head.y.toFixed(2)}  ${d.toFixed(2)}${fellAt > 0 && fellAt === (s + 1) / hz ? '  FELL' : ''}`,
        );
    }
    if (fellAt > 0 && (s + 1) / hz > fellAt + 1) break;
  }
  episode.close();
  if (standFrom && standTo) {
    const [t0, lx0, lz0, rx0, rz0, px0, pz0, h0] = standFrom,
      [t1, lx1, lz1, rx1, rz1, px1, pz1, h1] = standTo;
    const span = Math.max(t1 - t0, 1e-9);
    console.log(
      `standing ${t0.toFixed(2)}-${t1.toFixed(2)} s: left foot moved ${Math.hypot(lx1 - lx0, lz1 - lz0).toFixed(2)} m (${((100 * Math.hypot(lx1 - lx0, lz1 - lz0)) / span).toFixed(1)} cm/s), right ${Math.hypot(rx1 - rx0, rz1 - rz0).toFixed(2)} m (${((100 * Math.hypot(rx1 - rx0, rz1 - rz0)) / span).toFixed(1)} cm/s); feet apart ${Math.hypot(lx0 - rx0, lz0 - rz0).toFixed(2)} -> ${Math.hypot(lx1 - rx1, lz1 - rz1).toFixed(2)} m; pelvis moved ${Math.hypot(px1 - px0, pz1 - pz0).toFixed(2)} m; head ${h0.toFixed(2)} -> ${h1.toFixed(2)} m`,
    );
  }
  console.log(
    `summary: fell ${fellAt > 0 ? `at ${fellAt.toFixed(2)} s` : `no (held ${seconds + 1} s)`}; began standing ${standings} time(s) (first at ${first.t.toFixed(1)} s, feet ${first.feet.toFixed(2)} m apart, ${first.d.toFixed(2)} m from the flag), stepped out of standing ${stepOuts} time(s); planted feet crept ${(((creep / Math.max(creepTime, 1e-9)) * 100) / 2).toFixed(1)} cm/s per foot over ${creepTime.toFixed(1)} s of double-support standing${standStart >= 0 ? `; last standing from ${(standStart / hz).toFixed(1)} s` : ''}`,
  );
}

main().catch((e: unknown) => {
  console.error(`reach-hold: ${e instanceof Error ? e.message : String(e)}`);
  process.exit(1);
});
