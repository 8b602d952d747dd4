/**
 * Body frames from the sensors' quaternions, by plain arithmetic (no Math.sin/cos/atan2): a
 * part's local axes in the world, its pitch, roll and yaw in a heading frame, and the ankle
 * joints' positions. Shared by the capture controller's modules (capture.ts, leg-ik.ts).
 *
 * Heading frame: forward (hx, hz) on the ground, right = (-hz, hx) (the model faces +x with its
 * right side +z). Pitch is the rotation about the frame's lateral axis (+ swings a limb's lower
 * end forward, + lifts the toes of a foot), roll about its forward axis (+ tilts a limb's top to
 * the right), yaw about the vertical (+ turns the forward axis toward -z, the model's left).
 */
import { atan2 } from '../util/exact-math.ts';
import { JOINTS, PART, PARTS } from '../body/model.ts';

/** A part's local x, y and z axes in the world (9 floats: x0 x1 x2 y0 y1 y2 z0 z1 z2), from its quaternion. */
export function partAxes(rot: Float64Array, part: number, out: Float64Array): void {
  const o = part * 4,
    x = rot[o],
    y = rot[o + 1],
    z = rot[o + 2],
    w = rot[o + 3];
  out[0] = 1 - 2 * (y * y + z * z);
  out[1] = 2 * (x * y + w * z);
  out[2] = 2 * (x * z - w * y);
  out[3] = 2 * (x * y - w * z);
  out[4] = 1 - 2 * (x * x + z * z);
  out[5] = 2 * (y * z + w * x);
  out[6] = 2 * (x * z + w * y);
  out[7] = 2 * (y * z - w * x);
  out[8] = 1 - 2 * (x * x + y * y);
}

/** A heading frame: a unit forward direction on the ground. */
export interface Heading {
  hx: number;
  hz: number;
}

export const fwdOf = (h: Heading, x: number, z: number): number => x * h.hx + z * h.hz;
export const rightOf = (h: Heading, x: number, z: number): number => -x * h.hz + z * h.hx;

/** Pitch of a limb whose long axis is local y (axes from partAxes), in the heading frame. */
export function limbPitch(h: Heading, a: Float64Array): number {
  return atan2(-fwdOf(h, a[3], a[5]), a[4]);
}

/** Roll of a limb whose long axis is local y, in the heading frame. */
export function limbRoll(h: Heading, a: Float64Array): number {
  return atan2(rightOf(h, a[3], a[5]), a[4]);
}

/** Yaw of a part's forward (local x) axis on the ground, in the world (0 facing +x). */
export function yawOf(a: Float64Array): number {
  return atan2(-a[2], a[0]);
}

/** The ankle joint in a foot's local frame (x forward, y up): the anchor minus the foot's centre. */
export const ANKLE_IN_FOOT: readonly [number, number] = (() => {
  const j = JOINTS.find((x) => x.child === PART.footL)!,
    c = PARTS[PART.footL].center;
  return [j.anchor[0] - c[0], j.anchor[1] - c[1]];
})();

/** The sole's extent ahead of and behind the ankle joint, and its half width (m). */
export const SOLE = (() => {
  const f = PARTS[PART.footL],
    s = f.shape as { hx: number; hz: number },
    ankleX = JOINTS.find((x) => x.child === PART.footL)!.anchor[0];
  return { toe: f.center[0] + s.hx - ankleX, heel: ankleX - (f.center[0] - s.hx), halfWidth: s.hz };
})();

/** A foot's ankle joint in the world (x, y, z into out[0..2]); axes: scratch of 9. */
export function anklePos(
  pos: Float64Array,
  rot: Float64Array,
  foot: number,
  axes: Float64Array,
  out: Float64Array,
): void {
  partAxes(rot, foot, axes);
  const [ax, ay] = ANKLE_IN_FOOT;
  out[0] = pos[foot * 3] + ax * axes[0] + ay * axes[3];
  out[1] = pos[foot * 3 + 1] + ax * axes[1] + ay * axes[4];
  out[2] = pos[foot * 3 + 2] + ax * axes[2] + ay * axes[5];
}
