/**
 * The play worker's implementation (PlayWorkerApi): one LiveSession at a time. Kept apart from
 * the simulation pool's workers: a play session lives for minutes and answers every frame, which
 * would hold a pool worker away from an evolution.
 */
import { transfer } from 'comlink';
import type { TaskConfig } from '../core/task.ts';
import { LiveSession } from '../sim/live-session.ts';
import { loadEngine, type Engine } from '../sim/engines.ts';
import type { PlayFrame, PlayWorkerApi } from './play-api.ts';

/** Most steps one call simulates: a page that fell far behind catches up over several frames. */
export const MAX_STEPS_PER_CALL = 120;

export function createPlayService(): PlayWorkerApi {
  let session: LiveSession | null = null;
  let made: { engine: Engine; task: TaskConfig; genome: Float32Array; scenario: number } | null = null;
  const live = (): LiveSession => {
    if (!session) throw new Error('no play session: start() one first');
    return session;
  };
  return {
    async start(engine, task, genome, scenario) {
      const e = await loadEngine(engine);
      session?.free();
      session = null;
      session = new LiveSession(e, genome, task, scenario);
      made = { engine: e, task, genome: genome.slice(), scenario };
      return { engine: e.id };
    },
    async advance(steps) {
      const s = live();
      if (!(Number.isInteger(steps) && steps >= 0))
        throw new RangeError(`advance(${steps}): steps must be a whole number >= 0`);
      const t0 = performance.now();
      s.advance(Math.min(steps, MAX_STEPS_PER_CALL));
      const simMs = performance.now() - t0;
      const frame: PlayFrame = {
        pose: s.pose(),
        step: s.step,
        fallen: s.fallen(),
        zone: s.zoneIndex,
        simMs,
        pushes: s.acted.map((p) => ({ part: p.part, fx: p.fx, fy: p.fy, fz: p.fz })),
      };
      return transfer(frame, [frame.pose.buffer as ArrayBuffer]);
    },
    async push(part, force, seconds) {
      live().push(part, force, seconds);
    },
    async steer(target, speed) {
      live().steer(target, speed);
    },
    async reset() {
      if (!made) throw new Error('no play session: start() one first');
      session?.free();
      session = null;
      session = new LiveSession(made.engine, made.genome, made.task, made.scenario);
    },
    async stop() {
      session?.free();
      session = null;
      made = null;
    },
  };
}
