/**
 * The ragdoll, as plain data: 17 rigid parts, their shapes, masses and joints, standing upright.
 * Nothing here calls the physics engine; `sim/world.ts` builds Rapier bodies from it and the
 * browser view draws the same shapes, so what you see is what is simulated.
 *
 * Frame: metres and kilograms, Y up, the ragdoll faces +X, its right side is +Z, feet on y = 0.
 * Every body starts with the identity rotation, so local axes equal world axes at rest.
 *
 * Segment masses: de Leva (1996), "Adjustments to Zatsiorsky-Seluyanov's segment inertia
 * parameters", J. Biomechanics 29(9), male mass fractions: head+neck 6.94 %, upper trunk 15.96 %,
 * middle trunk 16.33 %, lower trunk 11.17 %, upper arm 2.71 %, forearm 1.62 %, hand 0.61 %,
 * thigh 14.16 %, shank 4.33 %, foot 1.37 %. Head+neck is split 5.94 % head / 1.00 % neck.
 * Segment lengths follow the same table, scaled to a 1.75 m stature.
 */

export const STATURE = 1.75;
export const BODY_MASS = 70;

export type Shape =
  | { kind: 'box'; hx: number; hy: number; hz: number }
  | { kind: 'capsule'; halfHeight: number; radius: number } // axis along local Y
  | { kind: 'ball'; radius: number };

export type PartName =
  | 'pelvis'
  | 'abdomen'
  | 'chest'
  | 'neck'
  | 'head'
  | 'upperArmL'
  | 'forearmL'
  | 'handL'
  | 'upperArmR'
  | 'forearmR'
  | 'handR'
  | 'thighL'
  | 'shinL'
  | 'footL'
  | 'thighR'
  | 'shinR'
  | 'footR';

export interface Part {
  name: PartName;
  /** Index of the part this one hangs from (joint parent); -1 for the root. */
  parent: number;
  /** Mass fraction of BODY_MASS (de Leva 1996). */
  massFraction: number;
  shape: Shape;
  /** Centre of the part in the standing pose (world, metres). */
  center: readonly [number, number, number];
  /** Characteristic length (m). */
  length: number;
  /**
   * Peak torque (N·m) of the joint that connects this part to its parent: adult isometric
   * strength, rounded (hip and knee extensors ~180, ankle plantar flexors ~120, lumbar spine
   * ~150, shoulder ~70, elbow ~60, wrist ~12, neck ~40). The root has no joint: 0.
   */
  maxTorque: number;
}

/**
 * A joint between parts[parent] and parts[child]. `anchor` is the world point of the joint in
 * the standing pose. Hinges rotate about `axis`; ball joints are limited per local axis
 * (x: about the forward axis, y: twist about the vertical, z: about the lateral axis), angles
 * in radians, relative to the standing pose.
 */
export type Joint =
  | {
      kind: 'hinge';
      parent: number;
      child: number;
      anchor: readonly [number, number, number];
      axis: readonly [number, number, number];
      limits: readonly [number, number];
    }
  | {
      kind: 'ball';
      parent: number;
      child: number;
      anchor: readonly [number, number, number];
      limits: { x: readonly [number, number]; y: readonly [number, number]; z: readonly [number, number] };
    };

const L = 0.09; // half the distance between the hips (z)
const S = 0.205; // shoulder z

function part(
  name: PartName,
  parent: number,
  massFraction: number,
  shape: Shape,
  center: [number, number, number],
  length: number,
  maxTorque: number,
): Part {
  return { name, parent, massFraction, shape, center, length, maxTorque };
}

// Heights (y) of the joints in the standing pose.
const ANKLE = 0.085,
  KNEE = 0.51,
  HIP = 0.93,
  WAIST = 1.04,
  RIBS = 1.22,
  NECK = 1.48,
  SKULL = 1.565;
const SHOULDER = 1.435,
  ELBOW = 1.145,
  WRIST = 0.885;

export const PARTS: readonly Part[] = [
  part('pelvis', -1, 0.1117, { kind: 'box', hx: 0.1, hy: 0.07, hz: 0.14 }, [0, 0.97, 0], 0.14, 0),
  part('abdomen', 0, 0.1633, { kind: 'box', hx: 0.1, hy: 0.085, hz: 0.135 }, [0, 1.13, 0], 0.18, 150),
  part('chest', 1, 0.1596, { kind: 'box', hx: 0.11, hy: 0.125, hz: 0.15 }, [0, 1.35, 0], 0.26, 120),
  part('neck', 2, 0.01, { kind: 'capsule', halfHeight: 0.02, radius: 0.045 }, [0, (NECK + SKULL) / 2, 0], 0.085, 40),
  part('head', 3, 0.0594, { kind: 'ball', radius: 0.095 }, [0, STATURE - 0.095, 0], 0.19, 25),
  part(
    'upperArmL',
    2,
    0.0271,
    { kind: 'capsule', halfHeight: 0.1, radius: 0.045 },
    [0, (SHOULDER + ELBOW) / 2, -S],
    0.29,
    70,
  ),
  part(
    'forearmL',
    5,
    0.0162,
    { kind: 'capsule', halfHeight: 0.095, radius: 0.038 },
    [0, (ELBOW + WRIST) / 2, -S],
    0.26,
    60,
  ),
  part('handL', 6, 0.0061, { kind: 'box', hx: 0.045, hy: 0.085, hz: 0.02 }, [0, WRIST - 0.09, -S], 0.18, 12),
  part(
    'upperArmR',
    2,
    0.0271,
    { kind: 'capsule', halfHeight: 0.1, radius: 0.045 },
    [0, (SHOULDER + ELBOW) / 2, S],
    0.29,
    70,
  ),
  part(
    'forearmR',
    8,
    0.0162,
    { kind: 'capsule', halfHeight: 0.095, radius: 0.038 },
    [0, (ELBOW + WRIST) / 2, S],
    0.26,
    60,
  ),
  part('handR', 9, 0.0061, { kind: 'box', hx: 0.045, hy: 0.085, hz: 0.02 }, [0, WRIST - 0.09, S], 0.18, 12),
  part('thighL', 0, 0.1416, { kind: 'capsule', halfHeight: 0.14, radius: 0.068 }, [0, (HIP + KNEE) / 2, -L], 0.42, 180),
  part(
    'shinL',
    11,
    0.0433,
    { kind: 'capsule', halfHeight: 0.16, radius: 0.05 },
    [0, (KNEE + ANKLE) / 2, -L],
    0.425,
    180,
  ),
  part('footL', 12, 0.0137, { kind: 'box', hx: 0.13, hy: 0.0425, hz: 0.05 }, [0.07, 0.0425, -L], 0.26, 120),
  part('thighR', 0, 0.1416, { kind: 'capsule', halfHeight: 0.14, radius: 0.068 }, [0, (HIP + KNEE) / 2, L], 0.42, 180),
  part(
    'shinR',
    14,
    0.0433,
    { kind: 'capsule', halfHeight: 0.16, radius: 0.05 },
    [0, (KNEE + ANKLE) / 2, L],
    0.425,
    180,
  ),
  part('footR', 15, 0.0137, { kind: 'box', hx: 0.13, hy: 0.0425, hz: 0.05 }, [0.07, 0.0425, L], 0.26, 120),
];

export const PART_COUNT = PARTS.length; // 17

/** Index of a part by name. */
export const PART: Readonly<Record<PartName, number>> = Object.fromEntries(PARTS.map((p, i) => [p.name, i])) as Record<
  PartName,
  number
>;
/** Part names in model order. */
export const PART_NAMES: readonly PartName[] = PARTS.map((p) => p.name);

const SPINE = { x: [-0.35, 0.35], y: [-0.4, 0.4], z: [-0.3, 0.5] } as const;
const NECK_LIM = { x: [-0.4, 0.4], y: [-0.6, 0.6], z: [-0.5, 0.6] } as const;
// Shoulder: arms hang down; z swings the arm forward (+) and back (-); x raises it sideways
// (a positive rotation about +x lifts the left arm, at -z, outward; a negative one the right).
const SHOULDER_L = { x: [-0.3, 1.6], y: [-0.9, 0.9], z: [-0.8, 2.4] } as const;
const SHOULDER_R = { x: [-1.6, 0.3], y: [-0.9, 0.9], z: [-0.8, 2.4] } as const;
const WRIST_LIM = { x: [-0.4, 0.4], y: [-0.5, 0.5], z: [-1.0, 1.0] } as const;
// Hip: z flexes the thigh forward (+) up to 120 degrees, back (-) to 30 degrees.
const HIP_L = { x: [-0.3, 0.7], y: [-0.5, 0.5], z: [-0.5, 2.1] } as const;
const HIP_R = { x: [-0.7, 0.3], y: [-0.5, 0.5], z: [-0.5, 2.1] } as const;
const ANKLE_LIM = { x: [-0.3, 0.3], y: [-0.3, 0.3], z: [-0.5, 0.8] } as const;
const LATERAL = [0, 0, 1] as const;

export const JOINTS: readonly Joint[] = [
  { kind: 'ball', parent: PART.pelvis, child: PART.abdomen, anchor: [0, WAIST, 0], limits: SPINE },
  { kind: 'ball', parent: PART.abdomen, child: PART.chest, anchor: [0, RIBS, 0], limits: SPINE },
  { kind: 'ball', parent: PART.chest, child: PART.neck, anchor: [0, NECK, 0], limits: NECK_LIM },
  { kind: 'ball', parent: PART.neck, child: PART.head, anchor: [0, SKULL, 0], limits: NECK_LIM },
  { kind: 'ball', parent: PART.chest, child: PART.upperArmL, anchor: [0, SHOULDER, -S], limits: SHOULDER_L },
  // Elbow: the forearm folds forward, a positive rotation about +z.
  {
    kind: 'hinge',
    parent: PART.upperArmL,
    child: PART.forearmL,
    anchor: [0, ELBOW, -S],
    axis: LATERAL,
    limits: [0, 2.5],
  },
  { kind: 'ball', parent: PART.forearmL, child: PART.handL, anchor: [0, WRIST, -S], limits: WRIST_LIM },
  { kind: 'ball', parent: PART.chest, child: PART.upperArmR, anchor: [0, SHOULDER, S], limits: SHOULDER_R },
  {
    kind: 'hinge',
    parent: PART.upperArmR,
    child: PART.forearmR,
    anchor: [0, ELBOW, S],
    axis: LATERAL,
    limits: [0, 2.5],
  },
  { kind: 'ball', parent: PART.forearmR, child: PART.handR, anchor: [0, WRIST, S], limits: WRIST_LIM },
  { kind: 'ball', parent: PART.pelvis, child: PART.thighL, anchor: [0, HIP, -L], limits: HIP_L },
  // Knee: the shin folds backward, a negative rotation about +z.
  { kind: 'hinge', parent: PART.thighL, child: PART.shinL, anchor: [0, KNEE, -L], axis: LATERAL, limits: [-2.4, 0] },
  { kind: 'ball', parent: PART.shinL, child: PART.footL, anchor: [0, ANKLE, -L], limits: ANKLE_LIM },
  { kind: 'ball', parent: PART.pelvis, child: PART.thighR, anchor: [0, HIP, L], limits: HIP_R },
  { kind: 'hinge', parent: PART.thighR, child: PART.shinR, anchor: [0, KNEE, L], axis: LATERAL, limits: [-2.4, 0] },
  { kind: 'ball', parent: PART.shinR, child: PART.footR, anchor: [0, ANKLE, L], limits: ANKLE_LIM },
];

export function partMass(i: number): number {
  return PARTS[i].massFraction * BODY_MASS;
}

/** Total mass (kg) of the model: the fractions sum to 1. */
export function totalMass(): number {
  let m = 0;
  for (let i = 0; i < PART_COUNT; i++) m += partMass(i);
  return m;
}

/** Lowest and highest y of a part's shape in the standing pose. */
export function partExtentY(p: Part): [number, number] {
  const h =
    p.shape.kind === 'box'
      ? p.shape.hy
      : p.shape.kind === 'capsule'
        ? p.shape.halfHeight + p.shape.radius
        : p.shape.radius;
  return [p.center[1] - h, p.center[1] + h];
}

/** Standing height: top of the head above the soles. */
export function standingHeight(): number {
  let lo = Infinity,
    hi = -Infinity;
  for (const p of PARTS) {
    const [a, b] = partExtentY(p);
    lo = Math.min(lo, a);
    hi = Math.max(hi, b);
  }
  return hi - lo;
}

/** Height of the head's centre when standing: the reference of the headHeight term. */
export const STANDING_HEAD_Y = PARTS[PART.head].center[1];
