/**
 * What `npm run filmstrip` draws a candidate under, and the caption that says so, pure (no
 * engine): the run's own episode (a scenario of it), the judge's pushed walking episode of a push
 * seed or its flat, uphill or bumps episode (core/scenario/judging.ts: judgeEpisodes, the very
 * tasks `npm run judge` scores), or the
 * judge's pushed stand from one direction (core/judge/sections.ts: standPushEpisodes, after the
 * unpushed episode's trace, as `--stand-pushes` runs it), each optionally longer or shorter.
 */
import { targetDirection, type GaitTrace } from '../fitness/gait-report.ts';
import { directionName } from '../judge/push-sweep.ts';
import { standPushEpisodes } from '../judge/sections.ts';
import { STAND_PUSH_AFTER, STAND_PUSH_NEWTONS, STAND_PUSH_SECONDS } from '../judge/stands.ts';
import { judgeEpisodes, judgePushes } from '../scenario/judging.ts';
import { scenarioPlan } from '../scenario/plan.ts';
import { resolvePushes, type Push } from '../scenario/pushes.ts';
import { parseTask, type TaskConfig } from '../task.ts';
import { ArgvError } from '../util/argv.ts';
import { atan2 } from '../util/exact-math.ts';
import type { FilmstripArgs, JudgedKind } from './args.ts';

/** One episode to draw: a plain task (no scenarios) and what it is, in words. */
export interface FilmEpisode {
  task: TaskConfig;
  /** What the episode is (the caption's first part). */
  what: string;
  /** Its pushes, in time order (drawn ones drawn). */
  pushes: Push[];
}

/** Seconds rounded up to whole physics steps (a task's episodeSeconds must be). */
function wholeSteps(seconds: number, stepHz: number): number {
  return Math.ceil(seconds * stepHz - 1e-9) / stepHz;
}

/** Seconds for people: at most two decimals (an episode of whole steps at 60 Hz is 16.266666... s). */
function secs(x: number): string {
  return String(Number(x.toFixed(2)));
}

/** The episode `--seconds` long instead, said in its caption; refused when it would end before a push. */
function lengthened(e: FilmEpisode, seconds: number | null): FilmEpisode {
  if (seconds === null) return e;
  const s = wholeSteps(seconds, e.task.stepHz);
  const last = e.pushes[e.pushes.length - 1];
  if (last && last.at >= s)
    throw new ArgvError(`--seconds ${seconds}: the episode would end before its push at ${last.at.toFixed(2)} s`);
  return {
    ...e,
    task: parseTask({ ...e.task, episodeSeconds: s }),
    what: `${e.what}, run ${secs(s)} s instead of ${secs(e.task.episodeSeconds)} s`,
  };
}

/** A push's direction against the walking direction, as the judge names it (nearest 45 degrees). */
export function pushDirection(p: Push, dir: { x: number; z: number }): string {
  const fwd = p.force.x * dir.x + p.force.z * dir.z,
    left = p.force.x * dir.z - p.force.z * dir.x;
  const deg = (((atan2(left, fwd) * 180) / Math.PI + 360) % 360) + 0;
  return directionName((Math.round(deg / 45) % 8) * 45);
}

/** The run's own episode: its scenario `k` (a task without scenarios: itself). */
export function ownEpisode(task: TaskConfig, scenario: number | null, seconds: number | null): FilmEpisode {
  const plan = scenarioPlan(task);
  const k = scenario ?? 0;
  if (k >= plan.tasks.length)
    throw new ArgvError(
      `--scenario ${k}: the run's task has ${plan.tasks.length === 1 ? 'no scenarios' : `scenarios 0-${plan.tasks.length - 1}`}`,
    );
  const t = plan.tasks[k];
  const name = plan.names[k] ? `scenario ${k} "${plan.names[k]}" of ${plan.tasks.length}` : 'the task';
  return lengthened(
    { task: t, what: `the run's own episode (${name}), ${secs(t.episodeSeconds)} s`, pushes: resolvePushes(t.pushes) },
    seconds,
  );
}

/** The judge's pushed walking episode of a push seed (`npm run judge -- --push-seeds seed`). */
export function judgedPushEpisode(task: TaskConfig, seed: number, seconds: number | null): FilmEpisode {
  const e = judgeEpisodes(task, [seed]).find((x) => x.kind === 'pushed')!;
  const d = judgePushes(seed);
  return lengthened(
    {
      task: e.task,
      what: `the judge's pushed episode of push seed ${seed}: ${d.count} pushes of ${d.newtons} N x ${d.seconds} s to the pelvis in ${d.from}-${d.to} s, flat, ${secs(e.task.episodeSeconds)} s`,
      pushes: resolvePushes(e.task.pushes),
    },
    seconds,
  );
}

/** The judge's unpushed episode of a kind (flat, uphill, bumps of a heights seed). */
export function judgedEpisode(
  task: TaskConfig,
  kind: JudgedKind,
  bumpSeed: number,
  seconds: number | null,
): FilmEpisode {
  const e = judgeEpisodes(task, [], bumpSeed).find((x) => x.kind === kind)!;
  return lengthened(
    {
      task: e.task,
      what: `the judge's ${e.name} episode (the target 100 m ahead, ending at a fall), ${secs(e.task.episodeSeconds)} s`,
      pushes: [],
    },
    seconds,
  );
}

/**
 * The judge's pushed stand from `degrees`, after the unpushed stand's trace (standSearchTask's
 * episode, recorded); refused when that episode never stands (the judge fails every direction then).
 */
export function judgedStandPush(
  task: TaskConfig,
  ref: GaitTrace,
  degrees: number,
  seconds: number | null,
): FilmEpisode {
  const plan = standPushEpisodes(task, ref);
  if (plan.episodes === null)
    throw new ArgvError(
      `--stand-push ${directionName(degrees)}: the unpushed episode never stands (both feet down for 1 s near its anchor), so the judge pushes nothing`,
    );
  const e = plan.episodes.find((x) => x.direction.degrees === degrees)!;
  return lengthened(
    {
      task: e.task,
      what: `the judge's pushed stand: ${STAND_PUSH_NEWTONS} N x ${STAND_PUSH_SECONDS} s to the pelvis toward ${directionName(degrees)} (${degrees}°) at ${plan.at.toFixed(2)} s, once it stands, judged ${STAND_PUSH_AFTER} s after, ${secs(e.task.episodeSeconds)} s`,
      pushes: [e.push],
    },
    seconds,
  );
}

/** The episode the arguments ask for; a pushed stand needs the unpushed stand's trace (`standTrace`). */
export function filmEpisode(
  task: TaskConfig,
  a: Pick<FilmstripArgs, 'pushSeed' | 'judged' | 'bumpSeed' | 'standPush' | 'scenario' | 'seconds'>,
  standTrace?: GaitTrace,
): FilmEpisode {
  if (a.pushSeed !== null) return judgedPushEpisode(task, a.pushSeed, a.seconds);
  if (a.judged !== null) return judgedEpisode(task, a.judged, a.bumpSeed, a.seconds);
  if (a.standPush !== null) {
    if (!standTrace) throw new RangeError('a pushed stand needs the unpushed stand episode first');
    return judgedStandPush(task, standTrace, a.standPush, a.seconds);
  }
  return ownEpisode(task, a.scenario, a.seconds);
}

/** The pushes in words: when and which way, against the episode's walking direction. */
export function pushesText(e: FilmEpisode): string {
  if (!e.pushes.length) return 'no pushes';
  const dir = targetDirection(e.task);
  const n = e.pushes.length;
  return `${n} push${n === 1 ? '' : 'es'} (red) at ${e.pushes.map((p) => `${p.at.toFixed(1)} s ${pushDirection(p, dir)}`).join(', ')}`;
}
