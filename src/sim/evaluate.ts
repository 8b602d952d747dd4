/**
 * evaluate(genome, task, engine): one episode (sim/episode.ts) in a fresh world of the engine build
 * it is given, returning the fitness, its terms, a hash of the trajectory and flags. A pure
 * function of (genome, task, engine build, app version): no clocks, no Math.random, fixed
 * creation order, fresh world, fixed step. A task with scenarios is one episode per scenario, as
 * its plan says (core/scenario/plan.ts).
 */
import { FRAME_FLOATS, isSampleStep, POSE_STRIDE, sampleInterval } from '../core/body/pose.ts';
import { episodeSteps, genomeLength, getEncoding } from '../core/control/encodings.ts';
import { emptyGaitReport, GAIT_EVERY, gaitReport, JUDGE_SECONDS } from '../core/fitness/gait-report.ts';
import type { GaitTrace } from '../core/fitness/gait-report.ts';
import { scoreTrace, termsNeed, type Sample, type Trace } from '../core/fitness/terms.ts';
import { Hasher } from '../core/util/hash.ts';
import { PART, PART_COUNT } from '../core/body/model.ts';
import type { TaskConfig } from '../core/task.ts';
import type { Engine, RagdollSim } from './engine.ts';
import { Episode } from './episode.ts';
import { GaitRecorder } from './gait-recorder.ts';
import { LabRecorder, watchTargets } from './lab-recorder.ts';
import { spawnPose, writePose } from './pose-writer.ts';
import { groundHeight, type GroundModel } from '../core/scenario/ground.ts';
import { scenarioPlan } from '../core/scenario/plan.ts';
import { combineScenarios, zeroTerms, type EvalFlags, type EvalResult } from './result.ts';
import { emptyGaitQuality, gaitQuality } from '../core/fitness/gait-quality.ts';

export type { EvalFlags, EvalResult, ScenarioResult } from './result.ts';

export interface EvalOptions {
  /** Record every body's pose after every step (and before the first). */
  record?: boolean;
  /** A task with scenarios: which one to record (default 0, the first). */
  scenario?: number;
  /**
   * With `record`: the recorded frames while the episode runs, in the order a replay plays them
   * (the episode's frames, then the judging second's after its last), each frame once: `from` is
   * the first frame's index in that order. Reads the recording only (the results are the same with
   * it or without); the final result is still the recording to trust (a consumer shows these early).
   */
  onFrames?: (from: number, frames: Float32Array) => void;
}

/** Steps between two onFrames calls: a tenth of a second at 60 Hz, so a replay fed by it starts at once. */
const FRAMES_EVERY = 6;

export { POSE_STRIDE, FRAME_FLOATS };

export interface EvalRecording extends EvalResult {
  /** Frames of FRAME_FLOATS floats: frame 0 is the spawn pose, frame k the pose after step k. */
  poses: Float32Array;
  /** The judging second after the episode (core/fitness/gait-report.ts): frame k is the pose k steps after the episode's end; empty when it ended early. */
  extraPoses: Float32Array;
  /** What the gait report was computed from (head, pelvis, feet, contacts at the control rate). */
  gaitTrace: GaitTrace;
  /** Motor encodings: PART_COUNT x 3 per frame of `poses`, the motor targets in force over the step after it (the gait lab's torques); null otherwise. */
  motorTargets?: Float32Array | null;
  /** Motor encodings: the joints' stiffness and damping (engine.ts motorGains); null otherwise. */
  motorGains?: Float64Array | null;
}

export function evaluate(
  genome: Float32Array,
  task: TaskConfig,
  engine: Engine,
  opts: EvalOptions & { record: true },
): EvalRecording;
export function evaluate(genome: Float32Array, task: TaskConfig, engine: Engine, opts?: EvalOptions): EvalResult;
export function evaluate(
  genome: Float32Array,
  task: TaskConfig,
  engine: Engine,
  opts: EvalOptions = {},
): EvalResult | EvalRecording {
  const expected = genomeLength(task);
  if (genome.length !== expected) {
    throw new RangeError(
      `genome has ${genome.length} floats; encoding "${task.encoding.name}" with this task needs ${expected}`,
    );
  }
  if (task.scenarios) return evaluateScenarios(genome, task, engine, opts);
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
          motorTargets: null,
          motorGains: null,
        }
      : failed;
  }
  // The motor targets, for the gait lab (sim/lab-recorder.ts): kept only when recorded or a term reads them.
  const controller = getEncoding(task.encoding.name).controller(genome, task);
  const watch = opts.record || termsNeed(task, 'gaitLab') ? watchTargets(controller) : null;
  const episode = new Episode(engine, task, watch?.controller ?? controller);
  try {
    return run(episode, task, opts, watch);
  } finally {
    episode.close();
  }
}

/**
 * A task with scenarios: one episode per scenario of its plan (the first, and the later ones if
 * it passes the gate), combined by combineScenarios. The recording (when asked) is the chosen
 * scenario's, simulated whether or not the plan needs it.
 */
function evaluateScenarios(
  genome: Float32Array,
  task: TaskConfig,
  engine: Engine,
  opts: EvalOptions,
): EvalResult | EvalRecording {
  const plan = scenarioPlan(task);
  const pick = opts.scenario ?? 0;
  plan.task(pick);
  const episodes: (EvalResult | undefined)[] = plan.tasks.map(() => undefined);
  let recording: EvalRecording | null = null;
  const one = (i: number): EvalResult =>
    opts.record && i === pick
      ? (recording = evaluate(genome, plan.tasks[i], engine, { record: true, onFrames: opts.onFrames }))
      : evaluate(genome, plan.tasks[i], engine);
  const first = (episodes[plan.first] = one(plan.first));
  for (const s of plan.later(first.fitness)) episodes[s] = one(s);
  if (opts.record && episodes[pick] === undefined) one(pick);
  const result = combineScenarios(task, episodes);
  const rec = recording as EvalRecording | null;
  return rec ? { ...rec, ...result, gait: rec.gait, quality: rec.quality } : result;
}

/** The episode's steps, scored: samples and the hash at the sample steps, the gait trace, poses when recording. */
function run(
  episode: Episode,
  task: TaskConfig,
  opts: EvalOptions,
  watch: ReturnType<typeof watchTargets> | null,
): EvalResult | EvalRecording {
  const sim = episode.sim;
  const steps = episodeSteps(task);
  const sampleEvery = sampleInterval(task);
  const hasher = new Hasher();
  const flags: EvalFlags = { nonFinite: false, outOfArena: false };
  const judgeSteps = Math.round(JUDGE_SECONDS * task.stepHz);
  const poses = opts.record ? new Float32Array((steps + 1) * FRAME_FLOATS) : null;
  const extra = opts.record ? new Float32Array((judgeSteps + 1) * FRAME_FLOATS) : null;

  // Foot contacts cost a narrow-phase query each; recorded only when a term needs them.
  const contacts = termsNeed(task, 'contacts');
  const samples: Sample[] = [];
  const initial = sample(sim, 0, contacts);
  if (poses) writePose(sim, poses, 0);
  // Frames handed to opts.onFrames so far (episode frames, then judged frames after the last one).
  let sent = 0;
  const flush = (played: number) => {
    if (!opts.onFrames || !poses || played <= sent) return;
    const from = sent;
    const src = from <= steps ? poses! : extra!;
    const at = from <= steps ? from : from - steps;
    const n = from <= steps ? Math.min(played, steps + 1) - from : played - from;
    opts.onFrames(from, src.slice(at * FRAME_FLOATS, (at + n) * FRAME_FLOATS));
    sent = from + n;
    if (sent < played) flush(played);
  };
  flush(1);
  // The gait report's trace: a frame every GAIT_EVERY steps, through the episode and the judging second.
  const gait = new GaitRecorder(task, steps, judgeSteps, sim.groundModel);
  gait.record(sim);
  const lab = termsNeed(task, 'gaitLab') ? new LabRecorder(task, steps, judgeSteps, sim.motorGains) : null;
  lab?.record(sim, null);
  const targets = opts.record && sim.motorGains ? new Float32Array((steps + 1) * PART_COUNT * 3) : null;
  const endOnFall = task.endOnFall;
  let done = 0,
    judged = 0;
  for (let s = 0; s < steps + judgeSteps; s++) {
    episode.step();
    const fell = (s + 1) % GAIT_EVERY === 0 && gait.record(sim);
    if (lab && (s + 1) % GAIT_EVERY === 0) lab.record(sim, watch!.current());
    const held = targets && s < steps ? watch!.current() : null;
    if (held) targets!.set(held, s * PART_COUNT * 3);
    if (s >= steps) {
      // The judging second: only the gait report looks at it; it ends at a fall.
      judged = s + 1 - steps;
      if (extra) writePose(sim, extra, judged);
      if (fell || !finiteState(sim)) {
        flush(steps + judged + 1);
        break;
      }
      if (judged % FRAMES_EVERY === 0) flush(steps + judged + 1);
      continue;
    }
    done = s + 1;
    if (poses) writePose(sim, poses, done);
    if (extra && done === steps) writePose(sim, extra, 0);
    // Early termination (task.endOnFall): the episode ends at the frame the head drops.
    const stop = fell && endOnFall;
    if (isSampleStep(done, steps, sampleEvery) || stop) {
      if (!checkAndHash(sim, task, hasher, flags, sim.groundModel)) break;
      samples.push(sample(sim, done, contacts));
    }
    if (stop) break;
    if (done % FRAMES_EVERY === 0) flush(done + 1);
  }

  const failed = flags.nonFinite || flags.outOfArena;
  const trace: Trace = { initial, samples, gait: lab ? { ...gait.trace(), lab: lab.frames() } : gait.trace() };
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
      motorTargets: targets && (done === steps ? targets : targets.slice(0, (done + 1) * PART_COUNT * 3)),
      motorGains: sim.motorGains,
    };
  return result;
}

function finiteState(rw: RagdollSim): boolean {
  for (const b of rw.bodies) {
    const p = b.translation();
    if (!Number.isFinite(p.x + p.y + p.z)) return false;
  }
  return true;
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
 * Hashed in place of a body's pose that is not finite: NaN's sign bit is not deterministic across
 * CPUs in WebAssembly, so hashing the floats themselves would make a blown-up episode's hash
 * differ from machine to machine.
 */
export const NON_FINITE_MARKER = 0x4e614e21;

/** Folds every body's pose into the hash; false (with a flag set) if the state is unusable. */
export function checkAndHash(
  rw: Pick<RagdollSim, 'bodies'>,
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

function sample(rw: RagdollSim, step: number, contacts: boolean): Sample {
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
