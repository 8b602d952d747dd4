/**
 * A live simulation for play mode: one balance-controller genome in its own world, stepped a few
 * control steps at a time with no end, pushed and steered as it goes. It is an Episode
 * (sim/episode.ts), the one evaluate() scores: with nobody pushing or steering, the poses are the
 * episode's, bit for bit (tests/live-session.test.ts). What the user does arrives at step
 * boundaries only, so the physics itself stays the deterministic one.
 */
import { FRAME_FLOATS } from '../core/body/pose.ts';
import { genomeLength, getEncoding, STEERABLE_ENCODINGS } from '../core/control/encodings.ts';
import type { BalanceController } from '../core/control/balance.ts';
import { PART, PART_COUNT, STANDING_HEAD_Y } from '../core/body/model.ts';
import { UPRIGHT_FRACTION } from '../core/fitness/gait-report.ts';
import { groundHeight } from '../core/scenario/ground.ts';
import { scenarioPlan } from '../core/scenario/plan.ts';
import type { TaskConfig } from '../core/task.ts';
import type { Engine } from './engine.ts';
import { Episode, type EpisodePush } from './episode.ts';
import { writePose } from './pose-writer.ts';

/** A push acting now or later: [from, to) in physics steps, newtons in world axes. */
export type LivePush = EpisodePush;

/** Longest push play mode accepts (s) and the strongest (N): beyond them the ragdoll only flies. */
export const MAX_PUSH_SECONDS = 2;
export const MAX_PUSH_NEWTONS = 3000;

export class LiveSession {
  readonly task: TaskConfig;
  private readonly episode: Episode;
  private readonly controller: BalanceController;

  /**
   * `task` may have scenarios: `scenario` picks the one to play (its ground, pushes, target).
   * Throws a one-line error for a genome of the wrong length or a controller play mode cannot drive.
   */
  constructor(engine: Engine, genome: Float32Array, task: TaskConfig, scenario = 0) {
    const t = (this.task = scenarioPlan(task).task(scenario));
    const enc = getEncoding(t.encoding.name);
    if (!enc.steerable)
      throw new Error(
        `play mode needs the ${STEERABLE_ENCODINGS.join(' or ')} encoding (this task uses "${t.encoding.name}")`,
      );
    const n = genomeLength(t);
    if (genome.length !== n)
      throw new RangeError(`genome has ${genome.length} floats; encoding "${t.encoding.name}" needs ${n}`);
    for (let i = 0; i < genome.length; i++)
      if (!(genome[i] >= -1 && genome[i] <= 1))
        throw new RangeError(`genome value ${i} is ${genome[i]}: every gene must be a finite number in [-1, 1]`);
    this.controller = enc.controller(genome, t) as BalanceController;
    this.episode = new Episode(engine, t, this.controller);
  }

  /** Physics steps simulated so far. */
  get step(): number {
    return this.episode.steps;
  }

  /** Pushes that acted during the last advance() (for the arrows on screen: a call may span a whole push). */
  acted: LivePush[] = [];

  /** Simulates `n` physics steps (the Episode's: pushes, then the controller, then the step). */
  advance(n: number): void {
    this.alive();
    const first = this.episode.steps;
    this.acted = this.episode.pushesActing(first, first + n);
    for (let k = 0; k < n; k++) this.episode.step();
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
    const from = this.episode.steps;
    const p: LivePush = {
      from,
      to: from + Math.max(1, Math.round(seconds * this.task.stepHz)),
      part,
      fx: force.x,
      fy: force.y,
      fz: force.z,
    };
    this.episode.addPush(p);
    return p;
  }

  /** Pushes acting at the next step (for the arrows on screen). */
  activePushes(): LivePush[] {
    const s = this.episode.steps;
    return this.episode.pushesActing(s, s + 1);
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
    writePose(this.episode.sim, out, 0);
    return out;
  }

  /** The head's height above the ground under it. */
  headHeight(): number {
    const sim = this.episode.sim;
    const h = sim.bodies[PART.head].translation();
    return h.y - groundHeight(sim.groundModel, h.x, h.z);
  }

  /** Whether the head is below the gait report's upright line (a fall). */
  fallen(): boolean {
    return this.headHeight() < UPRIGHT_FRACTION * STANDING_HEAD_Y;
  }

  /** Releases the engine memory; the session is unusable after. */
  free(): void {
    this.episode.close();
  }

  private alive(): void {
    if (this.episode.isClosed) throw new Error('this play session was freed');
  }
}
