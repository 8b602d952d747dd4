/**
 * The ground an episode walks on: flat (the default, what every task before this field
 * simulated), a slope rising along the start-to-target direction, or bumps (a heightfield whose
 * heights come from a seeded stream). Pure data and arithmetic: the simulator builds its
 * colliders from `groundModel(task)`, and the fall test, the gait report and the page read
 * heights from the same model with `groundHeight`, so all of them agree bit for bit.
 */
import { z } from 'zod';
import { sinCosSmall } from '../util/exact-math.ts';
import { Rng } from '../util/rng.ts';
import { finite } from '../validate.ts';

export const GroundSchema = z.discriminatedUnion('kind', [
  z.object({ kind: z.literal('flat') }).strict(),
  z
    .object({
      kind: z.literal('slope'),
      /** Degrees uphill along the start-to-target direction (negative: downhill). */
      degrees: finite().min(-20).max(20),
    })
    .strict(),
  z
    .object({
      kind: z.literal('bumps'),
      /** Half the height between the lowest and highest point of the bumps (m): heights lie in [0, 2 * amplitude]. */
      amplitude: finite().min(0).max(0.2),
      /** Distance between neighbouring bumps (m). */
      wavelength: finite().min(0.2).max(10),
      /** Seed of the heights' stream. */
      seed: z
        .number()
        .int()
        .min(0)
        .max(2 ** 31)
        .default(1),
    })
    .strict(),
]);
export type GroundConfig = z.infer<typeof GroundSchema>;

/** What the ground needs from a task: where the start is and where the walk heads. */
export interface GroundTask {
  ground?: GroundConfig;
  start: { x: number; z: number };
  target: { x: number; z: number };
}

/** Bumps cover this many metres along the walk (from BUMPS_BEHIND behind the start) and BUMPS_WIDTH across it. */
export const BUMPS_LENGTH = 44;
export const BUMPS_BEHIND = 2;
export const BUMPS_WIDTH = 8;
/** Bumps rise from flat over this many metres after the first half metre, so the ragdoll starts on flat ground. */
const BUMPS_FADE = 1;

export type GroundModel =
  | { kind: 'flat' }
  | {
      kind: 'slope';
      sx: number;
      sz: number;
      dx: number;
      dz: number;
      degrees: number;
      sin: number;
      cos: number;
      tan: number;
    }
  | {
      kind: 'bumps';
      sx: number;
      sz: number;
      dx: number;
      dz: number;
      /** Grid points along (cols + 1) and across (rows + 1) the walk; cell size in metres. */
      cols: number;
      rows: number;
      cell: number;
      /** Heights (m), Rapier's column-major layout: index = row + col * (rows + 1). */
      heights: Float32Array;
    };

/** Unit vector from start to target on the ground plane (+x when they coincide). */
function direction(t: GroundTask): { dx: number; dz: number } {
  const dx = t.target.x - t.start.x,
    dz = t.target.z - t.start.z,
    d = Math.sqrt(dx * dx + dz * dz);
  return d > 0 ? { dx: dx / d, dz: dz / d } : { dx: 1, dz: 0 };
}

export function groundModel(t: GroundTask): GroundModel {
  const g = t.ground;
  if (!g || g.kind === 'flat') return { kind: 'flat' };
  const { dx, dz } = direction(t);
  const sx = t.start.x,
    sz = t.start.z;
  if (g.kind === 'slope') {
    const { sin, cos } = sinCosSmall(g.degrees * (Math.PI / 180));
    return { kind: 'slope', sx, sz, dx, dz, degrees: g.degrees, sin, cos, tan: sin / cos };
  }
  return { kind: 'bumps', sx, sz, dx, dz, ...bumpHeights(g.amplitude, g.wavelength, g.seed) };
}

/** smoothstep on [0, 1]: 0 and 1 with zero slope at both ends. */
const smooth = (u: number) => u * u * (3 - 2 * u);
const clamp01 = (x: number) => (x < 0 ? 0 : x > 1 ? 1 : x);

/**
 * A lattice of random values in [-1, 1] every half wavelength, smoothly interpolated onto a grid
 * of cells an eighth of a wavelength wide (at most 0.25 m), faded to flat at the start and at the
 * patch's edges.
 */
function bumpHeights(
  amplitude: number,
  wavelength: number,
  seed: number,
): { cols: number; rows: number; cell: number; heights: Float32Array } {
  const cell = Math.min(0.25, wavelength / 8);
  const cols = Math.ceil(BUMPS_LENGTH / cell),
    rows = Math.ceil(BUMPS_WIDTH / cell);
  const spacing = wavelength / 2;
  const lu = Math.ceil((cols * cell) / spacing) + 2,
    lv = Math.ceil((rows * cell) / spacing) + 2;
  const rng = Rng.from(seed, 'ground-bumps');
  const lattice = new Float64Array(lu * lv);
  for (let i = 0; i < lattice.length; i++) lattice[i] = rng.range(-1, 1);
  const heights = new Float32Array((rows + 1) * (cols + 1));
  for (let c = 0; c <= cols; c++) {
    const along = c * cell - BUMPS_BEHIND;
    for (let r = 0; r <= rows; r++) {
      const across = r * cell;
      const u = (c * cell) / spacing,
        v = across / spacing;
      const iu = Math.floor(u),
        iv = Math.floor(v),
        fu = smooth(u - iu),
        fv = smooth(v - iv);
      const at = (a: number, b: number) => lattice[a * lv + b];
      const n =
        (at(iu, iv) * (1 - fu) + at(iu + 1, iv) * fu) * (1 - fv) +
        (at(iu, iv + 1) * (1 - fu) + at(iu + 1, iv + 1) * fu) * fv;
      const fade =
        clamp01((along - 0.5) / BUMPS_FADE) *
        clamp01(across / BUMPS_FADE) *
        clamp01((rows * cell - across) / BUMPS_FADE) *
        clamp01((cols * cell - c * cell) / BUMPS_FADE);
      heights[r + c * (rows + 1)] = amplitude * (1 + n) * fade;
    }
  }
  return { cols, rows, cell, heights };
}

/** Height of the ground's surface at (x, z). Flat: 0 exactly. */
export function groundHeight(m: GroundModel, x: number, z: number): number {
  if (m.kind === 'flat') return 0;
  const rx = x - m.sx,
    rz = z - m.sz;
  const along = rx * m.dx + rz * m.dz;
  if (m.kind === 'slope') return along * m.tan;
  const across = -rx * m.dz + rz * m.dx;
  const u = (along + BUMPS_BEHIND) / m.cell,
    v = (across + (m.rows * m.cell) / 2) / m.cell;
  if (!(u >= 0 && v >= 0 && u < m.cols && v < m.rows)) return 0;
  const c = Math.floor(u),
    r = Math.floor(v),
    fu = u - c,
    fv = v - r,
    n = m.rows + 1,
    h = m.heights;
  // The engine's two triangles per cell, split along the diagonal from (row + 1, col) to (row, col + 1).
  const h00 = h[r + c * n],
    h10 = h[r + 1 + c * n],
    h01 = h[r + (c + 1) * n],
    h11 = h[r + 1 + (c + 1) * n];
  return fu + fv <= 1
    ? h00 + fv * (h10 - h00) + fu * (h01 - h00)
    : h11 + (1 - fv) * (h01 - h11) + (1 - fu) * (h10 - h11);
}

/**
 * The rotation (quaternion x, y, z, w) that turns the world's +x axis into the walk direction
 * about +y: half-angle formulas, square roots only.
 */
export function yawQuaternion(dx: number, dz: number): { x: number; y: number; z: number; w: number } {
  const w = Math.sqrt(Math.max(0, (1 + dx) / 2));
  const s = Math.sqrt(Math.max(0, (1 - dx) / 2));
  // Rotating +x by phi about +y gives (cos phi, 0, -sin phi): sin phi = -dz.
  return { x: 0, y: -dz < 0 ? -s : s, z: 0, w };
}

/**
 * The slope's rotation: the ground plane tilted by `degrees` about the horizontal axis across the
 * walk, so that it rises along (dx, dz). Its normal is (-sin dx, cos, -sin dz).
 */
export function slopeQuaternion(m: Extract<GroundModel, { kind: 'slope' }>): {
  x: number;
  y: number;
  z: number;
  w: number;
} {
  // Half-angle of theta from its cosine; the sign follows the slope.
  const ch = Math.sqrt((1 + m.cos) / 2),
    sh = (m.degrees < 0 ? -1 : 1) * Math.sqrt(Math.max(0, (1 - m.cos) / 2));
  // Axis up x normal = (-dz, 0, dx) for an uphill slope (theta > 0).
  return { x: -m.dz * sh, y: 0, z: m.dx * sh, w: ch };
}
