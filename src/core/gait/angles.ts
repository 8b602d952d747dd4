/**
 * Joint and segment angles read from recorded body rotations (quaternions x, y, z, w in a pose
 * frame, core/body/pose.ts), for the gait lab. Every body starts unrotated (model.ts), so a
 * relative rotation of identity is the standing pose: every angle here is 0 standing.
 *
 * Sagittal joint angles are planar projections in the parent segment's frame (the model's x
 * forward, y up, z to the right), signed as the gait-analysis norms are:
 * - hip: the thigh's long axis in the pelvis frame, flexion (thigh forward) +;
 * - knee: the shin's long axis in the thigh frame, flexion (shin back) +;
 * - ankle: the foot's forward axis in the shin frame, dorsiflexion (toes up) +;
 * - shoulder: the upper arm's long axis in the chest frame, flexion (arm forward) +.
 * Segment angles are in the world, against the walking direction (dirX, dirZ):
 * - pelvis tilt: the pelvis's up axis tipped forward, anterior +;
 * - pelvis obliquity: the pelvis's up axis tipped toward the right side (the left hip up) +;
 * - trunk lean: the chest's up axis tipped forward +, and its unsigned angle from vertical.
 *
 * Plain arithmetic and exact-math's atan2, so the simulator and the page agree bit for bit.
 */
import { atan2 } from '../util/exact-math.ts';
import { PART_COUNT } from '../body/model.ts';

/**
 * A pose frame's layout, as core/body/pose.ts (POSE_STRIDE, FRAME_FLOATS): not imported from it,
 * since pose.ts imports the fitness terms, which import the gait lab (tests/gait-lab.test.ts checks they agree).
 */
export const LAB_POSE_STRIDE = 7;
export const LAB_FRAME_FLOATS = PART_COUNT * LAB_POSE_STRIDE;

const DEG = 180 / Math.PI;

/** Rotates (vx, vy, vz) by conj(p) * c (c's axis seen in p's frame), into out[0..2]. */
function relAxis(
  a: ArrayLike<number>,
  p: number,
  c: number,
  vx: number,
  vy: number,
  vz: number,
  out: Float64Array,
): void {
  const r = relQuat(a, p, c, scratchQ);
  rotate(r[0], r[1], r[2], r[3], vx, vy, vz, out);
}

const scratchQ = new Float64Array(4);

/** conj(q_p) * q_c for the quaternions at offsets p and c of `a` (w kept >= 0), into out. */
export function relQuat(a: ArrayLike<number>, p: number, c: number, out: Float64Array): Float64Array {
  const ax = -a[p],
    ay = -a[p + 1],
    az = -a[p + 2],
    aw = a[p + 3];
  const bx = a[c],
    by = a[c + 1],
    bz = a[c + 2],
    bw = a[c + 3];
  let x = aw * bx + ax * bw + ay * bz - az * by,
    y = aw * by - ax * bz + ay * bw + az * bx,
    z = aw * bz + ax * by - ay * bx + az * bw,
    w = aw * bw - ax * bx - ay * by - az * bz;
  if (w < 0) {
    x = -x;
    y = -y;
    z = -z;
    w = -w;
  }
  out[0] = x;
  out[1] = y;
  out[2] = z;
  out[3] = w;
  return out;
}

/** v rotated by the unit quaternion (x, y, z, w), into out[0..2]. */
function rotate(
  x: number,
  y: number,
  z: number,
  w: number,
  vx: number,
  vy: number,
  vz: number,
  out: Float64Array,
): void {
  const tx = 2 * (y * vz - z * vy),
    ty = 2 * (z * vx - x * vz),
    tz = 2 * (x * vy - y * vx);
  out[0] = vx + w * tx + (y * tz - z * ty);
  out[1] = vy + w * ty + (z * tx - x * tz);
  out[2] = vz + w * tz + (x * ty - y * tx);
}

/** A body's up axis (local +y) in the world, from the quaternion at offset o, into out[0..2]. */
function upOf(a: ArrayLike<number>, o: number, out: Float64Array): void {
  const x = a[o],
    y = a[o + 1],
    z = a[o + 2],
    w = a[o + 3];
  out[0] = 2 * (x * y - w * z);
  out[1] = 1 - 2 * (x * x + z * z);
  out[2] = 2 * (y * z + w * x);
}

const v = new Float64Array(3);

/** Offset of part `part`'s quaternion in frame `f` of a pose recording. */
export function quatAt(f: number, part: number): number {
  return f * LAB_FRAME_FLOATS + part * LAB_POSE_STRIDE + 3;
}

/** Hip flexion (degrees) of the thigh whose quaternion is at t, against the pelvis at p. */
export function hipFlexion(a: ArrayLike<number>, p: number, t: number): number {
  relAxis(a, p, t, 0, -1, 0, v);
  return atan2(v[0], -v[1]) * DEG;
}

/** Knee flexion (degrees) of the shin at s against its thigh at t. */
export function kneeFlexion(a: ArrayLike<number>, t: number, s: number): number {
  relAxis(a, t, s, 0, -1, 0, v);
  return atan2(-v[0], -v[1]) * DEG;
}

/** Ankle dorsiflexion (degrees) of the foot at f against its shin at s. */
export function ankleDorsiflexion(a: ArrayLike<number>, s: number, f: number): number {
  relAxis(a, s, f, 1, 0, 0, v);
  return atan2(v[1], v[0]) * DEG;
}

/** Shoulder flexion (degrees) of the upper arm at u against the chest at c. */
export function shoulderFlexion(a: ArrayLike<number>, c: number, u: number): number {
  relAxis(a, c, u, 0, -1, 0, v);
  return atan2(v[0], -v[1]) * DEG;
}

/** A segment's up axis tipped along the walking direction (degrees, forward +). */
export function forwardTilt(a: ArrayLike<number>, o: number, dirX: number, dirZ: number): number {
  upOf(a, o, v);
  return atan2(v[0] * dirX + v[2] * dirZ, v[1]) * DEG;
}

/** A segment's up axis tipped toward the walker's right (degrees; the pelvis: its left side up +). */
export function sideTilt(a: ArrayLike<number>, o: number, dirX: number, dirZ: number): number {
  upOf(a, o, v);
  // Right of the walking direction on the ground plane: (-dirZ, 0, dirX).
  return atan2(-v[0] * dirZ + v[2] * dirX, v[1]) * DEG;
}

/** A segment's up axis from vertical, unsigned (degrees). */
export function fromVertical(a: ArrayLike<number>, o: number): number {
  upOf(a, o, v);
  return atan2(Math.sqrt(v[0] * v[0] + v[2] * v[2]), v[1]) * DEG;
}

/**
 * A joint's angles about its parent's local x, y, z axes (radians), as its motor's targets
 * read them: 2 atan2(q_axis, q_w) of the relative rotation (exact for a hinge about one axis,
 * the rotation vector's components to second order for a ball joint), into out[o..o+2].
 */
export function motorAngles(a: ArrayLike<number>, p: number, c: number, out: Float64Array, o: number): void {
  const r = relQuat(a, p, c, scratchQ);
  out[o] = 2 * atan2(r[0], r[3]);
  out[o + 1] = 2 * atan2(r[1], r[3]);
  out[o + 2] = 2 * atan2(r[2], r[3]);
}
