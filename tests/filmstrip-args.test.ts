/**
 * `npm run filmstrip`'s command line and conditions, without a process: the flags read by the
 * reader the judge uses (core/util/argv.ts), each problem refused in one line naming the flag,
 * and the episodes it draws taken from the judge's own code: the pushed walk of a push seed is
 * the task `npm run judge` scores, the pushed stand from a direction the task the judge's
 * `--stand-pushes` simulates for it (tests/filmstrip-cli.test.ts draws them through a process).
 */
import { describe, expect, it } from 'vitest';
import { parseFilmstripArgs } from '../src/core/filmstrip/args.ts';
import { filmEpisode, pushDirection, pushesText } from '../src/core/filmstrip/conditions.ts';
import { CONTACT_L, CONTACT_R, GAIT_FRAME, GF, type GaitTrace } from '../src/core/fitness/gait-report.ts';
import { parseJudgeArgs } from '../src/core/judge/args.ts';
import { pushedStands, standSearchTask, type JudgeSimulator } from '../src/core/judge/sections.ts';
import { judgeEpisodes, judgePushes } from '../src/core/scenario/judging.ts';
import { resolvePushes } from '../src/core/scenario/pushes.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { ArgvError } from '../src/core/util/argv.ts';

const parse = (...argv: string[]) => parseFilmstripArgs(argv);
const none = { pushSeed: null, judged: null, bumpSeed: 7, standPush: null, scenario: null, seconds: null };

describe('parseFilmstripArgs', () => {
  it("defaults: the run's best, its own first episode, a pose every 0.5 s", () => {
    expect(parse('run.json', 'out.png')).toEqual({
      file: 'run.json',
      out: 'out.png',
      generation: null,
      candidate: null,
      every: 0.5,
      ...none,
      spread: 0,
      help: false,
    });
  });

  it('reads every flag, with a space or an equals sign; directions by name or degrees', () => {
    expect(
      parse(
        'r.json',
        'o.png',
        '--generation=3',
        '--candidate',
        '5',
        '--every',
        '1',
        '--push-seed',
        '201',
        '--seconds',
        '40',
        '--spread=0.5',
      ),
    ).toMatchObject({ generation: 3, candidate: 5, every: 1, pushSeed: 201, seconds: 40, spread: 0.5 });
    expect(parse('r.json', 'o.png', '--stand-push', 'fwd-left').standPush).toBe(45);
    expect(parse('r.json', 'o.png', '--stand-push', '270').standPush).toBe(270);
    expect(parse('r.json', 'o.png', '--scenario', '2').scenario).toBe(2);
    expect(parse('r.json', 'o.png', '--judged', 'bumps', '--bump-seed', '9')).toMatchObject({
      judged: 'bumps',
      bumpSeed: 9,
    });
  });

  it('--help and -h ask for the usage (exit 0), anywhere on the line; the judge reads them the same way', () => {
    expect(parse('--help').help).toBe(true);
    expect(parse('r.json', '-h').help).toBe(true);
    expect(parseJudgeArgs(['--help'], 2).help).toBe(true);
    expect(parseJudgeArgs(['r.json'], 2).help).toBe(false);
  });

  const refused: [string[], string][] = [
    [[], 'no run file given (see --help)'],
    [['r.json'], 'no out.png given (see --help)'],
    [['r.json', 'o.png', 'x'], 'unexpected argument "x" (a run file and an out.png only)'],
    [['r.json', 'o.png', '--bogus'], 'unknown flag "--bogus" (see --help)'],
    [['r.json', 'o.png', '--every'], '--every needs a value'],
    [['r.json', 'o.png', '--every', '--seconds', '3'], '--every needs a value'],
    [['r.json', 'o.png', '--every', 'x'], '--every "x": a number from 0.05 to 10'],
    [['r.json', 'o.png', '--every', '0'], '--every "0": a number from 0.05 to 10'],
    [['r.json', 'o.png', '--push-seed', '1.5'], '--push-seed "1.5": a whole number from 0 to 2147483648'],
    [['r.json', 'o.png', '--push-seed', '-1'], '--push-seed "-1": a whole number from 0'],
    [['r.json', 'o.png', '--seconds', '200'], '--seconds "200": a number from 0.25 to 120'],
    [['r.json', 'o.png', '--stand-push', 'up'], '--stand-push "up": one of forward, fwd-left, left'],
    [['r.json', 'o.png', '--stand-push', '30'], '--stand-push "30": one of'],
    [['r.json', 'o.png', '--spread', '-1'], '--spread "-1": a number from 0 to 5'],
    [['r.json', 'o.png', '--every', '1', '--every', '2'], '--every given twice'],
    [['r.json', 'o.png', '--generation', '1'], '--generation needs --candidate'],
    [['r.json', 'o.png', '--push-seed', '1', '--stand-push', 'left'], '--push-seed and --stand-push: one episode'],
    [['r.json', 'o.png', '--judged', 'flat', '--scenario', '1'], '--judged and --scenario: one episode'],
    [['r.json', 'o.png', '--judged', 'hills'], '--judged "hills": one of flat, uphill, bumps'],
    [['r.json', 'o.png', '--judged', 'flat', '--bump-seed', '3'], '--bump-seed: only with --judged bumps'],
  ];
  it.each(refused)('refuses %j: %s (one line)', (argv, message) => {
    expect(() => parseFilmstripArgs(argv)).toThrow(ArgvError);
    expect(() => parseFilmstripArgs(argv)).toThrow(message);
    try {
      parseFilmstripArgs(argv);
    } catch (e) {
      expect((e as Error).message).not.toContain('\n');
    }
  });
});

const walkTask = (): TaskConfig => resolveTask({ preset: 'robust-walk' });

describe('the episodes drawn are the judge’s', () => {
  it("--push-seed: the judge's pushed episode of that seed, to the field; --seconds lengthens it, pushes kept", () => {
    const base = walkTask();
    const judged = judgeEpisodes(base, [201]).find((e) => e.kind === 'pushed')!.task;
    const e = filmEpisode(base, { ...none, pushSeed: 201 });
    expect(e.task).toEqual(judged);
    expect(e.pushes).toEqual(resolvePushes(judgePushes(201)));
    expect(e.pushes).toHaveLength(4);
    expect(e.what).toContain('push seed 201: 4 pushes of 250 N x 0.2 s to the pelvis in 3-27 s, flat, 30 s');
    const longer = filmEpisode(base, { ...none, pushSeed: 201, seconds: 40 });
    expect(longer.task).toEqual({ ...judged, episodeSeconds: 40 });
    expect(longer.pushes).toEqual(e.pushes);
    expect(longer.what).toContain('run 40 s instead of 30 s');
    const last = e.pushes[3].at;
    expect(() => filmEpisode(base, { ...none, pushSeed: 201, seconds: Math.floor(last) })).toThrow(
      `--seconds ${Math.floor(last)}: the episode would end before its push at ${last.toFixed(2)} s`,
    );
    // The caption names each push's time and direction against the walk (+x here).
    expect(pushesText(e)).toBe(
      `4 pushes (red) at ${e.pushes.map((p) => `${p.at.toFixed(1)} s ${pushDirection(p, { x: 1, z: 0 })}`).join(', ')}`,
    );
  });

  it("--judged: the judge's flat, uphill and bumps episodes (its bumps seed or another), to the field", () => {
    const base = walkTask();
    for (const [kind, seed] of [
      ['flat', 7],
      ['uphill', 7],
      ['bumps', 7],
      ['bumps', 9],
    ] as const) {
      const judged = judgeEpisodes(base, [], seed).find((e) => e.kind === kind)!;
      const e = filmEpisode(base, { ...none, judged: kind, bumpSeed: seed });
      expect(e.task).toEqual(judged.task);
      expect(e.pushes).toEqual([]);
      expect(e.what).toContain(`the judge's ${judged.name} episode`);
    }
    expect(filmEpisode(base, { ...none, judged: 'bumps', bumpSeed: 9 }).task.ground).toMatchObject({ seed: 9 });
  });

  it("no flag: the run's own first scenario; --scenario k its k-th; one it does not have refused", () => {
    const base = walkTask();
    expect(filmEpisode(base, none).task.episodeSeconds).toBe(base.episodeSeconds);
    const k = base.scenarios!.length - 1;
    const e = filmEpisode(base, { ...none, scenario: k });
    expect(e.what).toContain(`scenario ${k} "${base.scenarios![k].name}" of ${k + 1}`);
    expect(e.task.scenarios).toBeUndefined();
    expect(() => filmEpisode(base, { ...none, scenario: k + 1 })).toThrow(
      `--scenario ${k + 1}: the run's task has scenarios 0-${k}`,
    );
  });

  it('the names of push directions: forward is +x on a walk along +x, left is -z', () => {
    const p = (x: number, z: number) => ({ at: 1, part: 'pelvis' as const, force: { x, y: 0, z }, seconds: 0.2 });
    expect(pushDirection(p(250, 0), { x: 1, z: 0 })).toBe('forward');
    expect(pushDirection(p(0, -250), { x: 1, z: 0 })).toBe('left');
    expect(pushDirection(p(-100, 100), { x: 1, z: 0 })).toBe('back-right');
    expect(pushDirection(p(0, 250), { x: 0, z: 1 })).toBe('forward');
  });

  /** A trace of a ragdoll standing at (x, z) with both feet down from the start, `seconds` long. */
  function standingTrace(task: TaskConfig, seconds: number): GaitTrace {
    const n = Math.round(seconds * task.stepHz) + 1;
    const frames = new Float64Array(n * GAIT_FRAME);
    for (let f = 0; f < n; f++) {
      frames[f * GAIT_FRAME + GF.headY] = 1.6;
      frames[f * GAIT_FRAME + GF.pelvisX] = task.target.x;
      frames[f * GAIT_FRAME + GF.pelvisZ] = task.target.z;
    }
    return {
      stepHz: task.stepHz,
      every: 1,
      episodeFrames: n,
      frames,
      contacts: new Uint8Array(n).fill(CONTACT_L | CONTACT_R),
      dirX: 1,
      dirZ: 0,
    };
  }

  it("--stand-push: the episode the judge's --stand-pushes simulates for that direction, to the field", async () => {
    const base = resolveTask({ preset: 'reach' });
    const ref = standingTrace(standSearchTask(base), 30);
    const seen: TaskConfig[] = [];
    const sim: JudgeSimulator = {
      episode: () => Promise.reject(new Error('not used')),
      recorded: async (task) => {
        seen.push(task);
        return {
          gait: { distance: 0, upright: true, fallSeconds: null, steps: 0, flight: 0, seconds: 1 },
          gaitTrace: ref,
        };
      },
    };
    const stands = await pushedStands(sim, new Float32Array(0), base, 8);
    expect(stands.stood).toBe(true);
    expect(seen[0]).toEqual(standSearchTask(base));
    stands.pushes.forEach((p, k) => {
      const e = filmEpisode(base, { ...none, standPush: p.degrees }, ref);
      expect(e.task).toEqual(seen[k + 1]);
      expect(e.pushes).toEqual(seen[k + 1].pushes);
      expect(e.what).toContain(`at ${stands.at.toFixed(2)} s, once it stands`);
    });
    expect(() => filmEpisode(base, { ...none, standPush: 0 })).toThrow(RangeError);
    const fallen = { ...ref, frames: ref.frames.map((v, i) => (i % GAIT_FRAME === GF.headY ? 0.2 : v)) };
    expect(() => filmEpisode(base, { ...none, standPush: 90 }, fallen)).toThrow(
      '--stand-push left: the unpushed episode never stands',
    );
  });
});
