/**
 * The joints' ranges as motor targets see them, and the one clamp every controller applies to
 * its targets before they reach the engine (model.ts holds the limits themselves).
 */
import { JOINTS, PART_COUNT } from './model.ts';

/** Per part: the limits of the joint to its parent as [lo, hi] per local axis x, y, z. */
export const JOINT_RANGES: Float32Array = (() => {
  const r = new Float32Array(PART_COUNT * 6);
  for (const j of JOINTS) {
    const o = j.child * 6;
    if (j.kind === 'hinge') {
      r[o + 4] = j.limits[0];
      r[o + 5] = j.limits[1];
    } else {
      r.set([j.limits.x[0], j.limits.x[1], j.limits.y[0], j.limits.y[1], j.limits.z[0], j.limits.z[1]], o);
    }
  }
  return r;
})();

/**
 * Clamps motor targets (3 per part, in model order) to the joints' ranges, in place: the model's,
 * or a task's own (body/ranges.ts jointRanges, the task's body setting).
 */
export function clampTargets(t: Float32Array | Float64Array, ranges: Float32Array = JOINT_RANGES): void {
  for (let j = 0; j < PART_COUNT * 3; j++) {
    const lo = ranges[j * 2],
      hi = ranges[j * 2 + 1];
    t[j] = t[j] < lo ? lo : t[j] > hi ? hi : t[j];
  }
}
