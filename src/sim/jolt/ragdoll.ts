/**
 * The ragdoll in Jolt (the single-thread WASM SIMD, cross-platform-deterministic build that
 * scripts/jolt/build.sh makes, vendor/jolt/), built from the model data and the task config as
 * sim/world.ts builds it in Rapier: the same shapes, masses, centres, anchors, joint limits,
 * motor gains and caps, distal armature, angular damping and friction, no collisions between
 * jointed neighbours, the same ground (flat, slope or bumps). Creation order is fixed (ground,
 * parts in model order, joints in model order), as in world.ts.
 *
 * Jolt's frames: a six-DOF constraint's rotation X axis is its twist axis, so a ball joint's
 * constraint frame puts X on the model's vertical (its y limits: twist), Y on the lateral axis
 * (z limits) and Z on the forward axis (x limits); pyramid swing limits may be asymmetric, as the
 * model's are. A hinge turns about the model's lateral axis, as in Rapier.
 */
import { JOINTS, PARTS, PART, partMass, type Shape } from '../../core/body/model.ts';
import type { TaskConfig } from '../../core/task.ts';
import { getEncoding, partStrengths } from '../../core/control/encodings.ts';
import { sinCosSmall } from '../../core/util/exact-math.ts';
import { hashFloats } from '../../core/util/hash.ts';
import type { Quat, RagdollSim, SimBody, Vec3 } from '../engine.ts';
import { BUMPS_BEHIND, groundModel, slopeQuaternion, type GroundModel } from '../../core/scenario/ground.ts';
import { motorGains, selfPairCollides, SPAWN_LIFT } from '../world.ts';
import { groundLift } from '../ground.ts';
/** world.ts's joint friction stand-in (not exported there): the same ragdoll needs the same value. */
const ANGULAR_DAMPING = 0.3;

/** The vendored build (vendor/jolt/build.json says how it was made). */
export const JOLT_BUILD = 'jolt-physics.simd-det.wasm-compat (JoltPhysics.js 1.0.1, Jolt 5.5.0)';

// The build's JS API is emscripten's WebIDL glue: untyped here, used through a few calls only.
// eslint-disable-next-line @typescript-eslint/no-explicit-any
export type JoltModule = any;

/** Loads and initialises the vendored build (the wasm is inlined: no fetch, no files). */
export async function loadJolt(): Promise<JoltModule> {
  const init = (await import('../../../vendor/jolt/jolt-physics.simd-det.wasm-compat.js')).default;
  return init();
}

/** Jolt's solver iterations (PhysicsSettings). */
export interface JoltSolver { velocitySteps: number; positionSteps: number }

const LAYER_STATIC = 0, LAYER_MOVING = 1;
const DISTAL: readonly number[] = [PART.handL, PART.handR, PART.footL, PART.footR];

/** Jolt's default convex radius, less for thin boxes (it must not exceed a half extent). */
function convexRadius(s: { hx: number; hy: number; hz: number }): number {
  return Math.min(0.05, 0.5 * Math.min(s.hx, s.hy, s.hz));
}

/**
 * The quaternion of a rotation vector (axis times angle) from + - x / and sqrt only (no
 * Math.sin: it differs between JS engines): halve the half angle until it is within
 * sinCosSmall's range, then double back.
 */
export function quatFromRotationVector(x: number, y: number, z: number): Quat {
  const angle = Math.sqrt(x * x + y * y + z * z);
  if (angle === 0) return { x: 0, y: 0, z: 0, w: 1 };
  let a = angle / 2, halvings = 0;
  while (a > Math.PI / 4) { a /= 2; halvings++; }
  let { sin, cos } = sinCosSmall(a);
  for (let i = 0; i < halvings; i++) [sin, cos] = [2 * sin * cos, cos * cos - sin * sin];
  const k = sin / angle;
  return { x: x * k, y: y * k, z: z * k, w: cos };
}

/** A built Jolt ragdoll: the contract's RagdollSim plus the Jolt objects behind it. */
export interface JoltRagdoll extends RagdollSim {
  /** The Jolt interface (physics system, allocator, job system) of this episode. */
  readonly jolt: JoltModule;
}

/**
 * The module instances with a world alive. Only one Jolt world may exist at a time per module
 * instance: JoltInterface registers Jolt's global type factory when made and removes it when
 * destroyed, so a second one would pull it from under the first.
 */
const LIVE = new WeakSet<object>();

/** Builds the ragdoll for one episode in a fresh Jolt world (free() the previous one first). */
export function buildJoltRagdoll(J: JoltModule, task: TaskConfig, solver: JoltSolver): JoltRagdoll {
  if (LIVE.has(J)) throw new Error('sim/jolt: a Jolt world of this module is still alive: free() it before building the next (Jolt keeps one global type factory per module)');
  const temps: JoltModule[] = [];
  const t = <T>(o: T): T => { temps.push(o); return o; };
  const vec = (x: number, y: number, z: number) => t(new J.Vec3(x, y, z));
  const rvec = (x: number, y: number, z: number) => t(new J.RVec3(x, y, z));

  const settings = t(new J.JoltSettings());
  settings.mMaxBodies = 64;
  settings.mMaxBodyPairs = 1024;
  settings.mMaxContactConstraints = 1024;
  const pairs = new J.ObjectLayerPairFilterTable(2);
  pairs.EnableCollision(LAYER_STATIC, LAYER_MOVING);
  pairs.EnableCollision(LAYER_MOVING, LAYER_MOVING);
  const bp = new J.BroadPhaseLayerInterfaceTable(2, 2);
  bp.MapObjectToBroadPhaseLayer(LAYER_STATIC, t(new J.BroadPhaseLayer(0)));
  bp.MapObjectToBroadPhaseLayer(LAYER_MOVING, t(new J.BroadPhaseLayer(1)));
  settings.mObjectLayerPairFilter = pairs;
  settings.mBroadPhaseLayerInterface = bp;
  settings.mObjectVsBroadPhaseLayerFilter = new J.ObjectVsBroadPhaseLayerFilterTable(bp, 2, pairs, 2);
  // The interface owns the three filters from here on and deletes them with itself.
  const jolt = new J.JoltInterface(settings);
  try {
    const system = jolt.GetPhysicsSystem();
    const ps = t(new J.PhysicsSettings());
    ps.mNumVelocitySteps = solver.velocitySteps;
    ps.mNumPositionSteps = solver.positionSteps;
    ps.mDeterministicSimulation = true;
    system.SetPhysicsSettings(ps);
    system.SetGravity(vec(0, task.gravity, 0));
    const bi = system.GetBodyInterface();

    // The ground first, as world.ts builds it (sim/ground.ts): the box, tilted for a slope, plus
    // the bumps' surface.
    const model = groundModel(task);
    const grounds = buildJoltGround(J, bi, task, model, t);
    const lift = SPAWN_LIFT + groundLift(model);

    // Parts: jointed neighbours never collide (Rapier: contacts disabled on the joint). The
    // filter is reference-counted by the bodies' collision groups: they delete it, not free().
    const filter = new J.GroupFilterTable(PARTS.length);
    for (const j of JOINTS) filter.DisableCollision(j.parent, j.child);
    const solverCfg = task.solver;
    for (let a = 0; a < PARTS.length; a++) {
      for (let b = a + 1; b < PARTS.length; b++) if (!selfPairCollides(a, b, solverCfg)) filter.DisableCollision(a, b);
    }
    const bodies: JoltModule[] = [];
    for (let i = 0; i < PARTS.length; i++) {
      const p = PARTS[i];
      const shape = makeShape(J, p.shape, t);
      const bcs = t(new J.BodyCreationSettings(shape, rvec(p.center[0] + task.start.x, p.center[1] + lift, p.center[2] + task.start.z), t(new J.Quat(0, 0, 0, 1)), J.EMotionType_Dynamic, LAYER_MOVING));
      const mp = shape.GetMassProperties();
      mp.ScaleToMass(partMass(i));
      if (solverCfg && solverCfg.distalArmature > 0 && DISTAL.includes(i)) {
        // Armature: rotational inertia added on every axis, no mass (world.ts).
        const a = solverCfg.distalArmature, m = mp.mInertia;
        const ax = m.GetAxisX(), ay = m.GetAxisY(), az = m.GetAxisZ();
        m.SetAxisX(vec(ax.GetX() + a, ax.GetY(), ax.GetZ()));
        m.SetAxisY(vec(ay.GetX(), ay.GetY() + a, ay.GetZ()));
        m.SetAxisZ(vec(az.GetX(), az.GetY(), az.GetZ() + a));
        mp.mInertia = m;
      }
      bcs.mOverrideMassProperties = J.EOverrideMassProperties_MassAndInertiaProvided;
      bcs.mMassPropertiesOverride = mp;
      bcs.mAngularDamping = ANGULAR_DAMPING;
      bcs.mLinearDamping = 0; // Rapier's default; Jolt's is 0.05
      bcs.mAllowSleeping = false;
      bcs.mFriction = task.groundFriction;
      bcs.mRestitution = 0;
      bcs.mCollisionGroup = t(new J.CollisionGroup(filter, 0, i));
      const body = bi.CreateBody(bcs);
      bi.AddBody(body.GetID(), J.EActivation_Activate);
      bodies.push(body);
    }

    const motors = getEncoding(task.encoding.name).usesMotors ? partStrengths(task.encoding).motor : null;
    const gains = motors ? new Float64Array(JOINTS.length * 2) : null;
    const joints: Array<{ c: JoltModule; child: number; hinge: boolean }> = [];
    JOINTS.forEach((j, k) => {
      const ax = j.anchor[0] + task.start.x, ay = j.anchor[1] + lift, az = j.anchor[2] + task.start.z;
      let c: JoltModule;
      if (j.kind === 'hinge') {
        const s = t(new J.HingeConstraintSettings());
        s.mSpace = J.EConstraintSpace_WorldSpace;
        s.mPoint1 = s.mPoint2 = rvec(ax, ay, az);
        s.mHingeAxis1 = s.mHingeAxis2 = vec(j.axis[0], j.axis[1], j.axis[2]);
        s.mNormalAxis1 = s.mNormalAxis2 = vec(1, 0, 0);
        s.mLimitsMin = j.limits[0];
        s.mLimitsMax = j.limits[1];
        c = J.castObject(s.Create(bodies[j.parent], bodies[j.child]), J.HingeConstraint);
      } else {
        const s = t(new J.SixDOFConstraintSettings());
        s.mSpace = J.EConstraintSpace_WorldSpace;
        s.mPosition1 = s.mPosition2 = rvec(ax, ay, az);
        s.mAxisX1 = s.mAxisX2 = vec(0, 1, 0);
        s.mAxisY1 = s.mAxisY2 = vec(0, 0, 1);
        s.mSwingType = J.ESwingType_Pyramid;
        s.MakeFixedAxis(J.SixDOFConstraintSettings_EAxis_TranslationX);
        s.MakeFixedAxis(J.SixDOFConstraintSettings_EAxis_TranslationY);
        s.MakeFixedAxis(J.SixDOFConstraintSettings_EAxis_TranslationZ);
        s.SetLimitedAxis(J.SixDOFConstraintSettings_EAxis_RotationX, j.limits.y[0], j.limits.y[1]);
        s.SetLimitedAxis(J.SixDOFConstraintSettings_EAxis_RotationY, j.limits.z[0], j.limits.z[1]);
        s.SetLimitedAxis(J.SixDOFConstraintSettings_EAxis_RotationZ, j.limits.x[0], j.limits.x[1]);
        c = J.castObject(s.Create(bodies[j.parent], bodies[j.child]), J.SixDOFConstraint);
      }
      system.AddConstraint(c);
      const hinge = j.kind === 'hinge';
      if (motors && gains) {
        const strength = motors[j.child];
        const { stiffness, damping } = motorGains(strength, solverCfg?.motorDamping);
        gains[k * 2] = stiffness;
        gains[k * 2 + 1] = damping;
        const axes = hinge ? [null] : ROT_AXES.map((n) => J[n] as number);
        for (const axis of axes) {
          const m = axis === null ? c.GetMotorSettings() : c.GetMotorSettings(axis);
          m.mSpringSettings.mMode = J.ESpringMode_StiffnessAndDamping;
          m.mSpringSettings.mStiffness = stiffness;
          m.mSpringSettings.mDamping = damping;
          m.mMinTorqueLimit = -strength;
          m.mMaxTorqueLimit = strength;
          if (axis === null) c.SetMotorState(J.EMotorState_Position);
          else c.SetMotorState(axis, J.EMotorState_Position);
        }
      }
      joints.push({ c, child: j.child, hinge });
    });

    for (const o of temps) J.destroy(o);
    temps.length = 0;
    const touching = new Uint8Array(PARTS.length);
    const listener = groundContacts(J, system, new Set(grounds.map((g: JoltModule) => J.getPointer(g) as number)), bodies.map((b) => J.getPointer(b) as number), touching);
    const dt = 1 / task.stepHz;
    const q = new J.Quat(0, 0, 0, 1), v = new J.Vec3(0, 0, 0);
    const sims: SimBody[] = bodies.map((b) => bodyView(J, bi, b, v));
    let freed = false;
    LIVE.add(J);
    return {
      jolt,
      bodies: sims,
      motorGains: gains,
      groundModel: model,
      setMotorTargets(target: Float32Array): void {
        if (!gains) return;
        for (const j of joints) {
          const o = j.child * 3;
          if (j.hinge) { j.c.SetTargetAngle(target[o + 2]); continue; }
          // Constraint space (X vertical, Y lateral, Z forward) from the model's x, y, z targets.
          const r = quatFromRotationVector(target[o + 1], target[o + 2], target[o]);
          q.Set(r.x, r.y, r.z, r.w);
          j.c.SetTargetOrientationCS(q);
        }
      },
      touchesGround(part: number): boolean { return touching[part] === 1; },
      step(): void {
        // The listener marks the parts in contact during this step's narrow phase.
        touching.fill(0);
        jolt.Step(dt, 1);
      },
      free(): void {
        if (freed) return;
        freed = true;
        J.destroy(q); J.destroy(v);
        J.destroy(jolt);
        J.destroy(listener);
        LIVE.delete(J);
      },
    };
  } catch (e) {
    for (const o of temps) J.destroy(o);
    J.destroy(jolt);
    throw e;
  }
}

/**
 * Ground contacts as the contract reads them (an active contact within 1 cm): Jolt reports each
 * touching or speculative body pair to the listener in every step (added or persisted), with
 * the manifold's penetration depth (negative: a gap). Parts are told apart by body pointer.
 */
function groundContacts(J: JoltModule, system: JoltModule, groundPtrs: ReadonlySet<number>, partPtrs: number[], touching: Uint8Array): JoltModule {
  const part = new Map(partPtrs.map((p, i) => [p, i]));
  const listener = new J.ContactListenerJS();
  const seen = (b1: number, b2: number, manifold: number): void => {
    const other = groundPtrs.has(b1) ? b2 : groundPtrs.has(b2) ? b1 : -1;
    if (other < 0) return;
    const i = part.get(other);
    if (i !== undefined && J.wrapPointer(manifold, J.ContactManifold).mPenetrationDepth >= -0.01) touching[i] = 1;
  };
  listener.OnContactValidate = () => J.ValidateResult_AcceptAllContactsForThisBodyPair;
  listener.OnContactAdded = (b1: number, b2: number, m: number) => seen(b1, b2, m);
  listener.OnContactPersisted = (b1: number, b2: number, m: number) => seen(b1, b2, m);
  listener.OnContactRemoved = () => {};
  system.SetContactListener(listener);
  return listener;
}

/**
 * The ground's static bodies, as sim/ground.ts builds Rapier's: the box (half extents
 * arenaRadius + 10 and 0.5, its top face through the start), tilted about the start for a
 * slope; for bumps also a mesh of the heightfield's triangles (Rapier's split: the diagonal
 * from (row + 1, col) to (row, col + 1), as groundHeight reads it), in world coordinates.
 */
function buildJoltGround(J: JoltModule, bi: JoltModule, task: TaskConfig, m: GroundModel, t: <T>(o: T) => T): JoltModule[] {
  const half = task.arenaRadius + 10;
  const add = (shape: JoltModule, x: number, y: number, z: number, q: { x: number; y: number; z: number; w: number }): JoltModule => {
    const s = t(new J.BodyCreationSettings(shape, t(new J.RVec3(x, y, z)), t(new J.Quat(q.x, q.y, q.z, q.w)), J.EMotionType_Static, LAYER_STATIC));
    s.mFriction = task.groundFriction;
    s.mRestitution = 0;
    const body = bi.CreateBody(s);
    bi.AddBody(body.GetID(), J.EActivation_DontActivate);
    return body;
  };
  const box = new J.BoxShape(t(new J.Vec3(half, 0.5, half)), 0.05);
  if (m.kind === 'slope') {
    const nx = -m.sin * m.dx, ny = m.cos, nz = -m.sin * m.dz;
    return [add(box, m.sx - 0.5 * nx, -0.5 * ny, m.sz - 0.5 * nz, slopeQuaternion(m))];
  }
  const grounds = [add(box, task.start.x, -0.5, task.start.z, { x: 0, y: 0, z: 0, w: 1 })];
  if (m.kind !== 'bumps') return grounds;
  grounds.push(add(bumpsShape(J, m), 0, 0, 0, { x: 0, y: 0, z: 0, w: 1 }));
  return grounds;
}

/**
 * The bumps' mesh shapes built so far, per module instance, by ground model. Building one takes
 * 150-250 ms (as long as a 20 s episode) and ~1 MB of the build's fixed 32 MB, so every episode
 * on the same ground shares one; shapes are immutable, so sharing changes no result. The
 * shapes are held with AddRef; the oldest is released past MESH_CACHE.
 */
const MESHES = new WeakMap<object, Map<string, JoltModule>>();
const MESH_CACHE = 4;

function bumpsShape(J: JoltModule, m: Extract<GroundModel, { kind: 'bumps' }>): JoltModule {
  let cache = MESHES.get(J);
  if (!cache) MESHES.set(J, cache = new Map());
  const key = `${m.sx},${m.sz},${m.dx},${m.dz},${m.cols},${m.rows},${m.cell},${hashFloats(m.heights)}`;
  const hit = cache.get(key);
  if (hit) return hit;
  const temps: JoltModule[] = [];
  const own = <T>(o: T): T => { temps.push(o); return o; };
  try {
    const n = m.rows + 1;
    const vertices = own(new J.VertexList());
    vertices.reserve(n * (m.cols + 1));
    const f = own(new J.Float3(0, 0, 0));
    for (let c = 0; c <= m.cols; c++) {
      const along = c * m.cell - BUMPS_BEHIND;
      for (let r = 0; r <= m.rows; r++) {
        // Across the walk: +1 to the walker's left-hand side of (dx, dz) as groundHeight reads it.
        const across = r * m.cell - (m.rows * m.cell) / 2;
        f.x = m.sx + along * m.dx - across * m.dz;
        f.y = m.heights[r + c * n];
        f.z = m.sz + along * m.dz + across * m.dx;
        vertices.push_back(f);
      }
    }
    const triangles = own(new J.IndexedTriangleList());
    triangles.reserve(2 * m.rows * m.cols);
    // One triangle object per triangle: the build's set_mIdx needs emscripten's malloc, not exported.
    const push = (a: number, b: number, c: number): void => {
      const tri = new J.IndexedTriangle(a, b, c, 0);
      triangles.push_back(tri);
      J.destroy(tri);
    };
    for (let c = 0; c < m.cols; c++) {
      for (let r = 0; r < m.rows; r++) {
        const i00 = r + c * n, i10 = i00 + 1, i01 = i00 + n, i11 = i01 + 1;
        // Wound so that (v1 - v0) x (v2 - v0) points up: Jolt's front face.
        push(i00, i10, i01);
        push(i11, i01, i10);
      }
    }
    const settings = own(new J.MeshShapeSettings(vertices, triangles, own(new J.PhysicsMaterialList())));
    // A [Value] return: the glue's own static object, never destroyed here.
    const result = settings.Create();
    if (result.HasError()) throw new Error(`sim/jolt: the bumps' mesh was refused: ${result.GetError().c_str()}`);
    const shape = result.Get();
    shape.AddRef();
    if (cache.size >= MESH_CACHE) {
      const [oldest, old] = cache.entries().next().value as [string, JoltModule];
      old.Release();
      cache.delete(oldest);
    }
    cache.set(key, shape);
    return shape;
  } finally {
    for (const o of temps) J.destroy(o);
  }
}


const ROT_AXES = ['SixDOFConstraintSettings_EAxis_RotationX', 'SixDOFConstraintSettings_EAxis_RotationY', 'SixDOFConstraintSettings_EAxis_RotationZ'] as const;

function makeShape(J: JoltModule, s: Shape, t: <T>(o: T) => T): JoltModule {
  switch (s.kind) {
    case 'box': return new J.BoxShape(t(new J.Vec3(s.hx, s.hy, s.hz)), convexRadius(s));
    case 'capsule': return new J.CapsuleShape(s.halfHeight, s.radius);
    case 'ball': return new J.SphereShape(s.radius);
  }
}

/** The contract's SimBody over a Jolt body; `scratch` is one reused Vec3 for impulses. */
function bodyView(J: JoltModule, bi: JoltModule, b: JoltModule, scratch: JoltModule): SimBody {
  const v3 = (v: JoltModule): Vec3 => ({ x: v.GetX(), y: v.GetY(), z: v.GetZ() });
  return {
    translation: () => v3(b.GetPosition()),
    rotation: () => { const r = b.GetRotation(); return { x: r.GetX(), y: r.GetY(), z: r.GetZ(), w: r.GetW() }; },
    linvel: () => v3(b.GetLinearVelocity()),
    angvel: () => v3(b.GetAngularVelocity()),
    applyTorqueImpulse(imp: Vec3, wake: boolean): void {
      scratch.Set(imp.x, imp.y, imp.z);
      b.AddAngularImpulse(scratch);
      if (wake) bi.ActivateBody(b.GetID());
    },
    applyImpulse(imp: Vec3, wake: boolean): void {
      scratch.Set(imp.x, imp.y, imp.z);
      b.AddImpulse(scratch);
      if (wake) bi.ActivateBody(b.GetID());
    },
  };
}
