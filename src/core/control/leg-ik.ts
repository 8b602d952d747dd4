/**
 * Two-link inverse kinematics for a leg (Coros, Beaudoin, van de Panne 2010, "Generalized biped
 * walking control": the swing foot's place solved for hip and knee in the pelvis's actual frame,
 * so an outward step uses hip flexion and the knee as well as abduction).
 *
 * The hip-to-ankle vector is given in the pelvis's local frame (x forward, y up, z right). Joint
 * conventions (body/model.ts): hip about z + flexes (the knee forward), about x + moves the foot
 * toward -z (abducts the left leg); the knee's hinge bends with negative angles.
 */
import { atan2 } from '../util/exact-math.ts';
import { JOINTS, PART } from '../body/model.ts';

const joint = (child: number) => JOINTS.find((j) => j.child === child)!.anchor;
/** Thigh and shin lengths (m): hip to knee, knee to ankle, from the joints' anchors. */
export const THIGH = joint(PART.thighL)[1] - joint(PART.shinL)[1];
export const SHIN = joint(PART.shinL)[1] - joint(PART.footL)[1];

export interface LegAngles {
  /** Hip flexion (joint z), abduction toward -z (joint x), knee bend (>= 0; the joint target is its negative). */
  hipFlex: number;
  hipSide: number;
  knee: number;
}

/**
 * Hip and knee angles that put the ankle at (f, u, s) from the hip in the pelvis's frame (u is
 * negative below the hip). Out of reach, the leg points at the target straight; too close, it
 * folds no further than `minLength` of hip-to-ankle distance.
 */
export function legIk(f: number, u: number, s: number, out: LegAngles, minLength = 0.3): LegAngles {
  const down = -u;
  // Coronal: the leg's plane tilts sideways toward the target.
  out.hipSide = atan2(-s, down > 1e-6 ? down : 1e-6);
  const vert = Math.sqrt(down * down + s * s);
  let len = Math.sqrt(f * f + vert * vert);
  const max = THIGH + SHIN - 1e-6;
  len = len > max ? max : len < minLength ? minLength : len;
  // Law of cosines: the knee's inner angle, then its bend; the thigh leads the hip-ankle line by alpha.
  const c = (THIGH * THIGH + SHIN * SHIN - len * len) / (2 * THIGH * SHIN);
  const inner = atan2(Math.sqrt(Math.max(0, 1 - c * c)), c);
  out.knee = Math.PI - inner;
  const sb = Math.sqrt(Math.max(0, 1 - c * c)); // sin(inner) = sin(knee)
  const cb = -c; // cos(knee)
  const alpha = atan2(SHIN * sb, THIGH + SHIN * cb);
  out.hipFlex = atan2(f, vert) + alpha;
  return out;
}
