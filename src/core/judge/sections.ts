/**
 * The judge's sections that run many episodes (the push sweep, the held and the pushed stands),
 * each one function from a candidate and its run's task to its section of the report
 * (core/judge/report.ts). Engine-free: the episodes go through a JudgeSimulator the caller
 * provides (scripts/judge.ts and bench/evolve.ts: a worker pool), so episodes that do not
 * depend on one another run at once, and each section's logic is tested without threads.
 */
import type { GaitReport, GaitTrace } from '../fitness/gait-report.ts';
import { targetDirection } from '../fitness/gait-report.ts';
import type { Push } from '../scenario/pushes.ts';
import { ownTask } from '../scenario/judging.ts';
import type { TaskConfig } from '../task.ts';
import {
  bisectLargest,
  sweepDirections,
  sweepPhases,
  sweepPush,
  sweepSummary,
  SWEEP_DEFAULTS,
  type SweepDirection,
} from './push-sweep.ts';
import type { JudgePushCell, JudgePushSweep, JudgeStand, JudgeStandPushes } from './report.ts';
import {
  judgeHeld,
  judgePushedStand,
  standAnchor,
  standingMoment,
  STAND_PUSH_AFTER,
  STAND_PUSH_NEWTONS,
  STAND_PUSH_SECONDS,
  STAND_RADIUS,
  STAND_SEARCH_SECONDS,
} from './stands.ts';

/** One episode's outcome (what evaluate() returns, in part). */
export interface JudgedEpisode {
  gait: GaitReport;
}

/** One episode with its gait trace (evaluate(..., { record: true })). */
export interface RecordedEpisode extends JudgedEpisode {
  gaitTrace: GaitTrace;
}

export interface JudgeSimulator {
  episode(task: TaskConfig, genome: Float32Array): Promise<JudgedEpisode>;
  recorded(task: TaskConfig, genome: Float32Array): Promise<RecordedEpisode>;
}

/** Progress of a section: `done` of `total` units (cells, pushes). */
export type Progress = (done: number, total: number, what: string) => void;

/** Seconds rounded up to whole physics steps (a task's episodeSeconds must be). */
function wholeSteps(seconds: number, stepHz: number): number {
  return Math.ceil(seconds * stepHz - 1e-9) / stepHz;
}

/** Episode time rounded to the nearest physics step (a push starts on one). */
function onStep(seconds: number, stepHz: number): number {
  return Math.round(seconds * stepHz) / stepHz;
}

function pushedTask(base: TaskConfig, push: Push, after: number): TaskConfig {
  return ownTask(base, {
    episodeSeconds: Math.min(120, wholeSteps(push.at + after, base.stepHz)),
    pushes: [push],
  });
}

export interface SweepSettings {
  directions: number;
  phases: number;
  from: number;
  to: number;
  tolerance: number;
  seconds: number;
  surviveSeconds: number;
  settleSeconds: number;
}

/**
 * `--push-sweep`: the unpushed episode (recorded) gives the phases; then every cell's bisection
 * at once (the simulator queues their episodes). A cell whose unpushed episode is down before the
 * survival window ends is 0 N without an episode of its own.
 */
export async function pushSweep(
  sim: JudgeSimulator,
  genome: Float32Array,
  base: TaskConfig,
  s: SweepSettings = { ...SWEEP_DEFAULTS },
  progress?: Progress,
): Promise<JudgePushSweep> {
  const dir = targetDirection(ownTask(base, {}));
  const directions = sweepDirections(s.directions, dir.x, dir.z);
  // Long enough for the settling time, two cycles of slow steps and the survival window.
  const refSeconds = Math.min(120, wholeSteps(s.settleSeconds + 3 + s.surviveSeconds, base.stepHz));
  const ref = await sim.recorded(ownTask(base, { episodeSeconds: refSeconds }), genome);
  const found = sweepPhases(ref.gaitTrace, s.phases, s.settleSeconds);
  const phases = found.phases.map((p) => ({ fraction: p.fraction, at: onStep(p.at, base.stepHz) }));
  const refFall = ref.gait.fallSeconds;
  const total = directions.length * phases.length;
  let done = 0;
  const cell = async (d: SweepDirection, di: number, pi: number): Promise<JudgePushCell> => {
    const at = phases[pi].at;
    let out: JudgePushCell;
    if (refFall !== null && refFall < at + s.surviveSeconds + 1) {
      out = { direction: di, phase: pi, at, newtons: 0, fellAt: 0, episodes: 0 };
    } else {
      const b = await bisectLargest(
        async (n) =>
          (await sim.episode(pushedTask(base, sweepPush(d, at, n, s.seconds), s.surviveSeconds), genome)).gait.upright,
        s.from,
        s.to,
        s.tolerance,
      );
      out = { direction: di, phase: pi, at, newtons: b.newtons, fellAt: b.fellAt, episodes: b.episodes };
    }
    progress?.(++done, total, 'push-sweep cells');
    return out;
  };
  const cells = await Promise.all(directions.flatMap((d, di) => phases.map((_, pi) => cell(d, di, pi))));
  const sum = sweepSummary(cells, phases.length);
  return {
    part: 'pelvis',
    seconds: s.seconds,
    bracket: { from: s.from, to: s.to },
    toleranceNewtons: s.tolerance,
    surviveSeconds: s.surviveSeconds,
    directions: directions.map((d) => ({ degrees: d.degrees, x: d.x, z: d.z })),
    phases,
    unpushed: { seconds: refSeconds, fallSeconds: refFall },
    cycleSeconds: found.cycleSeconds,
    cells,
    ...sum,
  };
}

/** `--stand SECONDS`: the run's own task held that long. */
export async function heldStand(
  sim: JudgeSimulator,
  genome: Float32Array,
  base: TaskConfig,
  seconds: number,
): Promise<JudgeStand> {
  const task = ownTask(base, { episodeSeconds: wholeSteps(seconds, base.stepHz) });
  const anchor = standAnchor(task);
  const r = await sim.recorded(task, genome);
  const j = judgeHeld(r.gaitTrace, r.gait.upright, r.gait.fallSeconds, anchor);
  return {
    seconds: task.episodeSeconds,
    anchor: anchor.anchor,
    anchorAt: { x: anchor.x, z: anchor.z },
    radius: STAND_RADIUS,
    upright: r.gait.upright,
    fallSeconds: r.gait.fallSeconds,
    distance: j.distance,
    held: j.held,
  };
}

/** The unpushed episode whose standing moment the pushed stands start from. */
export function standSearchTask(base: TaskConfig): TaskConfig {
  return ownTask(base, { episodeSeconds: STAND_SEARCH_SECONDS });
}

/** One pushed stand: its direction, its push and its episode. */
export interface StandPushEpisode {
  direction: SweepDirection;
  push: Push;
  task: TaskConfig;
}

/**
 * The pushed stands after the unpushed episode's trace (standSearchTask): the push moment (the
 * first standing moment, on a physics step) and one episode per direction, pushed then and run
 * STAND_PUSH_AFTER seconds on; null when the episode never stands. The judge and the filmstrip
 * (`--stand-push`) take their episodes from here.
 */
export function standPushEpisodes(
  base: TaskConfig,
  ref: GaitTrace,
  directionCount = 8,
): { at: number; directions: SweepDirection[]; episodes: StandPushEpisode[] | null } {
  const task = standSearchTask(base);
  const dir = targetDirection(task);
  const directions = sweepDirections(directionCount, dir.x, dir.z);
  const moment = standingMoment(ref, standAnchor(task));
  if (moment === null) return { at: 0, directions, episodes: null };
  const at = onStep(moment, base.stepHz);
  const episodes = directions.map((d) => {
    const push = sweepPush(d, at, STAND_PUSH_NEWTONS, STAND_PUSH_SECONDS);
    return { direction: d, push, task: pushedTask(base, push, STAND_PUSH_AFTER) };
  });
  return { at, directions, episodes };
}

/**
 * `--stand-pushes`: the moment the unpushed episode stands, then one push from each direction
 * (all at once). Never standing: no push simulated, `pushes` empty, every direction failed, `at` 0.
 */
export async function pushedStands(
  sim: JudgeSimulator,
  genome: Float32Array,
  base: TaskConfig,
  directionCount = 8,
  progress?: Progress,
): Promise<JudgeStandPushes> {
  const ref = await sim.recorded(standSearchTask(base), genome);
  const plan = standPushEpisodes(base, ref.gaitTrace, directionCount);
  const base_ = {
    newtons: STAND_PUSH_NEWTONS,
    seconds: STAND_PUSH_SECONDS,
    afterSeconds: STAND_PUSH_AFTER,
  };
  // Never standing: nothing to push; every direction counts as failed.
  if (plan.episodes === null)
    return { ...base_, at: 0, stood: false, pushes: [], passed: 0, of: plan.directions.length };
  const at = plan.at;
  let done = 0;
  const pushes = await Promise.all(
    plan.episodes.map(async ({ direction: d, task }) => {
      const r = await sim.recorded(task, genome);
      const j = judgePushedStand(r.gaitTrace, at, r.gait.upright);
      progress?.(++done, plan.directions.length, 'pushed stands');
      return { degrees: d.degrees, upright: r.gait.upright, fallSeconds: r.gait.fallSeconds, ...j };
    }),
  );
  return { ...base_, at, stood: true, pushes, passed: pushes.filter((p) => p.pass).length, of: pushes.length };
}
