import { PART_COUNT, PARTS, partMass } from '../../body/model.ts';
import type { EncodingBaseConfig } from '../schema.ts';

const G = 9.81;

/**
 * Maximum torque, force and push-off per part. A torque applied to a part (torque encodings) is
 * at most torqueScale * m * g * length: enough to lift the part about its end, so a hand cannot
 * spin at absurd rates. Torques that large on light distal parts already strain the impulse
 * solver; adult joint strengths (Part.maxTorque: ~180 N·m at hip and knee) are only safe through
 * joint motors, which the solver handles together with the limits (the motor encoding).
 * Forces: a multiple of the part's weight.
 */
export interface PartStrengths {
  /** Torque encodings: torque applied to the part itself (N·m). */
  torque: Float32Array;
  /** Motor encoding: peak torque of the joint between the part and its parent (N·m). */
  motor: Float32Array;
  force: Float32Array;
  pushOff: Float32Array;
}

export function partStrengths(enc: EncodingBaseConfig): PartStrengths {
  const torque = new Float32Array(PART_COUNT),
    force = new Float32Array(PART_COUNT),
    pushOff = new Float32Array(PART_COUNT);
  const motor = new Float32Array(PART_COUNT);
  for (let i = 0; i < PART_COUNT; i++) {
    const w = partMass(i) * G;
    torque[i] = enc.torqueScale * w * PARTS[i].length;
    motor[i] = enc.torqueScale * PARTS[i].maxTorque;
    force[i] = enc.forceScale * w;
    pushOff[i] = enc.pushOffScale * w;
  }
  return { torque, force, pushOff, motor };
}
