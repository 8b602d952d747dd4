/**
 * Which body part a ray meets, from a pose (core/body/pose.ts) and the model's shapes: each part
 * as its capsule (a segment along local y with the capsule's radius), its ball, or its box (a
 * sphere of its largest half extent). Close enough to click a part on screen; nothing here
 * reaches the simulation.
 */
import * as THREE from 'three';
import { PARTS } from '../../core/body/model.ts';
import { POSE_STRIDE } from '../../core/body/pose.ts';

const _a = new THREE.Vector3(),
  _b = new THREE.Vector3(),
  _q = new THREE.Quaternion(),
  _axis = new THREE.Vector3();
const _onRay = new THREE.Vector3(),
  _onSeg = new THREE.Vector3();

/** The part the ray meets first, with the point on the ray closest to it; null: none. */
export function pickPart(
  ray: THREE.Ray,
  pose: Float32Array,
): { part: number; point: THREE.Vector3; distance: number } | null {
  let best = -1,
    bestT = Infinity;
  const point = new THREE.Vector3();
  for (let i = 0; i < PARTS.length; i++) {
    const o = i * POSE_STRIDE,
      s = PARTS[i].shape;
    _a.set(pose[o], pose[o + 1], pose[o + 2]);
    let radius: number;
    if (s.kind === 'capsule') {
      _q.set(pose[o + 3], pose[o + 4], pose[o + 5], pose[o + 6]);
      _axis.set(0, 1, 0).applyQuaternion(_q).multiplyScalar(s.halfHeight);
      _b.copy(_a).add(_axis);
      _a.sub(_axis);
      radius = s.radius;
    } else {
      _b.copy(_a);
      radius = s.kind === 'ball' ? s.radius : Math.max(s.hx, s.hy, s.hz);
    }
    const d2 = ray.distanceSqToSegment(_a, _b, _onRay, _onSeg);
    // A little slack: limbs are thin on screen.
    const r = radius + 0.02;
    if (d2 > r * r) continue;
    const t = _onRay.distanceTo(ray.origin);
    if (t < bestT) {
      bestT = t;
      best = i;
      point.copy(_onSeg);
    }
  }
  return best < 0 ? null : { part: best, point, distance: bestT };
}

/** Where the ray meets the horizontal plane y = h (null: parallel or behind the camera). */
export function rayAtHeight(ray: THREE.Ray, h: number): THREE.Vector3 | null {
  const dy = ray.direction.y;
  if (Math.abs(dy) < 1e-6) return null;
  const t = (h - ray.origin.y) / dy;
  return t > 0 ? ray.at(t, new THREE.Vector3()) : null;
}

/**
 * How far along the ray it passes the vertical pole of a flag at (x, z) (0 to 2 m high), if it
 * passes within `r` of it; null otherwise.
 */
export function poleDistance(ray: THREE.Ray, x: number, z: number, r: number): number | null {
  _a.set(x, 0, z);
  _b.set(x, 2, z);
  return ray.distanceSqToSegment(_a, _b, _onRay) <= r * r ? _onRay.distanceTo(ray.origin) : null;
}

/** The walker's heading (the pelvis's forward axis on the ground, unit), from a pose. */
export function heading(pose: Float32Array, pelvis: number): { x: number; z: number } {
  const o = pelvis * POSE_STRIDE,
    x = pose[o + 3],
    y = pose[o + 4],
    z = pose[o + 5],
    w = pose[o + 6];
  const hx = 1 - 2 * (y * y + z * z),
    hz = 2 * (x * z - w * y),
    n = Math.hypot(hx, hz);
  return n > 1e-9 ? { x: hx / n, z: hz / n } : { x: 1, z: 0 };
}
