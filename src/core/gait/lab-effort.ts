/** The gait lab's effort figure: positive joint work from the joint motors' PD law (see lab.ts's comment). */
import { JOINTS, PART_COUNT } from '../body/model.ts';
import { motorAngles, quatAt } from './angles.ts';
import type { GaitLabInput, LabMotors } from './lab-series.ts';

/** Positive joint work (J) over frames [from, to) from the PD law (see the module's comment). */
export function positiveWork(input: GaitLabInput, motors: LabMotors, from: number, to: number): number {
  const a = input.poses,
    dt = input.every / input.stepHz;
  const nj = JOINTS.length;
  const ang = new Float64Array(nj * 3),
    next = new Float64Array(nj * 3);
  const read = (f: number, out: Float64Array) => {
    for (let j = 0; j < nj; j++) motorAngles(a, quatAt(f, JOINTS[j].parent), quatAt(f, JOINTS[j].child), out, j * 3);
  };
  let work = 0;
  if (to - from < 1) return 0;
  read(from, ang);
  for (let f = from; f < to; f++) {
    read(f + 1, next);
    for (let j = 0; j < nj; j++) {
      const jt = JOINTS[j],
        c = jt.child,
        kp = motors.gains[j * 2],
        kd = motors.gains[j * 2 + 1],
        lim = motors.limits[c];
      let power = 0;
      for (let ax = jt.kind === 'hinge' ? 2 : 0; ax < 3; ax++) {
        const w = (next[j * 3 + ax] - ang[j * 3 + ax]) / dt;
        const tau = kp * (motors.targets[f * PART_COUNT * 3 + c * 3 + ax] - ang[j * 3 + ax]) - kd * w;
        power += Math.max(-lim, Math.min(lim, tau)) * w;
      }
      if (power > 0) work += power * dt;
    }
    ang.set(next);
  }
  return work;
}
