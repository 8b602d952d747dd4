/**
 * `npm run filmstrip -- <run file> <out.png> [flags]` (`--help`; docs/headless.md): a side view
 * of one candidate (default: the run's best), re-simulated with its recorded poses through the
 * episode and the judging second, drawn as a stick figure every `--every` seconds into one PNG.
 * The episode is the run's own (a scenario of it), or the judge's pushed walk of a push seed, its
 * flat, uphill or bumps episode, or its pushed stand from a direction (core/filmstrip/conditions.ts
 * takes them from the judge's code, so the picture shows the episode `npm run judge` scores);
 * `--seconds` runs it longer. The candidate is first replayed on the run's own task and compared
 * with the file, as the judge does. Left limbs dark, right limbs light, the judging second orange,
 * the pose at each push's start red with an arrow along the push, the last pose (the end or the
 * fall) drawn too; the ground (a slope, bumps) with a tick every metre; the caption (what, under
 * which conditions, what came of it) printed and written over the picture.
 * Exit 0 drawn, 1 internal failure, 2 bad usage or a file that cannot be read or written.
 */
import { writeFileSync } from 'node:fs';
import { basename } from 'node:path';
import { formatGaitReport } from '../src/core/fitness/gait-report.ts';
import { groundHeight, groundModel } from '../src/core/scenario/ground.ts';
import { PART, PARTS, type PartName } from '../src/core/body/model.ts';
import { FRAME_FLOATS, POSE_STRIDE } from '../src/core/body/pose.ts';
import { FILMSTRIP_USAGE, parseFilmstripArgs } from '../src/core/filmstrip/args.ts';
import { filmEpisode, pushesText, type FilmEpisode } from '../src/core/filmstrip/conditions.ts';
import { standSearchTask } from '../src/core/judge/sections.ts';
import { replayCandidate, ReplayError } from '../src/core/runfile/replay.ts';
import { ArgvError } from '../src/core/util/argv.ts';
import { evaluate, type EvalRecording } from '../src/sim/evaluate.ts';
import { loadEngine } from '../src/sim/engines.ts';
import { Canvas, TEXT_HEIGHT, textWidth, type Colour } from './lib/png-canvas.ts';
import { loadRun } from './lib/load-run.ts';

const PX_PER_M = 90;
const MARGIN = 20;
const TITLE_SCALE = 2;
const TITLE_LINE = TEXT_HEIGHT * TITLE_SCALE + 6;

/** A part's long axis in the world: its local y (or x for the feet), scaled to half its length. */
function segment(poses: Float32Array, frame: number, part: number): [number, number, number, number] {
  const o = frame * FRAME_FLOATS + part * POSE_STRIDE;
  const px = poses[o],
    py = poses[o + 1],
    x = poses[o + 3],
    y = poses[o + 4],
    z = poses[o + 5],
    w = poses[o + 6];
  const s = PARTS[part].shape;
  const foot = PARTS[part].name.startsWith('foot');
  const half = s.kind === 'box' ? (foot ? s.hx : s.hy) : s.kind === 'capsule' ? s.halfHeight + s.radius : s.radius;
  // Local x or y axis rotated into the world (x and y components: a side view).
  const ax = foot ? 1 - 2 * (y * y + z * z) : 2 * (x * y - w * z);
  const ay = foot ? 2 * (x * y + w * z) : 1 - 2 * (x * x + z * z);
  return [px - ax * half, py - ay * half, px + ax * half, py + ay * half];
}

const DARK = [40, 60, 120] as const,
  LIGHT = [120, 160, 230] as const,
  TRUNK = [30, 30, 30] as const,
  JUDGE = [200, 90, 40] as const,
  PUSH = [220, 20, 40] as const,
  GREY = [150, 150, 150] as const;
const LEFT: PartName[] = ['upperArmL', 'forearmL', 'handL', 'thighL', 'shinL', 'footL'];
const RIGHT: PartName[] = ['upperArmR', 'forearmR', 'handR', 'thighR', 'shinR', 'footR'];
const TRUNK_PARTS: PartName[] = ['pelvis', 'abdomen', 'chest', 'neck'];

/** The episode's frames, then the judging second's (its frame 0 repeats the episode's last pose). */
function allFrames(r: EvalRecording): { all: Float32Array; episode: number; total: number } {
  const episode = r.poses.length / FRAME_FLOATS,
    extra = Math.max(0, r.extraPoses.length / FRAME_FLOATS - 1);
  const all = new Float32Array((episode + extra) * FRAME_FLOATS);
  all.set(r.poses);
  if (extra > 0) all.set(r.extraPoses.subarray(FRAME_FLOATS), r.poses.length);
  return { all, episode, total: episode + extra };
}

/** The picture: the figures every `every` s (spread apart by `spread` m a pose), the pushes, the title lines. */
function draw(r: EvalRecording, e: FilmEpisode, every: number, spread: number, title: string[]): Canvas {
  const { all, episode, total } = allFrames(r);
  const hz = e.task.stepHz,
    stride = Math.max(1, Math.round(every * hz));
  const offset = (f: number) => (spread * f) / stride;
  const pushFrames = e.pushes.map((p) => Math.round(p.at * hz)).filter((f) => f < total);
  const frames = new Set<number>(pushFrames);
  for (let f = 0; f < total; f += stride) frames.add(f);
  // The last pose too: the end of the judging second, or the fall that ended the episode.
  frames.add(total - 1);
  const drawn = [...frames].sort((a, b) => a - b);
  // The ground under the walk: a slope or bumps along the start's line (not drawn where the poses
  // are spread apart, since x is then not where they are).
  const model = groundModel(e.task);
  const z0 = all[PART.pelvis * POSE_STRIDE + 2];
  const showGround = spread === 0 || model.kind === 'flat';
  const groundAt = (x: number) => (model.kind === 'flat' ? 0 : groundHeight(model, x, z0));
  let minX = Infinity,
    maxX = -Infinity,
    lowY = 0,
    highY = 1.9;
  for (const f of drawn) {
    // Every part's centre (a fallen body reaches past its pelvis).
    for (let k = 0; k < PARTS.length; k++) {
      const x = all[f * FRAME_FLOATS + k * POSE_STRIDE] + offset(f);
      minX = Math.min(minX, x);
      maxX = Math.max(maxX, x);
      const y = all[f * FRAME_FLOATS + k * POSE_STRIDE + 1];
      lowY = Math.min(lowY, y - 0.1);
      highY = Math.max(highY, y + 0.15);
    }
  }
  if (showGround)
    for (let x = minX - 0.5; x <= maxX + 0.5; x += 0.05) {
      lowY = Math.min(lowY, groundAt(x));
      highY = Math.max(highY, groundAt(x) + 1.9);
    }
  const top = MARGIN + title.length * TITLE_LINE;
  const width = Math.max(
      Math.ceil((maxX - minX + 1) * PX_PER_M) + 2 * MARGIN,
      Math.max(...title.map((l) => textWidth(l.length, TITLE_SCALE))) + 2 * MARGIN,
    ),
    height = top + Math.ceil((highY - lowY) * PX_PER_M) + MARGIN + TEXT_HEIGHT + 12;
  const c = new Canvas(width, height);
  title.forEach((l, k) => c.text(MARGIN, MARGIN + k * TITLE_LINE, l, TRUNK, TITLE_SCALE));
  const bottom = height - MARGIN - TEXT_HEIGHT - 12;
  const X = (x: number) => MARGIN + (x - minX + 0.5) * PX_PER_M,
    Y = (y: number) => bottom - (y - lowY) * PX_PER_M;
  const worldX = (px: number) => minX - 0.5 + (px - MARGIN) / PX_PER_M;
  if (showGround) {
    for (let px = 0; px < width - 1; px++)
      c.line(px, Y(groundAt(worldX(px))), px + 1, Y(groundAt(worldX(px + 1))), 0.6, GREY);
    // Metre ticks only where the figures stand where they were (spread apart, x is not distance).
    if (spread === 0)
      for (let m = Math.ceil(minX - 0.5); m <= maxX + 0.5; m++)
        c.line(X(m), Y(groundAt(m)), X(m), Y(groundAt(m)) + 6, 0.6, GREY);
  }
  let labelEnd = -Infinity;
  for (const f of drawn) {
    const push = pushFrames.includes(f);
    const judged = f >= episode;
    const dx = offset(f);
    const colour = (own: Colour) => (push ? PUSH : judged ? JUDGE : own);
    const limbs = (names: PartName[], col: Colour) => {
      for (const n of names) {
        const [x0, y0, x1, y1] = segment(all, f, PART[n]);
        c.line(X(x0 + dx), Y(y0), X(x1 + dx), Y(y1), 1.6, colour(col));
      }
    };
    limbs(RIGHT, LIGHT);
    limbs(TRUNK_PARTS, TRUNK);
    limbs(LEFT, DARK);
    const h = f * FRAME_FLOATS + PART.head * POSE_STRIDE;
    c.dot(X(all[h] + dx), Y(all[h + 1]), 0.095 * PX_PER_M * 0.8, colour(TRUNK));
    // Under the figure, its time (when there is room beside the last label).
    const p = f * FRAME_FLOATS + PART.pelvis * POSE_STRIDE;
    const label = `${(f / hz).toFixed(1)}`;
    const lx = Math.round(X(all[p] + dx) - textWidth(label.length) / 2);
    if (lx > labelEnd + 4) {
      c.text(lx, bottom + 10, label, push ? PUSH : judged ? JUDGE : GREY);
      labelEnd = lx + textWidth(label.length);
    }
  }
  // Each push: an arrow at pelvis height along the push's side-view (x) part, from its start pose.
  for (const [k, f] of pushFrames.entries()) {
    const p = e.pushes[k];
    const o = f * FRAME_FLOATS + PART.pelvis * POSE_STRIDE;
    const x = X(all[o] + offset(f)),
      y = Y(all[o + 1]);
    const len = (Math.hypot(p.force.x, p.force.z) / 250) * 0.5 * PX_PER_M;
    const along = Math.hypot(p.force.x, p.force.z) > 0 ? p.force.x / Math.hypot(p.force.x, p.force.z) : 0;
    const x0 = x - along * len;
    c.line(x0, y, x, y, 1.2, PUSH);
    if (along !== 0) {
      const s = Math.sign(along) * 6;
      c.line(x - s, y - 5, x, y, 1.2, PUSH);
      c.line(x - s, y + 5, x, y, 1.2, PUSH);
    } else c.dot(x, y, 4, PUSH);
  }
  return c;
}

async function main(argv: string[]): Promise<number> {
  const a = parseFilmstripArgs(argv);
  if (a.help) {
    process.stdout.write(`${FILMSTRIP_USAGE}\n`);
    return 0;
  }
  const run = loadRun(a.file, 'draw');
  const g = a.generation ?? run.best[0].generation,
    i = a.candidate ?? run.best[0].candidate;
  const engine = await loadEngine(run.engine);
  // The candidate on the run's own task, compared with what the file records (as the judge does).
  let o;
  try {
    o = await replayCandidate(run, g, i, {
      evaluateRecorded: async (task, genome) => evaluate(genome, task, engine, { record: true }),
    });
  } catch (e) {
    if (!(e instanceof ReplayError)) throw e;
    const flag = e.field === 'generation' ? `--generation ${g}` : e.field === 'candidate' ? `--candidate ${i}` : a.file;
    throw new ArgvError(`${flag}: ${e.message}`);
  }
  const reproduced = o.verdict.reproduced && o.verbatimMatch !== false;
  if (!reproduced)
    process.stderr.write(
      `filmstrip: warning: ${a.file} generation ${g} candidate ${i} does not replay to what the file records (${o.verdict.differences.join(', ') || 'best genome'}): recorded fitness ${o.recorded.fitness}, re-simulated ${o.result.fitness + 0}; the picture shows what this build makes of its genome\n`,
    );
  const task = run.config.task;
  const standTrace =
    a.standPush !== null ? evaluate(o.genome, standSearchTask(task), engine, { record: true }).gaitTrace : undefined;
  const ep = filmEpisode(task, a, standTrace);
  // The run's own first episode is the replay's recording; any other is simulated here.
  const own =
    a.pushSeed === null && a.judged === null && a.standPush === null && (a.scenario ?? 0) === 0 && a.seconds === null;
  const r = own ? o.result : evaluate(o.genome, ep.task, engine, { record: true });
  const who = `${basename(a.file)}, generation ${g}, candidate ${i}, fitness ${o.recorded.fitness}${reproduced ? ' (replays bit for bit)' : ' (DOES NOT REPLAY: see stderr)'}`;
  const outcome = `${formatGaitReport(r.gait)}; a pose every ${a.every} s${a.spread ? `, ${a.spread} m apart` : ''}, the judging second in orange`;
  const title = [who, ep.what, pushesText(ep), outcome];
  const c = draw(r, ep, a.every, a.spread, title);
  try {
    writeFileSync(a.out, c.png({ Title: title.join('; '), Software: 'npm run filmstrip' }));
  } catch (e) {
    throw new ArgvError(
      `${a.out}: cannot write the picture (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`,
    );
  }
  process.stdout.write(`${a.out}: ${title.join('; ')}\n`);
  return 0;
}

main(process.argv.slice(2)).then(
  (code) => {
    process.exitCode = code;
  },
  (e: unknown) => {
    process.stderr.write(`error: ${e instanceof Error ? e.message : String(e)}\n`);
    process.exitCode = e instanceof ArgvError ? 2 : 1;
  },
);
