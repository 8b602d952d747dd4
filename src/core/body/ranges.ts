/**
 * The body-model setting of a task (`task.body`): joint ranges other than the model's own. Absent,
 * or a field absent, is the model as it is (model.ts), bit for bit: the same joint list and the
 * same motor-target ranges objects every task used before the setting existed.
 *
 * The hips' sideways range is the one that matters for balance: the model lets a hip abduct
 * 0.7 rad (40 degrees) and adduct 0.3 rad (17 degrees), where the American Academy of Orthopaedic
 * Surgeons' average adult range of motion (Joint Motion: Method of Measuring and Recording, 1965;
 * the figures physiotherapy texts quote) is 45 degrees of abduction (0.79 rad) and 30 degrees of
 * adduction (0.52 rad), and Roaas and Andersson (1982, Acta Orthop Scand 53:205-208, 210 men aged
 * 30-40) measured 39 +/- 7 and 31 +/- 7 degrees. A recovery step outward clamped at the 0.7 rad
 * limit (docs/walking.md) is what the wider range is for; a crossing step needs the adduction.
 */
import { z } from 'zod';
import { finite } from '../validate.ts';
import { JOINTS, PART, type Joint } from './model.ts';
import { JOINT_RANGES } from './joints.ts';

const LEFT_HIP = JOINTS.find((j) => j.child === PART.thighL)!;
/** Hip abduction and adduction limits (rad) of the model (model.ts HIP_L, mirrored in HIP_R). */
export const MODEL_HIP_ABDUCTION = LEFT_HIP.kind === 'ball' ? LEFT_HIP.limits.x[1] : 0;
export const MODEL_HIP_ADDUCTION = LEFT_HIP.kind === 'ball' ? -LEFT_HIP.limits.x[0] : 0;

export const BodySchema = z
  .object({
    /** How far each hip abducts (rad; the thigh out to its side). Absent: the model's 0.7. */
    hipAbduction: finite().min(0.3).max(1.2).optional(),
    /** How far each hip adducts (rad; the thigh across the other). Absent: the model's 0.3. */
    hipAdduction: finite().min(0.1).max(0.7).optional(),
  })
  .strict();
export type BodyConfig = z.infer<typeof BodySchema>;

/** Whether a body setting changes nothing: no setting, or none of its fields given. */
function isModel(body: BodyConfig | undefined): boolean {
  return body?.hipAbduction === undefined && body?.hipAdduction === undefined;
}

/**
 * The joints with the task's ranges (model order, as JOINTS). The left hip abducts toward +x
 * rotation (its thigh out to -z), the right toward -x: the mirror of each other.
 */
export function bodyJoints(body: BodyConfig | undefined): readonly Joint[] {
  if (isModel(body)) return JOINTS;
  const ab = body!.hipAbduction ?? MODEL_HIP_ABDUCTION,
    ad = body!.hipAdduction ?? MODEL_HIP_ADDUCTION;
  return JOINTS.map((j): Joint => {
    if (j.kind !== 'ball' || (j.child !== PART.thighL && j.child !== PART.thighR)) return j;
    const x: readonly [number, number] = j.child === PART.thighL ? [-ad, ab] : [-ab, ad];
    return { ...j, limits: { ...j.limits, x } };
  });
}

/** The motor-target ranges (joints.ts JOINT_RANGES' layout) of the task's joints. */
export function jointRanges(body: BodyConfig | undefined): Float32Array {
  if (isModel(body)) return JOINT_RANGES;
  const r = new Float32Array(JOINT_RANGES);
  for (const j of bodyJoints(body))
    if (j.kind === 'ball' && (j.child === PART.thighL || j.child === PART.thighR))
      r.set([j.limits.x[0], j.limits.x[1]], j.child * 6);
  return r;
}
