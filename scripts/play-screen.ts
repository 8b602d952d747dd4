/**
 * Play mode's tries without a browser (issue 18): the page's play worker runs a LiveSession
 * (sim/live-session.ts); this runs the same session in Node, pushes and steers it at chosen
 * simulated times, and prints per try what scripts/play-tries.ts measures in the page (upright
 * 5 s after the default push on the pelvis from behind, the left, the right; a flag moved 90
 * degrees to its side reached within 15 s). In the page the same inputs land a few steps
 * earlier or later (the worker is asked for wall time's steps), so this screens walkers and
 * settings quickly; the page's figures are play-tries'.
 *
 *   npx tsx scripts/play-screen.ts <run.json> [--speed 0.5] [--newtons 200] [--tries 5] [--flag-distance 3] [--scenario 0]
 */
import { readFileSync } from 'node:fs';
import { decodeGenome, parseRunFile } from '../src/core/runfile/index.ts';
import { PART } from '../src/core/body/model.ts';
import { POSE_STRIDE } from '../src/core/body/pose.ts';
import { LiveSession } from '../src/sim/live-session.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';

let engine: Engine;

const argv = process.argv.slice(2);
const VALUED = new Set(['speed', 'newtons', 'tries', 'flag-distance', 'scenario', 'seconds']);
const o = new Map<string, string>();
let file = '';
for (let i = 0; i < argv.length; i++) {
  const a = argv[i];
  if (a.startsWith('--')) {
    if (!VALUED.has(a.slice(2)) || i + 1 >= argv.length) fail(`bad option ${a}`);
    o.set(a.slice(2), argv[++i]);
  } else file = a;
}
if (!file)
  fail(
    'usage: npx tsx scripts/play-screen.ts <run.json> [--speed S|off] [--newtons 200] [--seconds 0.2] [--tries 5] [--flag-distance 3] [--scenario 0]',
  );
const speedArg = o.get('speed');
const newtons = Number(o.get('newtons') ?? '200'),
  pushSeconds = Number(o.get('seconds') ?? '0.2');
const tries = Number(o.get('tries') ?? '5'),
  dist = Number(o.get('flag-distance') ?? '3'),
  scenario = Number(o.get('scenario') ?? '0');
function fail(msg: string): never {
  console.error(`play-screen: ${msg}`);
  process.exit(2);
}

function heading(pose: Float32Array): { x: number; z: number } {
  const p = PART.pelvis * POSE_STRIDE,
    x = pose[p + 3],
    y = pose[p + 4],
    z = pose[p + 5],
    w = pose[p + 6];
  const hx = 1 - 2 * (y * y + z * z),
    hz = 2 * (x * z - w * y),
    n = Math.hypot(hx, hz);
  return { x: hx / n, z: hz / n };
}

async function main(): Promise<void> {
  const run = parseRunFile(readFileSync(file, 'utf8'), file);
  const genome = decodeGenome(run.best[0].genome);
  engine = await loadEngine(run.engine);
  const hz = run.config.task.stepHz;
  const open = (): LiveSession => {
    const s = new LiveSession(engine, genome, run.config.task, scenario);
    if (speedArg !== undefined) s.steer(null, speedArg === 'off' ? null : Number(speedArg));
    return s;
  };
  const until = (s: LiveSession, t: number, stop: () => boolean = () => false): boolean => {
    let fell = false;
    while (s.step < Math.round(t * hz)) {
      s.advance(1);
      if (s.fallen()) {
        fell = true;
        break;
      }
      if (stop()) break;
    }
    return fell;
  };
  const pelvis = (s: LiveSession) => {
    const p = s.pose();
    return { x: p[PART.pelvis * POSE_STRIDE], z: p[PART.pelvis * POSE_STRIDE + 2], h: heading(p) };
  };
  console.log(
    `${file}: best (generation ${run.best[0].generation}); speed ${speedArg ?? "the task's"}; push ${newtons} N for ${pushSeconds} s`,
  );
  for (const side of ['behind', 'left', 'right'] as const) {
    const out: string[] = [];
    let ok = 0;
    for (let k = 0; k < tries; k++) {
      const s = open();
      const at = 3 + 0.37 * k;
      let fell = until(s, at);
      if (!fell) {
        const { h } = pelvis(s);
        const dx = side === 'behind' ? h.x : side === 'left' ? -h.z : h.z,
          dz = side === 'behind' ? h.z : side === 'left' ? h.x : -h.x;
        s.push(PART.pelvis, { x: dx * newtons, y: 0, z: dz * newtons }, pushSeconds);
        const t0 = s.step / hz;
        fell = until(s, t0 + 5);
        out.push(fell ? `fell ${(s.step / hz - t0).toFixed(1)} s after` : 'upright');
        if (!fell) ok++;
      } else out.push(`fell before the push (${(s.step / hz).toFixed(1)} s)`);
      s.free();
    }
    console.log(`push from ${side}: ${ok} of ${tries} (${out.join('; ')})`);
  }
  for (const side of [1, -1]) {
    const out: string[] = [];
    let ok = 0;
    for (let k = 0; k < tries; k++) {
      const s = open();
      let fell = until(s, 2 + 0.37 * k);
      const p = pelvis(s),
        t0 = s.step / hz;
      const fx = p.x + dist * side * p.h.z,
        fz = p.z - dist * side * p.h.x;
      s.steer({ x: fx, z: fz });
      let d = 0;
      if (!fell)
        fell = until(s, t0 + 15, () => {
          const q = pelvis(s);
          d = Math.hypot(q.x - fx, q.z - fz);
          return d < 0.5;
        });
      const q = pelvis(s);
      d = Math.hypot(q.x - fx, q.z - fz);
      const reached = !fell && d < 0.5;
      if (reached) ok++;
      out.push(
        reached
          ? `${(s.step / hz - t0).toFixed(1)} s`
          : fell
            ? `fell after ${(s.step / hz - t0).toFixed(1)} s (${d.toFixed(1)} m)`
            : `${d.toFixed(1)} m away at 15 s`,
      );
      s.free();
    }
    console.log(`flag ${dist} m to its ${side > 0 ? 'left' : 'right'}: ${ok} of ${tries} (${out.join('; ')})`);
  }
}
main().catch((e: unknown) => {
  console.error(`play-screen: ${e instanceof Error ? e.message : String(e)}`);
  process.exit(1);
});
