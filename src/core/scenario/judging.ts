/**
 * The robust-walking targets (issue 17) as episodes and a verdict, shared by `npm run judge` and
 * `npm run bench:evolve`: a candidate is judged on plain one-episode tasks it was not scored on
 * (its run's task with the scenarios removed, the target 100 m straight ahead so that it is never
 * reached, episodes ending at a fall):
 *   flat    30 s on flat ground (+ the judging second): upright, speed >= 0.9 m/s, >= 40 steps,
 *           < 10 % flight, mean torso pitch within 10 degrees;
 *   pushed  30 s with 4 pushes of 250 N for 0.2 s to the pelvis, from directions and at times
 *           (3-27 s) drawn from each push seed: upright;
 *   uphill  20 s up a 5 degree slope: upright;
 *   bumps   20 s over 3 cm bumps (a heights seed of the judge's, not the preset's): upright.
 */
import type { GaitReport } from '../fitness/gait-report.ts';
import type { GaitQuality } from '../fitness/gait-quality.ts';
import { parseTask, type TaskConfig } from '../task.ts';
import type { PushDraw } from './pushes.ts';

/** Push seeds judged by default: never used by a preset's scenarios (those use 1-3). */
export const JUDGE_PUSH_SEEDS: readonly number[] = [101, 102, 103];
/** Heights seed of the judged bumps (the robust-walk preset trains on seed 1). */
export const JUDGE_BUMP_SEED = 7;

export type JudgeKind = 'flat' | 'pushed' | 'uphill' | 'bumps';

export interface JudgeEpisode {
  name: string;
  kind: JudgeKind;
  task: TaskConfig;
}

/** The run's task as one plain episode, the target far ahead along the start's +x. */
export function judgeTask(base: TaskConfig, over: Partial<TaskConfig>): TaskConfig {
  const { scenarios: _s, aggregate: _a, scenarioGate: _g, waypoints: _w, pushes: _p, ground: _gr, ...rest } = base;
  const enc = { ...rest.encoding };
  // Standing needs a flag nearby; walking on for ever does not.
  delete enc.standRadius;
  return parseTask({
    ...rest,
    encoding: enc,
    endOnFall: true,
    target: { x: base.start.x + 100, z: base.start.z, radius: 0.5 },
    fitness: { terms: [{ term: 'robustWalk', weight: 1, speed: 1.2, torsoDegrees: 10 }] },
    ...over,
  });
}

/**
 * The run's own task as one plain episode (its target, flags, stand radius and fitness kept; its
 * scenarios, pushes and ground removed; episodes ending at a fall): the stands and the push
 * sweep judge what the candidate was made to do, on flat ground, with only the judge's pushes.
 */
export function ownTask(base: TaskConfig, over: Partial<TaskConfig>): TaskConfig {
  const { scenarios: _s, aggregate: _a, scenarioGate: _g, pushes: _p, ground: _gr, ...rest } = base;
  return parseTask({ ...rest, endOnFall: true, ...over });
}

/** The judged pushes of one seed: 4 x 250 N for 0.2 s to the pelvis between 3 and 27 s. */
export function judgePushes(seed: number): PushDraw {
  return { seed, count: 4, newtons: 250, seconds: 0.2, parts: ['pelvis'], from: 3, to: 27 };
}

/** Every judged episode, in order: flat, one pushed per push seed, uphill, bumps. */
export function judgeEpisodes(
  base: TaskConfig,
  pushSeeds: readonly number[] = JUDGE_PUSH_SEEDS,
  bumpSeed = JUDGE_BUMP_SEED,
): JudgeEpisode[] {
  for (const s of pushSeeds)
    if (!Number.isInteger(s) || s < 0) throw new RangeError(`push seed ${s}: a whole number >= 0`);
  return [
    { name: 'flat', kind: 'flat', task: judgeTask(base, { episodeSeconds: 30 }) },
    ...pushSeeds.map((seed): JudgeEpisode => ({
      name: `pushed (seed ${seed})`,
      kind: 'pushed',
      task: judgeTask(base, { episodeSeconds: 30, pushes: judgePushes(seed) }),
    })),
    {
      name: 'uphill 5°',
      kind: 'uphill',
      task: judgeTask(base, { episodeSeconds: 20, ground: { kind: 'slope', degrees: 5 } }),
    },
    {
      name: `bumps 3 cm (seed ${bumpSeed})`,
      kind: 'bumps',
      task: judgeTask(base, {
        episodeSeconds: 20,
        ground: { kind: 'bumps', amplitude: 0.03, wavelength: 0.8, seed: bumpSeed },
      }),
    },
  ];
}

/** What an episode misses of its targets (empty: it passes). */
export function judgeProblems(kind: JudgeKind, gait: GaitReport, q: GaitQuality): string[] {
  const problems: string[] = [];
  if (!gait.upright) problems.push(`fell at ${(gait.fallSeconds ?? gait.seconds).toFixed(1)} s`);
  if (kind === 'flat') {
    if (q.speed < 0.9) problems.push(`speed ${q.speed.toFixed(2)} < 0.9 m/s`);
    if (gait.steps < 40) problems.push(`${gait.steps} < 40 steps`);
    if (gait.flight >= 0.1) problems.push(`flight ${(gait.flight * 100).toFixed(1)} % >= 10 %`);
    if (Math.abs(q.torsoPitchMean) > 10) problems.push(`torso ${q.torsoPitchMean.toFixed(1)}° > 10°`);
  }
  return problems;
}
