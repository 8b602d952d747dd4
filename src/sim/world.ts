/**
 * Builds a Rapier world for one episode from the model data and the task config, as the engine
 * contract's RagdollSim (sim/engine.ts). Creation order (ground, then parts in model order, then
 * joints in model order) is fixed: it decides handle numbers and solver order, and so the result
 * bit for bit. The build's module is passed in (`R`): the Rapier builds share one API, and which
 * one simulates is the caller's choice (sim/engines.ts), never a module's state.
 */
import type RAPIER_T from '@dimforge/rapier3d-deterministic-compat';
import { PART, PARTS, partMass, type Shape } from '../core/body/model.ts';
import { bodyJoints } from '../core/body/ranges.ts';
import type { SolverConfig, TaskConfig } from '../core/task.ts';
import { getEncoding, partStrengths } from '../core/control/encodings.ts';
import type { RagdollSim } from './engine.ts';
import { buildGround, groundLift } from './ground.ts';
import type { GroundModel } from '../core/scenario/ground.ts';

/** A Rapier build's module (every build has this API). */
export type Rapier = typeof RAPIER_T;
type World = RAPIER_T.World;
type RigidBody = RAPIER_T.RigidBody;
type Collider = RAPIER_T.Collider;

/** Spawn height above the ground: the soles start just clear of it, never inside. */
export const SPAWN_LIFT = 0.002;
/** Joint friction stand-in: mild angular damping keeps limbs from spinning forever. */
const ANGULAR_DAMPING = 0.3;

/** The Rapier family's RagdollSim: the contract (sim/engine.ts) and the Rapier objects behind it. */
export interface RagdollWorld extends RagdollSim {
  world: World;
  ground: Collider;
  /** The bumps' heightfield (task.ground kind 'bumps'); null otherwise. */
  patch: Collider | null;
  groundModel: GroundModel;
  bodies: RigidBody[];
  colliders: Collider[];
  /** Per joint (model order): its handle, child part and whether it is a hinge. */
  joints: Array<{ handle: number; child: number; hinge: boolean }>;
  /** Motor encodings: stiffness and damping per joint (model order, pairs); null otherwise. */
  motorGains: Float64Array | null;
}

/**
 * Joint motor gains (force-based PD): a motor reaches its full strength at MOTOR_SATURATION rad
 * from its target; damping is MOTOR_DAMPING seconds times the stiffness (about critical for
 * the limbs' inertia at 60 Hz).
 */
const MOTOR_SATURATION = 0.3;
const MOTOR_DAMPING = 0.08;

export function motorGains(strength: number, damping = MOTOR_DAMPING): { stiffness: number; damping: number } {
  const stiffness = strength / MOTOR_SATURATION;
  return { stiffness, damping: stiffness * damping };
}

function colliderDesc(R: Rapier, shape: Shape): RAPIER_T.ColliderDesc {
  switch (shape.kind) {
    case 'box':
      return R.ColliderDesc.cuboid(shape.hx, shape.hy, shape.hz);
    case 'capsule':
      return R.ColliderDesc.capsule(shape.halfHeight, shape.radius);
    case 'ball':
      return R.ColliderDesc.ball(shape.radius);
  }
}

/** The light ends of the limbs that take armature (task.solver.distalArmature). */
const DISTAL: readonly number[] = [PART.handL, PART.handR, PART.footL, PART.footR];

export function buildWorld(R: Rapier, task: TaskConfig): RagdollWorld {
  const world = new R.World({ x: 0, y: task.gravity, z: 0 });
  try {
    const axes = motorAxes(R);
    return withContract(R, populate(R, axes, world, task), axes);
  } catch (e) {
    // A world is WASM memory the garbage collector never reclaims: free it on the way out.
    world.free();
    throw e;
  }
}

function populate(R: Rapier, axes: MotorAxes, world: World, task: TaskConfig): RapierParts {
  const motors = getEncoding(task.encoding.name).usesMotors ? partStrengths(task.encoding).motor : null;
  world.timestep = 1 / task.stepHz;
  world.integrationParameters.numSolverIterations = task.solverIterations;
  const solver = task.solver;
  if (solver) {
    world.integrationParameters.numInternalPgsIterations = solver.pgsIterations;
    world.integrationParameters.normalizedPredictionDistance = solver.predictionDistance;
  }

  // The ground first (core/scenario/ground.ts): flat ground is the box it always was.
  const { box: ground, patch, model: groundModel } = buildGround(R, world, task);
  const lift = SPAWN_LIFT + groundLift(groundModel);

  const bodies: RigidBody[] = [];
  const colliders: Collider[] = [];
  const groups = selfContactGroups(solver);
  for (let i = 0; i < PARTS.length; i++) {
    const p = PARTS[i];
    const desc = R.RigidBodyDesc.dynamic()
      .setTranslation(p.center[0] + task.start.x, p.center[1] + lift, p.center[2] + task.start.z)
      .setAngularDamping(ANGULAR_DAMPING)
      .setCanSleep(false);
    if (solver && solver.distalArmature > 0 && DISTAL.includes(i)) {
      // Added to the collider's own mass properties: no extra mass, only rotational inertia.
      const a = solver.distalArmature;
      desc.setAdditionalMassProperties(0, { x: 0, y: 0, z: 0 }, { x: a, y: a, z: a }, { x: 0, y: 0, z: 0, w: 1 });
    }
    const body = world.createRigidBody(desc);
    // Same friction on parts and ground: the default "average" combine rule then gives groundFriction.
    const cd = colliderDesc(R, p.shape).setMass(partMass(i)).setFriction(task.groundFriction).setRestitution(0);
    if (groups) cd.setCollisionGroups(groups[i]);
    const c = world.createCollider(cd, body);
    bodies.push(body);
    colliders.push(c);
  }

  const joints: RagdollWorld['joints'] = [];
  // The model's joints with the task's ranges (task.body; absent: the model's own).
  const modelJoints = bodyJoints(task.body);
  const gains = motors ? new Float64Array(modelJoints.length * 2) : null;
  const raw = world.impulseJoints.raw;
  for (const j of modelJoints) {
    const a = PARTS[j.parent].center,
      b = PARTS[j.child].center;
    const a1 = { x: j.anchor[0] - a[0], y: j.anchor[1] - a[1], z: j.anchor[2] - a[2] };
    const a2 = { x: j.anchor[0] - b[0], y: j.anchor[1] - b[1], z: j.anchor[2] - b[2] };
    if (j.kind === 'hinge') {
      const data = R.JointData.revolute(a1, a2, { x: j.axis[0], y: j.axis[1], z: j.axis[2] });
      const joint = world.createImpulseJoint(
        data,
        bodies[j.parent],
        bodies[j.child],
        true,
      ) as RAPIER_T.RevoluteImpulseJoint;
      joint.setContactsEnabled(false);
      joint.setLimits(j.limits[0], j.limits[1]);
      joints.push({ handle: joint.handle, child: j.child, hinge: true });
    } else {
      const data = R.JointData.spherical(a1, a2);
      const joint = world.createImpulseJoint(data, bodies[j.parent], bodies[j.child], true);
      joint.setContactsEnabled(false);
      // The JS wrapper of a spherical joint has no limit methods; the raw joint set does, per axis.
      raw.jointSetLimits(joint.handle, R.JointAxis.AngX as number, j.limits.x[0], j.limits.x[1]);
      raw.jointSetLimits(joint.handle, R.JointAxis.AngY as number, j.limits.y[0], j.limits.y[1]);
      raw.jointSetLimits(joint.handle, R.JointAxis.AngZ as number, j.limits.z[0], j.limits.z[1]);
      joints.push({ handle: joint.handle, child: j.child, hinge: false });
    }
    if (motors) {
      const last = joints[joints.length - 1];
      const { stiffness, damping } = motorGains(motors[j.child], solver?.motorDamping);
      gains![(joints.length - 1) * 2] = stiffness;
      gains![(joints.length - 1) * 2 + 1] = damping;
      for (const axis of last.hinge ? axes.hinge : axes.ball) {
        raw.jointConfigureMotorModel(last.handle, axis, R.MotorModel.ForceBased as number);
        raw.jointSetMotorMaxForce(last.handle, axis, motors[j.child]);
        raw.jointConfigureMotorPosition(last.handle, axis, 0, stiffness, damping);
      }
    }
  }
  return { world, ground, patch, groundModel, bodies, colliders, joints, motorGains: gains };
}

/** The Rapier objects populate() makes; withContract adds the contract's methods. */
type RapierParts = Omit<RagdollWorld, 'setMotorTargets' | 'touchesGround' | 'step' | 'free'>;

/**
 * Collision groups (Rapier InteractionGroups: membership bits << 16 | filter bits) per part for
 * task.solver.selfContacts 'lowerLegs': every part meets the ground (whose groups are the
 * default, all bits), and of the ragdoll's own pairs only a shin or foot meets the other leg's
 * shin or foot. Arms against the torso, thigh against thigh and so on lie within the contact
 * prediction distance of each other all episode long (the thighs 4.4 cm apart, an upper arm
 * 1 cm from the chest): each such pair cost a contact manifold and solver constraints every
 * step for contacts a walk never makes. Absent or 'all': every pair but jointed neighbours, as
 * before the setting existed.
 */
const LOWER_L = [PART.shinL, PART.footL],
  LOWER_R = [PART.shinR, PART.footR];
const GROUND_BIT = 0x1,
  LEFT_BIT = 0x2,
  RIGHT_BIT = 0x4,
  REST_BIT = 0x8;
function selfContactGroups(solver: SolverConfig | undefined): number[] | null {
  if (!solver?.selfContacts || solver.selfContacts === 'all') return null;
  return PARTS.map((_, i) =>
    LOWER_L.includes(i)
      ? (LEFT_BIT << 16) | GROUND_BIT | RIGHT_BIT
      : LOWER_R.includes(i)
        ? (RIGHT_BIT << 16) | GROUND_BIT | LEFT_BIT
        : (REST_BIT << 16) | GROUND_BIT,
  );
}

/**
 * The contract's methods on the Rapier objects. step() calls the physics pipeline itself: the
 * JS World.step of rapier.js 0.21 then re-maps every body, collider and joint handle (about a
 * hundred JS<->WASM crossings and closures a step, ~5 % of a walking episode) for objects a step
 * never creates here. The pipeline call and its arguments are World.step's own, so the
 * trajectory is the same bit for bit.
 */
function withContract(R: Rapier, p: RapierParts, axes: MotorAxes): RagdollWorld {
  const rw = p as RagdollWorld;
  const w = p.world;
  const gravity = R.VectorOps.intoRaw(w.gravity);
  const pipeline = w.physicsPipeline.raw,
    params = w.integrationParameters.raw;
  const islands = w.islands.raw,
    broad = w.broadPhase.raw,
    narrow = w.narrowPhase.raw;
  const bodySet = w.bodies.raw,
    colliderSet = w.colliders.raw,
    soft = w.softBodies.raw;
  const jointSet = w.impulseJoints.raw,
    multibody = w.multibodyJoints.raw,
    ccd = w.ccdSolver.raw;
  // Contacts change only in a step: a part's answer is kept until the next one. evaluate() asks
  // for the feet in the sensors, the gait trace and the samples, often at the same state (the
  // trace after step s, the sensors before step s + 1): each query is a contact-pair lookup and a
  // manifold walk across the JS<->WASM boundary.
  let stepped = 0;
  const askedAt = new Float64Array(p.colliders.length).fill(-1);
  const answer = new Uint8Array(p.colliders.length);
  rw.step = () => {
    pipeline.step(gravity, params, islands, broad, narrow, bodySet, colliderSet, soft, jointSet, multibody, ccd);
    stepped++;
  };
  rw.free = () => {
    gravity.free();
    w.free();
  };
  rw.touchesGround = (part) => {
    if (askedAt[part] !== stepped) {
      askedAt[part] = stepped;
      answer[part] = touchesGround(rw, rw.colliders[part]) ? 1 : 0;
    }
    return answer[part] === 1;
  };
  rw.setMotorTargets = (target) => setMotorTargets(rw, axes, target);
  return rw;
}

/** Points every joint motor at its target (a hinge's only axis is its z target). */
function setMotorTargets(rw: RapierParts, motor: MotorAxes, target: Float32Array): void {
  const raw = rw.world.impulseJoints.raw,
    gains = rw.motorGains;
  if (!gains) return;
  for (let i = 0; i < rw.joints.length; i++) {
    const j = rw.joints[i],
      axes = j.hinge ? motor.hinge : motor.ball;
    for (let a = 0; a < axes.length; a++) {
      raw.jointConfigureMotorPosition(
        j.handle,
        axes[a],
        target[j.child * 3 + (j.hinge ? 2 : a)],
        gains[i * 2],
        gains[i * 2 + 1],
      );
    }
  }
}

/** The motorised axes of a hinge (a revolute joint's free axis is its local x) and of a ball joint. */
interface MotorAxes {
  hinge: readonly number[];
  ball: readonly number[];
}
// JointAxis is an enum of the shared API; read from the build's module, which is loaded on demand.
function motorAxes(R: Rapier): MotorAxes {
  return {
    hinge: [R.JointAxis.AngX as number],
    ball: [R.JointAxis.AngX as number, R.JointAxis.AngY as number, R.JointAxis.AngZ as number],
  };
}

/** Whether a collider touches the ground (an active contact within 1 cm). */
export function touchesGround(rw: RagdollWorld, c: Collider): boolean {
  let touching = false;
  const check = (m: RAPIER_T.TempContactManifold) => {
    for (let i = 0; i < m.numContacts(); i++)
      if (m.contactDist(i) <= 0.01) {
        touching = true;
        return;
      }
  };
  rw.world.contactPair(rw.ground, c, check);
  if (!touching && rw.patch) rw.world.contactPair(rw.patch, c, check);
  return touching;
}
