/**
 * What a controller reads (core/control/controller.ts Sensors), straight from the engine. The one
 * place sensor values are made: a new sensor is a field of Sensors (createSensors) and its lines
 * here, and every episode (evaluate(), play mode) reads it the same way.
 */
import type { Sensors } from '../core/control/controller.ts';
import { PART, PART_COUNT, PARTS, partMass, totalMass } from '../core/body/model.ts';
import type { RagdollSim } from './engine.ts';

/** Part masses (kg), in model order. */
const PART_MASS = Float64Array.from(PARTS, (_, i) => partMass(i));
const MASS = totalMass();

/** Every sensor into `out`: per part position, rotation and angular velocity; the centre of mass and its velocity; foot contacts. */
export function readSensors(sim: RagdollSim, out: Sensors): void {
  let mx = 0,
    my = 0,
    mz = 0,
    vx = 0,
    vy = 0,
    vz = 0;
  for (let i = 0; i < PART_COUNT; i++) {
    const b = sim.bodies[i],
      m = PART_MASS[i];
    const p = b.translation(),
      q = b.rotation(),
      w = b.angvel(),
      v = b.linvel();
    out.pos[i * 3] = p.x;
    out.pos[i * 3 + 1] = p.y;
    out.pos[i * 3 + 2] = p.z;
    out.rot[i * 4] = q.x;
    out.rot[i * 4 + 1] = q.y;
    out.rot[i * 4 + 2] = q.z;
    out.rot[i * 4 + 3] = q.w;
    out.angvel[i * 3] = w.x;
    out.angvel[i * 3 + 1] = w.y;
    out.angvel[i * 3 + 2] = w.z;
    mx += m * p.x;
    my += m * p.y;
    mz += m * p.z;
    vx += m * v.x;
    vy += m * v.y;
    vz += m * v.z;
  }
  out.com[0] = mx / MASS;
  out.com[1] = my / MASS;
  out.com[2] = mz / MASS;
  out.comVel[0] = vx / MASS;
  out.comVel[1] = vy / MASS;
  out.comVel[2] = vz / MASS;
  out.contactL = sim.touchesGround(PART.footL);
  out.contactR = sim.touchesGround(PART.footR);
}
