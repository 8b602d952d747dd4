// The page's evolution controller, run in Node against a real worker_threads pool: recording
// poses for the live view (1x-8x) must not change a single result, and Max (no recording) must
// give the same run too. Also pins how elites are placed in the view and how Stop ends a run.
import { afterAll, describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { runEvolution } from '../src/core/search/driver.ts';
import { newRunFile, type RunFile } from '../src/core/runfile/runfile.ts';
import {
  EvolveController,
  stripPoses,
  type ControllerEvents,
  type RunSinks,
  type Speed,
} from '../src/app/model/evolve-controller.ts';
import { FRAME_FLOATS, evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import { driverEvaluate } from '../src/workers/evaluator.ts';
import { randomGenome, episodeSteps } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';

let engine: Engine;

const pool = createNodePool(1);
afterAll(() => pool.close());

const config = resolveRunConfig({ task: { episodeSeconds: 1 }, ga: { population: 5, generations: 3, elitism: 2 } });
const SEED = 9;

/** Runs the controller to the end; a timer stands in for animation frames. */
async function runController(
  speed: Speed,
  onDone?: (c: EvolveController, gen: number) => void,
  sinks: RunSinks | null = null,
  log: string[] = [],
  onEvent?: (c: EvolveController) => void,
): Promise<{ run: RunFile; how: string; shownElites: boolean[][]; shownFitness: (number | null)[][] }> {
  let finish!: (v: { run: RunFile; how: string }) => void;
  const finished = new Promise<{ run: RunFile; how: string }>((r) => {
    finish = r;
  });
  const shownElites: boolean[][] = [];
  const shownFitness: (number | null)[][] = [];
  let controller!: EvolveController;
  const events: ControllerEvents = {
    state() {},
    generationStart() {},
    progress() {
      onEvent?.(controller);
    },
    evaluated() {},
    generationDone(record) {
      onEvent?.(controller);
      log.push(`done ${record.index}`);
      if (controller.shown.kind === 'generation') {
        shownElites.push(controller.shown.elite.slice());
        shownFitness.push(controller.shown.fitness.slice());
      }
      onDone?.(controller, record.index);
    },
    finished(run, how, message) {
      onEvent?.(controller);
      log.push(`finished ${how}`);
      if (how === 'error') throw new Error(message);
      finish({ run: run!, how });
    },
  };
  controller = new EvolveController({ pool: async () => pool, sinks, events });
  controller.setSpeed(speed);
  const frames = setInterval(() => controller.playback.advance(0.05), 2);
  try {
    await controller.start(config, SEED, 1);
    const out = await finished;
    return { ...out, shownElites, shownFitness };
  } finally {
    clearInterval(frames);
  }
}

describe('live evolution controller', () => {
  it('recording poses does not change the physics: same result with and without', async () => {
    engine = await loadEngine();
    // The whole episode, fall or not (the reach preset ends an episode at a fall): every step recorded.
    const task = { ...config.task, endOnFall: false };
    for (let k = 0; k < 3; k++) {
      const g = randomGenome(task, Rng.from(k, 'app-recording'));
      const plain = evaluate(g, task, engine);
      const rec = evaluate(g, task, engine, { record: true });
      expect(stripPoses(rec)).toEqual(stripPoses(plain));
      expect(Object.is(rec.fitness, plain.fitness)).toBe(true);
      expect(rec.poses.length).toBe((rec.steps + 1) * FRAME_FLOATS);
      expect(rec.steps).toBe(episodeSteps(task));
    }
  });

  it('paced (recorded, played back) and Max (unrecorded) runs equal a plain runEvolution, bit for bit', async () => {
    const reference = newRunFile(config, SEED, { engine: 'x', createdAt: 'y' });
    await runEvolution({ run: reference, evaluate: driverEvaluate(pool) });

    const paced = await runController(8);
    const max = await runController('max');
    for (const got of [paced, max]) {
      expect(got.how).toBe('complete');
      expect(got.run.status).toBe('complete');
      expect(got.run.generations.map((g) => g.fitness)).toEqual(reference.generations.map((g) => g.fitness));
      expect(got.run.generations.map((g) => g.stateHash)).toEqual(reference.generations.map((g) => g.stateHash));
      expect(got.run.generations.map((g) => g.genomeHash)).toEqual(reference.generations.map((g) => g.genomeHash));
      expect(got.run.best).toEqual(reference.best);
    }
    // The paced view showed every candidate; elites were the first slots with their known fitness.
    expect(paced.shownElites).toEqual([
      [false, false, false, false, false],
      [true, true, false, false, false],
      [true, true, false, false, false],
    ]);
    paced.shownFitness.forEach((f, g) => expect(f).toEqual(reference.generations[g].fitness));
  });

  it('Stop cancels the run between or within generations and keeps what was completed', async () => {
    let stopped = -1;
    const got = await runController(8, (c, gen) => {
      if (gen === 0) {
        stopped = gen;
        c.stop();
      }
    });
    expect(stopped).toBe(0);
    expect(got.how).toBe('stopped');
    expect(got.run.status).toBe('stopped');
    expect(got.run.generations).toHaveLength(1);
  });

  it('reports a generation only once it is saved, and saves how the run ended before saying so', async () => {
    const log: string[] = [];
    /** A store that takes a while to write: the page must not run ahead of it. */
    const slow = () => new Promise((r) => setTimeout(r, 20));
    const sink: RunSinks = (resumeId) => ({
      async begin(run) {
        log.push(`begin ${run.generations.length} ${resumeId}`);
      },
      async generation(record) {
        await slow();
        log.push(`saved ${record.index}`);
      },
      async end(run) {
        await slow();
        log.push(`end ${run.status} ${run.stopReason} ${run.generations.length}`);
      },
    });
    const stopped = await runController(
      8,
      (c, gen) => {
        if (gen === 1) c.stop();
      },
      sink,
      log,
    );
    expect(stopped.how).toBe('stopped');
    expect(log).toEqual([
      'begin 0 null',
      'saved 0',
      'done 0',
      'saved 1',
      'done 1',
      'end stopped aborted 2',
      'finished stopped',
    ]);

    log.length = 0;
    const complete = await runController('max', undefined, sink, log);
    expect(complete.how).toBe('complete');
    expect(log).toEqual([
      'begin 0 null',
      'saved 0',
      'done 0',
      'saved 1',
      'done 1',
      'saved 2',
      'done 2',
      'end complete generations 3',
      'finished complete',
    ]);
  });

  it('gives what it shows a new version with every change, and lets the page only read it', async () => {
    for (const speed of [8, 'max'] as const) {
      /** What the view draws from, as it was at each event: the object, its version and a copy of its contents. */
      const seen: { shown: object; version: number; content: string }[] = [];
      await runController(speed, undefined, null, [], (c) => {
        const s = c.shown;
        seen.push({ shown: s, version: s.version, content: JSON.stringify({ ...s, task: null, version: 0 }) });
      });
      expect(seen.length).toBeGreaterThan(5);
      for (let i = 1; i < seen.length; i++) {
        const [a, b] = [seen[i - 1], seen[i]];
        // Versions never go back, and anything the view would draw differently comes with a new one.
        expect(b.version).toBeGreaterThanOrEqual(a.version);
        if (b.shown !== a.shown || b.content !== a.content)
          expect(b.version, `event ${i} at speed ${speed}`).toBeGreaterThan(a.version);
      }
      expect(new Set(seen.map((e) => e.content)).size).toBeGreaterThan(1);
    }
    const c = new EvolveController({
      pool: async () => pool,
      sinks: null,
      events: { state() {}, generationStart() {}, progress() {}, evaluated() {}, generationDone() {}, finished() {} },
    });
    // Getters without setters: the compiler refuses an assignment, and so does the running code.
    expect(() => {
      // @ts-expect-error the run state is the controller's: the page reads it
      c.state = 'running';
    }).toThrow(TypeError);
    expect(() => {
      // @ts-expect-error the run is the controller's
      c.run = null;
    }).toThrow(TypeError);
    expect(() => {
      // @ts-expect-error what is shown changes only inside the controller, with its version
      c.shown = c.shown;
    }).toThrow(TypeError);
    expect(() => {
      // @ts-expect-error the page says the tab is hidden through setHidden
      c.hidden = true;
    }).toThrow(TypeError);
    expect(c.state).toBe('idle');
  });
});
