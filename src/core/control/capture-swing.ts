/**
 * The capture controller's swing leg (core/control/capture.ts): the swing ankle's world target
 * turned into joint targets, hip and knee by two-link IK in the pelvis's actual frame (leg-ik.ts,
 * Coros et al. 2010: an outward step uses hip flexion and the knee as well as abduction), the
 * foot held flat in the heading frame. Only + - * / sqrt and exact-math's atan2 here.
 */
import { JOINTS, PART, PARTS } from '../body/model.ts';
import { limbPitch, limbRoll, partAxes, type Heading } from './frames.ts';
import { legIk, type LegAngles } from './leg-ik.ts';

/** The hip joints relative to the pelvis's centre (its local frame): down and to each side. */
export const HIP_DOWN = JOINTS.find((j) => j.child === PART.thighL)!.anchor[1] - PARTS[PART.pelvis].center[1];
export const HIP_SIDE = JOINTS.find((j) => j.child === PART.thighR)!.anchor[2];

/**
 * Writes the swing leg's hip, knee and ankle targets into t so that its ankle goes to the world
 * point (wx, wy, wz): `sw` is the swing thigh's part, `hipSide` its hip's side offset (negative:
 * left), `pa` the pelvis's axes (frames.ts partAxes), `ax` and `ik` scratch.
 */
export function swingLegTargets(
  pos: Float64Array,
  rot: Float64Array,
  h: Heading,
  pa: Float64Array,
  sw: number,
  hipSide: number,
  wx: number,
  wy: number,
  wz: number,
  ax: Float64Array,
  ik: LegAngles,
  t: Float32Array,
): void {
  const P = PART.pelvis;
  const hx = pos[P * 3] + HIP_DOWN * pa[3] + hipSide * pa[6],
    hy = pos[P * 3 + 1] + HIP_DOWN * pa[4] + hipSide * pa[7],
    hz = pos[P * 3 + 2] + HIP_DOWN * pa[5] + hipSide * pa[8];
  const dx = wx - hx,
    dy = wy - hy,
    dz = wz - hz;
  legIk(
    dx * pa[0] + dy * pa[1] + dz * pa[2],
    dx * pa[3] + dy * pa[4] + dz * pa[5],
    dx * pa[6] + dy * pa[7] + dz * pa[8],
    ik,
  );
  t[sw * 3 + 2] = ik.hipFlex;
  t[sw * 3] = ik.hipSide;
  t[(sw + 1) * 3 + 2] = -ik.knee;
  partAxes(rot, sw + 1, ax);
  t[(sw + 2) * 3 + 2] = -limbPitch(h, ax);
  t[(sw + 2) * 3] = -limbRoll(h, ax);
}
