/**
 * `npm run filmstrip -- <run file> <out.png> [--generation g --candidate i] [--every s]`: a side
 * view of one candidate (default: the run's best), re-simulated with its recorded poses through
 * the episode and the judging second, drawn as a stick figure every `every` seconds (default
 * 0.5) into one PNG. Left limbs dark, right limbs light; a tick on the ground every metre.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { deflateSync } from 'node:zlib';
import { decodeGenome, parseRunFile, rebuildGenome } from '../src/core/runfile/index.ts';
import { formatGaitReport } from '../src/core/fitness/gait-report.ts';
import { PART, PARTS, type PartName } from '../src/core/body/model.ts';
import { FRAME_FLOATS, POSE_STRIDE } from '../src/core/body/pose.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';

let engine: Engine;

const PX_PER_M = 90;
const MARGIN = 20;

function args(argv: string[]): {
  file: string;
  out: string;
  generation: number | null;
  candidate: number | null;
  every: number;
} {
  const pos: string[] = [];
  const opt: Record<string, number> = {};
  for (let i = 0; i < argv.length; i++) {
    if (argv[i].startsWith('--')) opt[argv[i].slice(2)] = Number(argv[++i]);
    else pos.push(argv[i]);
  }
  if (pos.length !== 2)
    throw new Error('usage: npm run filmstrip -- <run file> <out.png> [--generation g --candidate i] [--every s]');
  return {
    file: pos[0],
    out: pos[1],
    generation: opt.generation ?? null,
    candidate: opt.candidate ?? null,
    every: opt.every ?? 0.5,
  };
}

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

class Canvas {
  readonly data: Uint8Array;
  constructor(
    readonly width: number,
    readonly height: number,
  ) {
    this.data = new Uint8Array(width * height * 3).fill(255);
  }
  dot(cx: number, cy: number, r: number, c: readonly number[]): void {
    for (let y = Math.floor(cy - r); y <= Math.ceil(cy + r); y++) {
      for (let x = Math.floor(cx - r); x <= Math.ceil(cx + r); x++) {
        if (x < 0 || y < 0 || x >= this.width || y >= this.height || (x - cx) ** 2 + (y - cy) ** 2 > r * r) continue;
        this.data.set(c, (y * this.width + x) * 3);
      }
    }
  }
  line(x0: number, y0: number, x1: number, y1: number, r: number, c: readonly number[]): void {
    const n = Math.max(1, Math.ceil(Math.hypot(x1 - x0, y1 - y0)));
    for (let i = 0; i <= n; i++) this.dot(x0 + ((x1 - x0) * i) / n, y0 + ((y1 - y0) * i) / n, r, c);
  }
  png(): Buffer {
    const raw = Buffer.alloc((this.width * 3 + 1) * this.height);
    for (let y = 0; y < this.height; y++)
      Buffer.from(this.data.buffer, y * this.width * 3, this.width * 3).copy(raw, y * (this.width * 3 + 1) + 1);
    const chunk = (type: string, body: Buffer) => {
      const head = Buffer.alloc(8);
      head.writeUInt32BE(body.length, 0);
      head.write(type, 4, 'ascii');
      const crc = Buffer.alloc(4);
      crc.writeUInt32BE(crc32(Buffer.concat([head.subarray(4), body])), 0);
      return Buffer.concat([head, body, crc]);
    };
    const ihdr = Buffer.alloc(13);
    ihdr.writeUInt32BE(this.width, 0);
    ihdr.writeUInt32BE(this.height, 4);
    ihdr[8] = 8;
    ihdr[9] = 2; // 8-bit RGB
    return Buffer.concat([
      Buffer.from([137, 80, 78, 71, 13, 10, 26, 10]),
      chunk('IHDR', ihdr),
      chunk('IDAT', deflateSync(raw)),
      chunk('IEND', Buffer.alloc(0)),
    ]);
  }
}

const CRC_TABLE = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
function crc32(b: Buffer): number {
  let c = 0xffffffff;
  for (const x of b) c = CRC_TABLE[(c ^ x) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

const DARK = [40, 60, 120] as const,
  LIGHT = [120, 160, 230] as const,
  TRUNK = [30, 30, 30] as const,
  JUDGE = [200, 90, 40] as const;
const LEFT: PartName[] = ['upperArmL', 'forearmL', 'handL', 'thighL', 'shinL', 'footL'];
const RIGHT: PartName[] = ['upperArmR', 'forearmR', 'handR', 'thighR', 'shinR', 'footR'];
const TRUNK_PARTS: PartName[] = ['pelvis', 'abdomen', 'chest', 'neck'];

async function main(): Promise<void> {
  const a = args(process.argv.slice(2));
  const run = parseRunFile(readFileSync(a.file, 'utf8'), a.file);
  const best = run.best[0];
  const g = a.generation ?? best.generation,
    i = a.candidate ?? best.candidate;
  const genome = a.generation === null ? decodeGenome(best.genome) : rebuildGenome(run, g, i);
  engine = await loadEngine(run.engine);
  const r = evaluate(genome, run.config.task, engine, { record: true });
  // Episode frames, then the judging second (its frame 0 repeats the episode's last pose).
  const frames = r.poses.length / FRAME_FLOATS,
    extra = Math.max(0, r.extraPoses.length / FRAME_FLOATS - 1);
  const all = new Float32Array((frames + extra) * FRAME_FLOATS);
  all.set(r.poses);
  all.set(r.extraPoses.subarray(FRAME_FLOATS), r.poses.length);
  const hz = run.config.task.stepHz,
    stepEvery = Math.round(a.every * hz);
  let minX = Infinity,
    maxX = -Infinity;
  for (let f = 0; f < frames + extra; f++) {
    const x = all[f * FRAME_FLOATS + PART.pelvis * POSE_STRIDE];
    minX = Math.min(minX, x);
    maxX = Math.max(maxX, x);
  }
  const width = Math.ceil((maxX - minX + 1) * PX_PER_M) + 2 * MARGIN,
    height = Math.ceil(1.9 * PX_PER_M) + 2 * MARGIN;
  const c = new Canvas(width, height);
  const X = (x: number) => MARGIN + (x - minX + 0.5) * PX_PER_M,
    Y = (y: number) => height - MARGIN - y * PX_PER_M;
  c.line(0, Y(0), width, Y(0), 0.6, [150, 150, 150]);
  for (let m = Math.ceil(minX - 0.5); m <= maxX + 0.5; m++) c.line(X(m), Y(0), X(m), Y(0) + 6, 0.6, [150, 150, 150]);
  for (let f = 0; f < frames + extra; f += stepEvery) {
    const judged = f >= frames;
    const draw = (names: PartName[], col: readonly number[]) => {
      for (const n of names) {
        const [x0, y0, x1, y1] = segment(all, f, PART[n]);
        c.line(X(x0), Y(y0), X(x1), Y(y1), 1.6, judged ? JUDGE : col);
      }
    };
    draw(RIGHT, LIGHT);
    draw(TRUNK_PARTS, TRUNK);
    draw(LEFT, DARK);
    const h = f * FRAME_FLOATS + PART.head * POSE_STRIDE;
    c.dot(X(all[h]), Y(all[h + 1]), 0.095 * PX_PER_M * 0.8, judged ? JUDGE : TRUNK);
  }
  writeFileSync(a.out, c.png());
  process.stdout.write(
    `${a.out}: generation ${g}, candidate ${i}, fitness ${r.fitness}; ${formatGaitReport(r.gait)}; a pose every ${a.every} s, the judging second in orange\n`,
  );
}

await main();
