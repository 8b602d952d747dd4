/**
 * Pushes: forces on one part for a while, as SIMBICON's walkers were tested (350 N for 0.2 s to
 * the torso). A task lists them explicitly, or draws them from its own seeded stream (times,
 * horizontal directions and parts), so a task alone decides them: the fitness stays a pure
 * function of (genome, task, engine build).
 */
import { z } from 'zod';
import { PART, PART_NAMES, type PartName } from '../body/model.ts';
import { Rng } from '../util/rng.ts';
import { sinCosSmall } from '../util/exact-math.ts';
import { finite } from '../validate.ts';

const partName = z.enum(PART_NAMES as [PartName, ...PartName[]]);

export const PushSchema = z
  .object({
    /** Episode time (s) the push starts. */
    at: finite().min(0).max(600),
    part: partName,
    /** Newtons, world axes. */
    force: z
      .object({ x: finite().min(-5000).max(5000), y: finite().min(-5000).max(5000), z: finite().min(-5000).max(5000) })
      .strict(),
    /** How long it acts (s). */
    seconds: finite().min(0).max(10),
  })
  .strict();
export type Push = z.infer<typeof PushSchema>;

/** Pushes drawn from a seeded stream: `count` horizontal pushes of `newtons` at times uniform in [from, to). */
export const PushDrawSchema = z
  .object({
    seed: z
      .number()
      .int()
      .min(0)
      .max(2 ** 31),
    count: z.number().int().min(0).max(64),
    newtons: finite().min(0).max(5000),
    seconds: finite().min(0).max(10),
    /** Parts drawn from (uniformly). */
    parts: z.array(partName).min(1).max(8).default(['pelvis']),
    from: finite().min(0).max(600),
    to: finite().min(0).max(600),
    /**
     * Directions spread evenly around the compass (count of them, 360/count degrees apart, turned
     * by one drawn angle, in a drawn order) instead of each drawn alone: a few independent draws
     * can all come from one side, and a walker trained on them learns that side only. Absent: each
     * drawn alone (files made before it existed replay unchanged).
     */
    even: z.boolean().optional(),
  })
  .strict()
  .refine((d) => d.to >= d.from, { message: '"to" must not be before "from"', path: ['to'] });
export type PushDraw = z.infer<typeof PushDrawSchema>;

export const PushesSchema = z.union([z.array(PushSchema).max(64), PushDrawSchema]);
export type PushesConfig = z.infer<typeof PushesSchema>;

/** The explicit pushes of a task, in time order (drawn ones drawn). */
export function resolvePushes(p: PushesConfig | undefined): Push[] {
  if (!p) return [];
  if (Array.isArray(p)) return [...p].sort((a, b) => a.at - b.at);
  if (p.even) return evenPushes(p);
  const rng = Rng.from(p.seed, 'pushes');
  const out: Push[] = [];
  for (let i = 0; i < p.count; i++) {
    const at = p.from + (p.to - p.from) * rng.float();
    const { x, z, n } = discPoint(rng);
    const s = p.newtons / Math.sqrt(n);
    const part = p.parts[rng.int(p.parts.length)];
    out.push({ at, part, force: { x: x * s, y: 0, z: z * s }, seconds: p.seconds });
  }
  return out.sort((a, b) => a.at - b.at);
}

/**
 * A point of the unit disc (not too near its centre) and its squared length n, by rejection from
 * the square: (x, z) / sqrt(n) is a uniform horizontal direction, with no trigonometry.
 */
function discPoint(rng: Rng): { x: number; z: number; n: number } {
  let x = 0,
    z = 0,
    n = 0;
  do {
    x = rng.range(-1, 1);
    z = rng.range(-1, 1);
    n = x * x + z * z;
  } while (n > 1 || n < 1e-6);
  return { x, z, n };
}

/** Unit vectors count apart around the circle, the first (x, z): by rotation, plain arithmetic (no Math.sin). */
function compass(count: number, x: number, z: number): [number, number][] {
  // The step angle's sine and cosine: from a small angle by repeated doubling.
  let a = (2 * Math.PI) / count,
    halvings = 0;
  while (a > Math.PI / 4) {
    a /= 2;
    halvings++;
  }
  let { sin, cos } = sinCosSmall(a);
  for (let i = 0; i < halvings; i++) {
    const s2 = 2 * sin * cos,
      c2 = cos * cos - sin * sin;
    sin = s2;
    cos = c2;
  }
  const out: [number, number][] = [];
  for (let i = 0; i < count; i++) {
    out.push([x, z]);
    const nx = x * cos - z * sin;
    z = x * sin + z * cos;
    x = nx;
  }
  return out;
}

/** PushDraw with even: times and parts drawn as usual, directions evenly spread and shuffled. */
function evenPushes(p: PushDraw): Push[] {
  const rng = Rng.from(p.seed, 'pushes-even');
  const { x, z, n } = discPoint(rng);
  const dirs = compass(p.count, x / Math.sqrt(n), z / Math.sqrt(n));
  for (let i = dirs.length - 1; i > 0; i--) {
    const j = rng.int(i + 1);
    [dirs[i], dirs[j]] = [dirs[j], dirs[i]];
  }
  const out: Push[] = dirs.map(([dx, dz]) => ({
    at: p.from + (p.to - p.from) * rng.float(),
    part: p.parts[rng.int(p.parts.length)],
    force: { x: dx * p.newtons, y: 0, z: dz * p.newtons },
    seconds: p.seconds,
  }));
  return out.sort((a, b) => a.at - b.at);
}

/** A push as physics steps: [from, to) and the part's index. */
export interface PushSteps {
  from: number;
  to: number;
  part: number;
  fx: number;
  fy: number;
  fz: number;
}

export function pushSteps(pushes: readonly Push[], stepHz: number): PushSteps[] {
  return pushes.map((p) => {
    const from = Math.round(p.at * stepHz);
    return {
      from,
      to: from + Math.max(1, Math.round(p.seconds * stepHz)),
      part: PART[p.part],
      fx: p.force.x,
      fy: p.force.y,
      fz: p.force.z,
    };
  });
}
