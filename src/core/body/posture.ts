/**
 * Posture read from body rotations, for the gait report's quality figures: how far the torso
 * leans from vertical and how much each knee bends. Plain arithmetic and exact-math's atan2, so
 * the simulator (reading the engine) and the page (reading recorded poses) agree bit for bit.
 */
import { atan2 } from '../util/exact-math.ts';

/** Floats per frame of a posture trace: torso pitch, left knee bend, right knee bend (radians). */
export const POSTURE_FRAME = 3;

/** A body's local y axis in the world, from its quaternion. */
function upOf(x: number, y: number, z: number, w: number, out: Float64Array, o: number): void {
  out[o] = 2 * (x * y - w * z);
  out[o + 1] = 1 - 2 * (x * x + z * z);
  out[o + 2] = 2 * (y * z + w * x);
}

const scratch = new Float64Array(9);

/**
 * Writes one posture frame. `q(part)` gives a part's quaternion as [x, y, z, w] in `quats`
 * (chest, thighL, shinL, thighR, shinR at offsets 0, 4, 8, 12, 16); (dirX, dirZ) is the walk's
 * direction: a torso leaning along it has a positive pitch.
 */
export function writePosture(quats: Float64Array, dirX: number, dirZ: number, out: Float64Array, o: number): void {
  const a = scratch;
  upOf(quats[0], quats[1], quats[2], quats[3], a, 0);
  // Pitch: the chest's up axis tilted along the walk direction, against vertical.
  out[o] = atan2(a[0] * dirX + a[2] * dirZ, a[1]);
  out[o + 1] = bend(quats, 4, 8);
  out[o + 2] = bend(quats, 12, 16);
}

/** Angle between a thigh's and its shin's long axes (0 = straight). */
function bend(q: Float64Array, thigh: number, shin: number): number {
  const a = scratch;
  upOf(q[thigh], q[thigh + 1], q[thigh + 2], q[thigh + 3], a, 3);
  upOf(q[shin], q[shin + 1], q[shin + 2], q[shin + 3], a, 6);
  const dot = a[3] * a[6] + a[4] * a[7] + a[5] * a[8];
  const cx = a[4] * a[8] - a[5] * a[7],
    cy = a[5] * a[6] - a[3] * a[8],
    cz = a[3] * a[7] - a[4] * a[6];
  return atan2(Math.sqrt(cx * cx + cy * cy + cz * cz), dot);
}
