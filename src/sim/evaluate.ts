/**
 * evaluate(genome, task): one episode in a fresh world, returning the fitness, its terms, a hash
 * of the trajectory and flags. A pure function of (genome, task, engine build, app version):
 * no clocks, no Math.random, fixed creation order, fresh world, fixed step.
 */
import { FRAME_FLOATS, isSampleStep, POSE_STRIDE, sampleInterval } from '../core/body/pose.ts';
import { createActionFrame, episodeSteps, genomeLength, getEncoding } from '../core/control/encodings.ts';
import { createSensors, type Sensors } from '../core/control/controller.ts';
import {
  targetDirection,
  CONTACT_L,
  CONTACT_R,
  emptyGaitReport,
  GAIT_EVERY,
  GAIT_FRAME,
  gaitReport,
  GF,
  JUDGE_SECONDS,
  UPRIGHT_FRACTION,
  type GaitReport,
  type GaitTrace,
} from '../core/fitness/gait-report.ts';
import { scoreTrace, termsNeed, type Sample, type TermValues, type Trace } from '../core/fitness/terms.ts';
import { Hasher } from '../core/util/hash.ts';
import { PART, PART_COUNT, PARTS, partMass, STANDING_HEAD_Y, totalMass } from '../core/body/model.ts';
import type { TaskConfig } from '../core/task.ts';
import { SPAWN_LIFT } from './world.ts';
import { buildRagdoll } from './engines.ts';
// The engine contract: evaluate() reads and drives the ragdoll only through it.
import type { RagdollSim as RagdollWorld } from './engine.ts';
import { groundHeight, type GroundModel } from '../core/scenario/ground.ts';
import { pushSteps, resolvePushes } from '../core/scenario/pushes.ts';
import { passesGate, scenarioTasks } from '../core/scenario/scenarios.ts';
import { combineScenarios, zeroTerms, type EvalFlags, type EvalResult } from './result.ts';
import { POSTURE_FRAME, writePosture } from '../core/body/posture.ts';
import { emptyGaitQuality, gaitQuality, type GaitQuality } from '../core/fitness/gait-quality.ts';

export type { EvalFlags, EvalResult, ScenarioResult } from './result.ts';

export interface EvalOptions {
  /** Record every body's pose after every step (and before the first). */
  record?: boolean;
  /** A task with scenarios: which one to record (default 0, the first). */
  scenario?: number;
}

export { POSE_STRIDE, FRAME_FLOATS };

export interface EvalRecording extends EvalResult {
  /** Frames of FRAME_FLOATS floats: frame 0 is the spawn pose, frame k the pose after step k. */
  poses: Float32Array;
  /** The judging second after the episode (core/fitness/gait-report.ts): frame k is the pose k steps after the episode's end; empty when it ended early. */
  extraPoses: Float32Array;
  /** What the gait report was computed from (head, pelvis, feet, contacts at the control rate). */
  gaitTrace: GaitTrace;
}

export function evaluate(genome: Float32Array, task: TaskConfig, opts: { record: true }): EvalRecording;
export function evaluate(genome: Float32Array, task: TaskConfig, opts?: EvalOptions): EvalResult;
export function evaluate(genome: Float32Array, task: TaskConfig, opts: EvalOptions = {}): EvalResult | EvalRecording {
  const expected = genomeLength(task);
  if (genome.length !== expected) {
    throw new RangeError(
      `genome has ${genome.length} floats; encoding "${task.encoding.name}" with this task needs ${expected}`,
    );
  }
  if (task.scenarios) return evaluateScenarios(genome, task, opts);
  if (!genomeInRange(genome)) {
    const failed: EvalResult = {
      fitness: 0,
      terms: zeroTerms(task),
      steps: 0,
      stateHash: new Hasher().word(0).hex(),
      flags: { nonFinite: true, outOfArena: false },
      gait: emptyGaitReport(),
      quality: emptyGaitQuality(),
    };
    return opts.record
      ? {
          ...failed,
          poses: spawnPose(task),
          extraPoses: new Float32Array(0),
          gaitTrace: new GaitRecorder(task, 0, 0).trace(),
        }
      : failed;
  }
  const rw = buildRagdoll(task);
  try {
    return run(rw, genome, task, opts);
  } finally {
    rw.free();
  }
}

/**
 * A task with scenarios: one episode per scenario (after the first, only if it passes the gate),
 * combined by combineScenarios. The recording (when asked) is the chosen scenario's.
 */
function evaluateScenarios(genome: Float32Array, task: TaskConfig, opts: EvalOptions): EvalResult | EvalRecording {
  const tasks = scenarioTasks(task);
  const pick = opts.scenario ?? 0;
  if (!(Number.isInteger(pick) && pick >= 0 && pick < tasks.length))
    throw new RangeError(`scenario ${pick} does not exist: the task has ${tasks.length} (0-${tasks.length - 1})`);
  const episodes: (EvalResult | undefined)[] = [];
  let recording: EvalRecording | null = null;
  for (let i = 0; i < tasks.length; i++) {
    if (opts.record && i === pick) episodes.push((recording = evaluate(genome, tasks[i], { record: true })));
    else if (i === 0 || passesGate(task, episodes[0]!.fitness)) episodes.push(evaluate(genome, tasks[i]));
    else episodes.push(undefined);
  }
  const result = combineScenarios(task, episodes);
  return recording ? { ...recording, ...result, gait: recording.gait, quality: recording.quality } : result;
}

function run(rw: RagdollWorld, genome: Float32Array, task: TaskConfig, opts: EvalOptions): EvalResult | EvalRecording {
  const enc = getEncoding(task.encoding.name);
  const frame = createActionFrame();
  const steps = episodeSteps(task);
  const dt = 1 / task.stepHz;
  const sampleEvery = sampleInterval(task);
  const { bodies } = rw;
  const hasher = new Hasher();
  const flags: EvalFlags = { nonFinite: false, outOfArena: false };
  const poses = opts.record ? new Float32Array((steps + 1) * FRAME_FLOATS) : null;
  const extra = opts.record ? new Float32Array((Math.round(JUDGE_SECONDS * task.stepHz) + 1) * FRAME_FLOATS) : null;
  // One scratch vector for every impulse call: the wrapper copies it into WASM memory.
  const v = { x: 0, y: 0, z: 0 };

  // Foot contacts cost a narrow-phase query each; recorded only when a term needs them.
  const contacts = termsNeed(task, 'contacts');
  const samples: Sample[] = [];
  const initial = sample(rw, 0, contacts);
  if (poses) writePose(rw, poses, 0);

  const controller = enc.controller(genome, task);
  const sensors = createSensors();
  const gains = rw.motorGains;
  const net = new Float64Array(PART_COUNT * 3);
  const reaction = task.encoding.torqueReaction;
  // The gait report's trace: a frame every GAIT_EVERY steps, through the episode and the judging second.
  const judgeSteps = Math.round(JUDGE_SECONDS * task.stepHz);
  const gait = new GaitRecorder(task, steps, judgeSteps, rw.groundModel);
  gait.record(rw);
  const endOnFall = task.endOnFall;
  // Pushes (core/scenario/pushes.ts), in start order; `live` are those acting this step.
  const pushes = pushSteps(resolvePushes(task.pushes), task.stepHz);
  let nextPush = 0;
  const live: typeof pushes = [];
  let done = 0,
    judged = 0;
  for (let s = 0; s < steps + judgeSteps; s++) {
    if (pushes.length > 0) {
      while (nextPush < pushes.length && pushes[nextPush].from <= s) live.push(pushes[nextPush++]);
      for (let k = live.length - 1; k >= 0; k--) {
        const p = live[k];
        if (s >= p.to) {
          live.splice(k, 1);
          continue;
        }
        v.x = p.fx * dt;
        v.y = p.fy * dt;
        v.z = p.fz * dt;
        bodies[p.part].applyImpulse(v, true);
      }
    }
    if (s % controller.period === 0) {
      sensors.step = s;
      if (controller.closedLoop) readSensors(rw, sensors);
      if (controller.control(sensors, frame)) {
        if (gains) rw.setMotorTargets(frame.target);
        else netTorques(frame.torque, reaction, net);
      }
    }
    if (!enc.usesMotors) {
      for (let i = 0; i < PART_COUNT; i++) {
        const o = i * 3;
        const b = bodies[i];
        // Impulses (torque * dt) rather than addTorque: they act for this step only, no reset calls.
        v.x = net[o] * dt;
        v.y = net[o + 1] * dt;
        v.z = net[o + 2] * dt;
        b.applyTorqueImpulse(v, true);
        if (enc.usesForces) {
          const push = frame.pushOff[i] > 0 && rw.touchesGround(i) ? frame.pushOff[i] : 0;
          v.x = frame.force[o] * dt;
          v.y = (frame.force[o + 1] + push) * dt;
          v.z = frame.force[o + 2] * dt;
          b.applyImpulse(v, true);
        }
      }
    }
    rw.step();
    const fell = (s + 1) % GAIT_EVERY === 0 && gait.record(rw);
    if (s >= steps) {
      // The judging second: only the gait report looks at it; it ends at a fall.
      judged = s + 1 - steps;
      if (extra) writePose(rw, extra, judged);
      if (fell || !finiteState(rw)) break;
      continue;
    }
    done = s + 1;
    if (poses) writePose(rw, poses, done);
    if (extra && done === steps) writePose(rw, extra, 0);
    // Early termination (task.endOnFall): the episode ends at the frame the head drops.
    const stop = fell && endOnFall;
    if (isSampleStep(done, steps, sampleEvery) || stop) {
      if (!checkAndHash(rw, task, hasher, flags, rw.groundModel)) break;
      samples.push(sample(rw, done, contacts));
    }
    if (stop) break;
  }

  const failed = flags.nonFinite || flags.outOfArena;
  const trace: Trace = { initial, samples, gait: gait.trace() };
  const scored = failed ? { fitness: 0, terms: zeroTerms(task) } : scoreTrace(trace, task);
  const report = failed ? emptyGaitReport() : gaitReport(trace.gait!);
  const quality = failed ? emptyGaitQuality() : gaitQuality(trace.gait!);
  const result: EvalResult = {
    fitness: scored.fitness,
    terms: scored.terms,
    steps: done,
    stateHash: hasher.word(done).hex(),
    flags,
    gait: report,
    quality,
  };
  if (poses)
    return {
      ...result,
      poses: done === steps ? poses : poses.slice(0, (done + 1) * FRAME_FLOATS),
      extraPoses: done === steps ? extra!.slice(0, (judged + 1) * FRAME_FLOATS) : new Float32Array(0),
      gaitTrace: trace.gait!,
    };
  return result;
}

/** Records the gait trace (core/fitness/gait-report.ts): head, pelvis, feet and foot contacts per frame. */
class GaitRecorder {
  private readonly frames: Float64Array;
  private readonly contacts: Uint8Array;
  private readonly posture: Float64Array;
  private readonly quats = new Float64Array(20);
  private n = 0;
  private readonly low = UPRIGHT_FRACTION * STANDING_HEAD_Y;
  private readonly episodeFrames: number;
  private readonly dirX: number;
  private readonly dirZ: number;

  constructor(
    private readonly task: TaskConfig,
    steps: number,
    judgeSteps: number,
    private readonly ground: GroundModel = { kind: 'flat' },
  ) {
    this.episodeFrames = Math.floor(steps / GAIT_EVERY) + 1;
    const total = Math.floor((steps + judgeSteps) / GAIT_EVERY) + 1;
    this.frames = new Float64Array(total * GAIT_FRAME);
    this.contacts = new Uint8Array(total);
    this.posture = new Float64Array(total * POSTURE_FRAME);
    const dir = targetDirection(task);
    this.dirX = dir.x;
    this.dirZ = dir.z;
  }

  /** Adds a frame; true when the head is below the upright line (a fall). */
  record(rw: RagdollWorld): boolean {
    const b = rw.bodies,
      o = this.n * GAIT_FRAME,
      a = this.frames;
    const h = b[PART.head].translation(),
      p = b[PART.pelvis].translation(),
      l = b[PART.footL].translation(),
      r = b[PART.footR].translation();
    // The head's height above the ground under it (flat ground: its y exactly).
    a[o + GF.headY] = this.ground.kind === 'flat' ? h.y : h.y - groundHeight(this.ground, h.x, h.z);
    a[o + GF.pelvisX] = p.x;
    a[o + GF.pelvisZ] = p.z;
    a[o + GF.footLX] = l.x;
    a[o + GF.footLZ] = l.z;
    a[o + GF.footRX] = r.x;
    a[o + GF.footRZ] = r.z;
    this.contacts[this.n] =
      (rw.touchesGround(PART.footL) ? CONTACT_L : 0) | (rw.touchesGround(PART.footR) ? CONTACT_R : 0);
    const q = this.quats;
    for (let k = 0; k < POSTURE_PARTS.length; k++) {
      const r = b[POSTURE_PARTS[k]].rotation();
      q[k * 4] = r.x;
      q[k * 4 + 1] = r.y;
      q[k * 4 + 2] = r.z;
      q[k * 4 + 3] = r.w;
    }
    writePosture(q, this.dirX, this.dirZ, this.posture, this.n * POSTURE_FRAME);
    this.n++;
    return a[o + GF.headY] < this.low;
  }

  trace(): GaitTrace {
    return {
      stepHz: this.task.stepHz,
      every: GAIT_EVERY,
      episodeFrames: this.episodeFrames,
      frames: this.frames.subarray(0, this.n * GAIT_FRAME),
      contacts: this.contacts.subarray(0, this.n),
      dirX: this.dirX,
      dirZ: this.dirZ,
      posture: this.posture.subarray(0, this.n * POSTURE_FRAME),
    };
  }
}

/** The parts writePosture reads (core/body/posture.ts), in its order. */
const POSTURE_PARTS = [PART.chest, PART.thighL, PART.shinL, PART.thighR, PART.shinR];

function finiteState(rw: RagdollWorld): boolean {
  for (const b of rw.bodies) {
    const p = b.translation();
    if (!Number.isFinite(p.x + p.y + p.z)) return false;
  }
  return true;
}

/** One frame: every part at its spawn position, unrotated (what buildWorld creates). */
function spawnPose(task: TaskConfig): Float32Array {
  const out = new Float32Array(FRAME_FLOATS);
  for (let i = 0; i < PART_COUNT; i++) {
    const c = PARTS[i].center,
      o = i * POSE_STRIDE;
    out[o] = c[0] + task.start.x;
    out[o + 1] = c[1] + SPAWN_LIFT;
    out[o + 2] = c[2] + task.start.z;
    out[o + 6] = 1;
  }
  return out;
}

function genomeInRange(g: Float32Array): boolean {
  for (let i = 0; i < g.length; i++) {
    const x = g[i];
    // Written so that NaN fails too.
    if (!(x >= -1 && x <= 1)) return false;
  }
  return true;
}

/**
 * Torque on each part: its own and, with reaction on, minus its children's, so a torque that
 * turns a part turns its parent the other way, as a muscle across the joint would.
 */
function netTorques(torque: Float32Array, reaction: boolean, net: Float64Array): void {
  net.fill(0);
  for (let i = 0; i < PART_COUNT; i++) {
    const o = i * 3,
      p = PARTS[i].parent;
    net[o] += torque[o];
    net[o + 1] += torque[o + 1];
    net[o + 2] += torque[o + 2];
    if (reaction && p >= 0) {
      net[p * 3] -= torque[o];
      net[p * 3 + 1] -= torque[o + 1];
      net[p * 3 + 2] -= torque[o + 2];
    }
  }
}

/** Every sensor a controller may read (core/control/controller.ts), straight from the engine. */
export function readSensors(rw: RagdollWorld, out: Sensors): void {
  let mx = 0,
    my = 0,
    mz = 0,
    vx = 0,
    vy = 0,
    vz = 0;
  for (let i = 0; i < PART_COUNT; i++) {
    const b = rw.bodies[i],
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
  out.contactL = rw.touchesGround(PART.footL);
  out.contactR = rw.touchesGround(PART.footR);
}

/** Part masses (kg), in model order. */
const PART_MASS = Float64Array.from(PARTS, (_, i) => partMass(i));
const MASS = totalMass();

/**
 * Hashed in place of a body's pose that is not finite: NaN's sign bit is not deterministic across
 * CPUs in WebAssembly, so hashing the floats themselves would make a blown-up episode's hash
 * differ from machine to machine.
 */
export const NON_FINITE_MARKER = 0x4e614e21;

/** Folds every body's pose into the hash; false (with a flag set) if the state is unusable. */
export function checkAndHash(
  rw: Pick<RagdollWorld, 'bodies'>,
  task: TaskConfig,
  h: Hasher,
  flags: EvalFlags,
  ground: GroundModel = { kind: 'flat' },
): boolean {
  const r2 = task.arenaRadius * task.arenaRadius;
  for (const b of rw.bodies) {
    const p = b.translation(),
      q = b.rotation();
    if (!Number.isFinite(p.x + p.y + p.z + q.x + q.y + q.z + q.w)) {
      h.word(NON_FINITE_MARKER);
      flags.nonFinite = true;
      return false;
    }
    h.f32bits(p.x).f32bits(p.y).f32bits(p.z).f32bits(q.x).f32bits(q.y).f32bits(q.z).f32bits(q.w);
    const dx = p.x - task.start.x,
      dz = p.z - task.start.z;
    // Below the ground under it (flat: y itself) by more than a metre: through the floor.
    const y = ground.kind === 'flat' ? p.y : p.y - groundHeight(ground, p.x, p.z);
    if (dx * dx + dz * dz > r2 || y < -1 || y > task.arenaRadius) {
      flags.outOfArena = true;
      return false;
    }
  }
  return true;
}

function sample(rw: RagdollWorld, step: number, contacts: boolean): Sample {
  const at = (i: number): [number, number, number] => {
    const p = rw.bodies[i].translation();
    return [p.x, p.y, p.z];
  };
  return {
    step,
    pelvis: at(PART.pelvis),
    head: at(PART.head),
    footL: at(PART.footL),
    footR: at(PART.footR),
    contactL: contacts && rw.touchesGround(PART.footL),
    contactR: contacts && rw.touchesGround(PART.footR),
  };
}

export function writePose(rw: RagdollWorld, out: Float32Array, frame: number): void {
  let o = frame * FRAME_FLOATS;
  for (const b of rw.bodies) {
    const p = b.translation(),
      q = b.rotation();
    out[o++] = p.x;
    out[o++] = p.y;
    out[o++] = p.z;
    out[o++] = q.x;
    out[o++] = q.y;
    out[o++] = q.z;
    out[o++] = q.w;
  }
}
