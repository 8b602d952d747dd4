/**
 * Where the feet are, for the capture controller's transitions (core/control/capture.ts): whether
 * a point (the capture point) lies over the feet, whether the feet stand under the hips, and which
 * leg a recovery steps with. Points and ankles in the heading frame h (frames.ts); ankles are
 * world positions (x, y, z).
 */
import { fwdOf, rightOf, SOLE, type Heading } from './frames.ts';

/** Feet under the hips: side to side within these multiples of stepWidth, and this close front to back (m). */
const UNDER_HIPS = { lo: 0.5, hi: 1.7, fwd: 0.15 } as const;

/**
 * The first leg of a recovery (0 left, 1 right): the one on the side the capture point runs to
 * sideways (a side step, not a crossing one), else the one the centre of mass (cs) leans away from.
 * With `unloaded` >= 0 (encoding.unloadedStep) and the feet staggered fore and aft by more than
 * that, the foot farther fore and aft from the centre of mass (cf) steps: pushed forward, the rear
 * one. The front one carries the body then and does not lift, and the stance hip's servo swings
 * the light rear leg back instead of holding the pelvis.
 */
export function firstLeg(
  h: Heading,
  l: Float64Array,
  r: Float64Array,
  xiS: number,
  cs: number,
  cf = 0,
  unloaded = -1,
): number {
  const ms = (rightOf(h, l[0], l[2]) + rightOf(h, r[0], r[2])) / 2;
  const d = xiS - ms;
  if (Math.abs(d) > SOLE.halfWidth) return d > 0 ? 1 : 0;
  if (unloaded >= 0) {
    const lf = fwdOf(h, l[0], l[2]),
      rf = fwdOf(h, r[0], r[2]);
    if (Math.abs(lf - rf) > unloaded) return Math.abs(cf - lf) > Math.abs(cf - rf) ? 0 : 1;
  }
  return cs > ms ? 0 : 1;
}

/** Whether (f, s) lies over the feet's bounding box, grown by margin (fore and aft) and side. */
export function insideFeet(
  h: Heading,
  l: Float64Array,
  r: Float64Array,
  f: number,
  s: number,
  margin: number,
  side: number,
): boolean {
  const lf = fwdOf(h, l[0], l[2]),
    rf = fwdOf(h, r[0], r[2]),
    ls = rightOf(h, l[0], l[2]),
    rs = rightOf(h, r[0], r[2]);
  const back = (lf < rf ? lf : rf) - SOLE.heel - margin,
    front = (lf > rf ? lf : rf) + SOLE.toe + margin;
  const left = (ls < rs ? ls : rs) - SOLE.halfWidth - side,
    right = (ls > rs ? ls : rs) + SOLE.halfWidth + side;
  return f >= back && f <= front && s >= left && s <= right;
}

/** How far apart (m) fore and aft the feet may stand for standing to start, unless a task sets it (encoding.standStagger). */
export const STAND_STAGGER = UNDER_HIPS.fwd;

/** The feet side by side about a step width apart, within `stagger` fore and aft: what standing starts from. */
export function feetUnderHips(
  h: Heading,
  l: Float64Array,
  r: Float64Array,
  stepWidth: number,
  stagger: number = UNDER_HIPS.fwd,
): boolean {
  const w = rightOf(h, r[0], r[2]) - rightOf(h, l[0], l[2]),
    f = fwdOf(h, r[0], r[2]) - fwdOf(h, l[0], l[2]);
  return w >= UNDER_HIPS.lo * stepWidth && w <= UNDER_HIPS.hi * stepWidth && Math.abs(f) <= stagger;
}

export function clamp(x: number, max: number): number {
  return x > max ? max : x < -max ? -max : x;
}

/** Wraps an angle difference into (-pi, pi]. */
export function wrap(a: number): number {
  while (a > Math.PI) a -= 2 * Math.PI;
  while (a <= -Math.PI) a += 2 * Math.PI;
  return a;
}
