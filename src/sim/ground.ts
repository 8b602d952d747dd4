/**
 * The ground's colliders, from the pure ground model (core/scenario/ground.ts): one wide box for
 * flat ground (created exactly as before the ground field existed, so flat episodes replay bit
 * for bit), the same box tilted for a slope, or the box plus a heightfield patch for bumps.
 */
import type RAPIER_T from '@dimforge/rapier3d-deterministic-compat';
import {
  BUMPS_BEHIND,
  groundModel,
  slopeQuaternion,
  yawQuaternion,
  type GroundModel,
  type GroundTask,
} from '../core/scenario/ground.ts';

export interface Ground {
  /** The box every ground kind has. */
  box: RAPIER_T.Collider;
  /** Bumps: the heightfield over the walk; null otherwise. */
  patch: RAPIER_T.Collider | null;
  model: GroundModel;
}

/** How far the feet start above the ground's height at the start: a slope rises under the toes. */
export function groundLift(m: GroundModel): number {
  return m.kind === 'slope' ? Math.abs(m.tan) * 0.2 : 0;
}

/** `R`: the Rapier build's module the world was made with. */
export function buildGround(
  R: typeof RAPIER_T,
  world: RAPIER_T.World,
  task: GroundTask & { arenaRadius: number; groundFriction: number },
): Ground {
  const model = groundModel(task);
  const half = task.arenaRadius + 10;
  const box = R.ColliderDesc.cuboid(half, 0.5, half).setFriction(task.groundFriction).setRestitution(0);
  if (model.kind === 'slope') {
    // The box's top face through the start, tilted: its centre half a metre below along the normal.
    const q = slopeQuaternion(model);
    const nx = -model.sin * model.dx,
      ny = model.cos,
      nz = -model.sin * model.dz;
    const body = world.createRigidBody(
      R.RigidBodyDesc.fixed()
        .setTranslation(model.sx - 0.5 * nx, -0.5 * ny, model.sz - 0.5 * nz)
        .setRotation(q),
    );
    return { box: world.createCollider(box, body), patch: null, model };
  }
  const groundBody = world.createRigidBody(R.RigidBodyDesc.fixed().setTranslation(task.start.x, -0.5, task.start.z));
  const boxCollider = world.createCollider(box, groundBody);
  if (model.kind !== 'bumps') return { box: boxCollider, patch: null, model };
  // The heightfield spans [-0.5, 0.5] x scale in its local x (along the walk) and z (across),
  // columns along x, rows along z; its centre lies half its length ahead of where it begins.
  const len = model.cols * model.cell,
    wid = model.rows * model.cell;
  const mid = len / 2 - BUMPS_BEHIND;
  const patchBody = world.createRigidBody(
    R.RigidBodyDesc.fixed()
      .setTranslation(model.sx + model.dx * mid, 0, model.sz + model.dz * mid)
      .setRotation(yawQuaternion(model.dx, model.dz)),
  );
  const hf = R.ColliderDesc.heightfield(model.rows, model.cols, model.heights, { x: len, y: 1, z: wid })
    .setFriction(task.groundFriction)
    .setRestitution(0);
  return { box: boxCollider, patch: world.createCollider(hf, patchBody), model };
}
