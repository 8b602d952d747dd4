/**
 * A live simulation for play mode: one balance-controller genome in its own world, stepped a few
 * control steps at a time with no end, pushed and steered as it goes. The world, the controller,
 * the sensors and the push impulses are evaluate()'s (sim/evaluate.ts): with nobody pushing or
 * steering, the poses are the episode's, bit for bit (tests/live-session.test.ts). What the user
 * does arrives at step boundaries only, so the physics itself stays the deterministic one.
 */
import { FRAME_FLOATS } from '../core/body/pose.ts';
import { createActionFrame, genomeLength, getEncoding, STEERABLE_ENCODINGS } from '../core/control/encodings.ts';
import { createSensors } from '../core/control/controller.ts';
import { BalanceController } from '../core/control/balance.ts';
import { PART, PART_COUNT, STANDING_HEAD_Y } from '../core/body/model.ts';
import { UPRIGHT_FRACTION } from '../core/fitness/gait-report.ts';
import { groundHeight } from '../core/scenario/ground.ts';
import { pushSteps, resolvePushes } from '../core/scenario/pushes.ts';
import { scenarioTasks } from '../core/scenario/scenarios.ts';
import type { TaskConfig } from '../core/task.ts';
import type { RagdollSim } from './engine.ts';
import { readSensors, writePose } from './evaluate.ts';
import { buildRagdoll } from './engines.ts';

/** A push acting now or later: [from, to) in physics steps, newtons in world axes. */
export interface LivePush {
  from: number;
  to: number;
  part: number;
  fx: number;
  fy: number;
  fz: number;
}

/** Longest push play mode accepts (s) and the strongest (N): beyond them the ragdoll only flies. */
export const MAX_PUSH_SECONDS = 2;
export const MAX_PUSH_NEWTONS = 3000;

export class LiveSession {
  readonly task: TaskConfig;
  private readonly rw: RagdollSim;
  private readonly controller: BalanceController;
  private readonly sensors = createSensors();
  private readonly frame = createActionFrame();
  private readonly scratch = { x: 0, y: 0, z: 0 };
  private readonly dt: number;
  /** Pushes not yet over (the task's own, then the user's), unordered. */
  private pushes: LivePush[];
  /** Physics steps simulated so far. */
  step = 0;
  private freed = false;

  /**
   * `task` may have scenarios: `scenario` picks the one to play (its ground, pushes, target).
   * Throws a one-line error for a genome of the wrong length or a controller play mode cannot drive.
   */
  constructor(genome: Float32Array, task: TaskConfig, scenario = 0) {
    const tasks = scenarioTasks(task);
    if (!(Number.isInteger(scenario) && scenario >= 0 && scenario < tasks.length))
      throw new RangeError(`scenario ${scenario} does not exist: the task has ${tasks.length} (0-${tasks.length - 1})`);
    const t = (this.task = tasks[scenario]);
    if (!getEncoding(t.encoding.name).steerable)
      throw new Error(
        `play mode needs the ${STEERABLE_ENCODINGS.join(' or ')} encoding (this task uses "${t.encoding.name}")`,
      );
    const n = genomeLength(t);
    if (genome.length !== n)
      throw new RangeError(`genome has ${genome.length} floats; encoding "${t.encoding.name}" needs ${n}`);
    for (let i = 0; i < genome.length; i++)
      if (!(genome[i] >= -1 && genome[i] <= 1))
        throw new RangeError(`genome value ${i} is ${genome[i]}: every gene must be a finite number in [-1, 1]`);
    const enc = getEncoding(t.encoding.name);
    this.controller = enc.controller(genome, t) as BalanceController;
    this.dt = 1 / t.stepHz;
    this.pushes = pushSteps(resolvePushes(t.pushes), t.stepHz);
    this.rw = buildRagdoll(t);
  }

  /** Pushes that acted during the last advance() (for the arrows on screen: a call may span a whole push). */
  acted: LivePush[] = [];

  /** Simulates `n` physics steps (pushes, then the controller, then the step: evaluate()'s order). */
  advance(n: number): void {
    this.alive();
    const first = this.step;
    this.acted = this.pushes.filter((p) => p.from < first + n && p.to > first);
    const { rw, controller, sensors, frame, dt } = this;
    const v = this.scratch,
      bodies = rw.bodies;
    for (let k = 0; k < n; k++) {
      const s = this.step;
      if (this.pushes.length > 0) {
        for (let i = this.pushes.length - 1; i >= 0; i--) {
          const p = this.pushes[i];
          if (s >= p.to) {
            this.pushes.splice(i, 1);
            continue;
          }
          if (s < p.from) continue;
          v.x = p.fx * dt;
          v.y = p.fy * dt;
          v.z = p.fz * dt;
          bodies[p.part].applyImpulse(v, true);
        }
      }
      if (s % controller.period === 0) {
        sensors.step = s;
        readSensors(rw, sensors);
        if (controller.control(sensors, frame)) rw.setMotorTargets(frame.target);
      }
      rw.step();
      this.step = s + 1;
    }
  }

  /**
   * A push of `force` newtons (world axes) on `part` for `seconds`, from the next step. Returns it.
   */
  push(part: number, force: { x: number; y: number; z: number }, seconds: number): LivePush {
    this.alive();
    if (!(Number.isInteger(part) && part >= 0 && part < PART_COUNT))
      throw new RangeError(`push part ${part} is not a part index (0-${PART_COUNT - 1})`);
    if (!(seconds > 0 && seconds <= MAX_PUSH_SECONDS))
      throw new RangeError(`push seconds ${seconds} must be in (0, ${MAX_PUSH_SECONDS}]`);
    for (const c of [force.x, force.y, force.z])
      if (!(Math.abs(c) <= MAX_PUSH_NEWTONS))
        throw new RangeError(`push force component ${c} N must be a number within ±${MAX_PUSH_NEWTONS} N`);
    const p: LivePush = {
      from: this.step,
      to: this.step + Math.max(1, Math.round(seconds * this.task.stepHz)),
      part,
      fx: force.x,
      fy: force.y,
      fz: force.z,
    };
    this.pushes.push(p);
    return p;
  }

  /** Pushes acting at the next step (for the arrows on screen). */
  activePushes(): LivePush[] {
    return this.pushes.filter((p) => this.step >= p.from && this.step < p.to);
  }

  /** A new flag (null: keep it) and target speed (null: unregulated; undefined: keep it): controller.steer. */
  steer(target: { x: number; z: number } | null, speed?: number | null): void {
    this.alive();
    if (target && !(Number.isFinite(target.x) && Number.isFinite(target.z)))
      throw new RangeError(`flag position (${target.x}, ${target.z}) must be finite`);
    if (speed !== undefined && speed !== null && !(speed >= 0 && speed <= 3))
      throw new RangeError(`target speed ${speed} m/s must be in [0, 3]`);
    this.controller.steer(target, speed);
  }

  /** The zone the controller heads for (a course's waypoints first). */
  get zoneIndex(): number {
    return this.controller.zoneIndex;
  }

  /** Every part's pose now (FRAME_FLOATS floats), into `out`. */
  pose(out: Float32Array = new Float32Array(FRAME_FLOATS)): Float32Array {
    this.alive();
    writePose(this.rw, out, 0);
    return out;
  }

  /** The head's height above the ground under it. */
  headHeight(): number {
    const h = this.rw.bodies[PART.head].translation();
    return h.y - groundHeight(this.rw.groundModel, h.x, h.z);
  }

  /** Whether the head is below the gait report's upright line (a fall). */
  fallen(): boolean {
    return this.headHeight() < UPRIGHT_FRACTION * STANDING_HEAD_Y;
  }

  /** Releases the engine memory; the session is unusable after. */
  free(): void {
    if (this.freed) return;
    this.freed = true;
    this.rw.free();
  }

  private alive(): void {
    if (this.freed) throw new Error('this play session was freed');
  }
}
