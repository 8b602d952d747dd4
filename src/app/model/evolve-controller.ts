/**
 * Runs an evolution in the page and decides what the scene shows. No DOM and no Three.js here:
 * the page (mount-page.ts) renders `shown` through `playback` every frame and listens to the events;
 * what it reads (state, run, shown) is read-only to it.
 *
 * The GA loop is the shared `runEvolution` driver; only the evaluator differs with the speed:
 * - 1x / 2x / 4x / 8x: every shown candidate is simulated with its poses recorded (each in its
 *   own world, so they overlap at the start zone without ever touching). The search runs ahead at
 *   full speed: the view never paces it. It plays one generation at real time x speed; when that
 *   playback ends it plays the newest generation whose recordings are all in (skipping older
 *   ones), or joins the one being evaluated, whose recordings then stream in as they arrive
 *   (the first generation is watched that way).
 * - Max: the pool evaluates without recording, as fast as it can; after each generation only
 *   its best candidate is recorded (one extra episode, ahead of queued work) and looped in the
 *   scene. Rendering never waits on, nor holds up, the simulations.
 * Recording only copies poses out of the world after each step; the physics, and so every
 * fitness, is the same either way (pinned by tests/app-controller.test.ts and the e2e
 * determinism test against the CLI).
 */

import type { RunConfig } from '../../core/search/config.ts';
import { runEvolution } from '../../core/search/driver.ts';
import { eliteIndices } from '../../core/search/ga/elitism.ts';
import type { Candidate, CandidateResult, GenerationRecord } from '../../core/search/types.ts';
import { newRunFile, rebuildGeneration, type RunFile } from '../../core/runfile/runfile.ts';
import { prepareResume, type RunSink } from '../../core/runfile/lifecycle.ts';
import { checkKeptSources } from '../../core/runfile/resume-check.ts';
import type { TaskConfig } from '../../core/task.ts';
import { recordOne, type Evaluator } from '../../workers/evaluator.ts';
import { Lineage } from './lineage.ts';
import { evaluatePaced, stripPoses, type Previous } from './paced-evaluation.ts';
import { RunView } from './run-view.ts';
import { MAX_SHOWN, type ControllerEvents, type RunSinks, type RunState, type Shown, type Speed } from './run-types.ts';
import { errorText } from '../../core/util/error-text.ts';

// The page imports these from here (the controller's own vocabulary), wherever they are defined.
export {
  MAX_SHOWN,
  SPEEDS,
  type ControllerEvents,
  type RunSinks,
  type RunState,
  type Shown,
  type Speed,
} from './run-types.ts';
export { stripPoses } from './paced-evaluation.ts';

/** What a run needs once the workers are up and their engine build is known. */
interface Launch {
  run: RunFile;
  /** The stored run it continues (null: a new run). */
  storeId: string | null;
  prev: Previous | null;
}

interface Deferred {
  promise: Promise<void>;
  resolve(): void;
}
function deferred(): Deferred {
  let resolve!: () => void;
  const promise = new Promise<void>((r) => {
    resolve = r;
  });
  return { promise, resolve };
}

function isAbort(e: unknown): boolean {
  return e instanceof Error && e.name === 'AbortError';
}

export class EvolveController {
  /** Which candidate continues which from generation to generation (the view's selection follows it). */
  readonly lineage = new Lineage();
  /** What the scene shows, and when it moves on (run-view.ts). */
  private readonly view: RunView;
  private stateValue: RunState = 'idle';
  private runValue: RunFile | null = null;
  /** When the page is hidden nobody watches: paced generations do not wait for their playback. */
  private hiddenValue = false;
  private speedValue: Speed = 2;
  private pool: Evaluator | null = null;
  private abort: AbortController | null = null;
  private pauseGate: Deferred | null = null;
  /** The last completed generation. */
  private prev: Previous | null = null;

  constructor(
    private readonly deps: {
      /** A pool with `workers` workers (the page may reuse or replace its current one). */
      pool(workers: number): Promise<Evaluator>;
      sinks: RunSinks | null;
      events: ControllerEvents;
      maxShown?: number;
    },
  ) {
    this.view = new RunView({
      speed: () => this.speedValue,
      state: () => this.stateValue,
      record: (task, genome) => {
        const pool = this.pool;
        return pool ? recordOne(pool, task, genome, { engine: this.run?.engine }).then((r) => r.poses) : null;
      },
    });
  }

  /** The playback the page draws `shown` through every frame. */
  get playback(): RunView['playback'] {
    return this.view.playback;
  }
  get speed(): Speed {
    return this.speedValue;
  }
  get busy(): boolean {
    return this.stateValue !== 'idle';
  }
  get state(): RunState {
    return this.stateValue;
  }
  /** The run in progress or last run (null before the first, and while a new one starts its workers). */
  get run(): RunFile | null {
    return this.runValue;
  }
  /** What the scene shows (read-only for the page: the controller changes it, and its version with it). */
  get shown(): Readonly<Shown> {
    return this.view.shown;
  }
  get hidden(): boolean {
    return this.hiddenValue;
  }

  setSpeed(s: Speed): void {
    this.speedValue = s;
    this.view.setSpeed(s);
  }

  setHidden(hidden: boolean): void {
    this.hiddenValue = hidden;
    this.view.setHidden(hidden);
  }

  /**
   * Starts a new run on an engine build (a package of ENGINE_BUILDS; undefined: the default).
   * The run file records the engine id the workers report, not the name asked for.
   */
  async start(config: RunConfig, seed: number, workers: number, engine?: string): Promise<void> {
    await this.launch(workers, engine, (engine) => ({
      run: newRunFile(config, seed, { engine, createdAt: new Date().toISOString() }),
      storeId: null,
      prev: null,
    }));
  }

  /** Continues a stored run after its last generation, appending to the same stored run. */
  async resume(run: RunFile, storeId: string, workers: number): Promise<void> {
    // The run continues on the engine build it was made with: the workers load that build.
    await this.launch(workers, run.engine, (engine) => {
      // The same checks as the CLI's --resume: generations to go, same engine, the log rebuilds.
      const resumed = prepareResume(run, engine);
      // The last generation's genomes (rebuilt from the log, hash-checked) let its elites be drawn.
      const last = resumed.generations.length - 1;
      return {
        run: resumed,
        storeId,
        prev:
          last >= 0
            ? { record: resumed.generations[last], candidates: rebuildGeneration(resumed, last), poses: [] }
            : null,
      };
    });
  }

  /** Shared by start and resume: workers up, the run prepared for their engine, stored, evolved. */
  private async launch(
    workers: number,
    engine: string | undefined,
    prepare: (engine: string) => Launch,
  ): Promise<void> {
    if (this.busy) throw new Error('a run is already in progress: stop it first');
    this.runValue = null;
    this.setState('starting');
    try {
      const pool = await this.deps.pool(workers);
      this.pool = pool;
      // The engine build is part of what a fitness depends on: ask the workers, which run it.
      // Every call of the run then names the run's build (the pool also serves replays of other runs).
      const [loaded] = await pool.warmUp(engine);
      const { run, storeId, prev } = prepare(loaded);
      // A resumed run's elites and best genomes are simulated again before it breeds from them:
      // a consistent but edited file is refused by the field that does not reproduce.
      await checkKeptSources(run, (task, genomes) => pool.evaluate(task, genomes, { engine: loaded }));
      this.prev = prev;
      // One sink for the whole run, even if the page's store becomes available meanwhile.
      await this.loop(run, this.deps.sinks?.(storeId));
    } catch (e) {
      this.fail(e);
    }
  }

  pause(): void {
    if (this.state !== 'running') return;
    this.pauseGate = deferred();
    this.playback.paused = true;
    this.setState('paused');
  }

  resumePlay(): void {
    if (this.state !== 'paused') return;
    this.playback.paused = false;
    const g = this.pauseGate;
    this.pauseGate = null;
    g?.resolve();
    this.setState('running');
    // A generation completed while paused and the view had nothing left to play: it plays now.
    this.view.catchUp();
  }

  /** Stops the run: in-flight simulations are cancelled; completed generations stay in the run. */
  stop(): void {
    if (!this.abort || this.state === 'stopping') return;
    this.setState('stopping');
    // The run's calls carry this signal: their simulations stop, a replay's go on.
    this.abort.abort(new Error('stopped'));
    this.playback.paused = false;
    this.playback.release();
    const g = this.pauseGate;
    this.pauseGate = null;
    g?.resolve();
  }

  private setState(s: RunState): void {
    this.stateValue = s;
    this.deps.events.state(s);
  }

  private fail(e: unknown): void {
    const message = errorText(e);
    this.abort = null;
    this.setState('idle');
    this.deps.events.finished(this.run, 'error', message);
  }

  private async loop(run: RunFile, sink: RunSink | undefined): Promise<void> {
    this.runValue = run;
    this.view.clear();
    this.lineage.clear();
    const abort = new AbortController();
    this.abort = abort;
    this.setState('running');
    let how: 'complete' | 'stopped' | 'error' = 'complete';
    let message: string | undefined;
    try {
      await runEvolution({
        run,
        signal: abort.signal,
        evaluate: (task, genomes, onResult, ctx) => this.evaluate(task, genomes, onResult, abort.signal, ctx?.parents),
        sink,
        onGeneration: (record, r, candidates) => this.onGeneration(record, r, candidates, abort.signal),
      });
      // Done: keep the champion of the last generation moving on screen, once the view has played
      // the generations it has not shown yet (the search ran ahead of it).
      const prev = this.prev;
      if (prev)
        this.view.finish(() =>
          this.view.showBest(
            prev.record,
            prev.candidates,
            run.config.task,
            prev.poses[prev.record.stats.bestIndex] ?? null,
          ),
        );
    } catch (e) {
      if (abort.signal.aborted || isAbort(e)) how = 'stopped';
      else {
        how = 'error';
        message = errorText(e);
      }
    } finally {
      this.abort = null;
      this.pauseGate = null;
      this.playback.paused = false;
      // The driver has saved the run's end before it settled, so a new run cannot start while it is being written.
      this.setState('idle');
    }
    this.deps.events.finished(run, how, message);
  }

  /** Waits while paused (or until the run is stopped). */
  private async gate(signal: AbortSignal): Promise<void> {
    while (this.pauseGate && !signal.aborted) await this.pauseGate.promise;
  }

  private async evaluate(
    task: TaskConfig,
    genomes: Float32Array[],
    onResult: ((i: number, r: CandidateResult) => void) | undefined,
    signal: AbortSignal,
    parents?: number[][],
  ): Promise<CandidateResult[]> {
    await this.gate(signal);
    const pool = this.pool!;
    const run = this.run!;
    const generation = run.generations.length;
    const population = run.config.ga.population;
    const elites = population - genomes.length;
    this.deps.events.generationStart(generation, population, run);
    let done = elites;
    this.deps.events.progress(done, population);
    const tick = (i: number, r: CandidateResult) => {
      onResult?.(i, r);
      done++;
      this.deps.events.progress(done, population);
      this.deps.events.evaluated();
    };
    const engine = run.engine;
    if (this.speedValue === 'max') {
      this.view.unpaced();
      const out = await pool.evaluate(task, genomes, { signal, engine, onResult: (i, r) => tick(i, stripPoses(r)) });
      return out.map(stripPoses);
    }
    // Its elites' and children's lines are known now (the view may show this generation before it completes).
    const prev = this.prev;
    if (prev) this.lineage.record(generation, population, eliteIndices(prev.record.fitness, elites), parents);
    return evaluatePaced({
      pool,
      task,
      genomes,
      elites,
      generation,
      prev,
      maxShown: this.deps.maxShown ?? MAX_SHOWN,
      sink: this.view,
      tick,
      call: { signal, engine },
    });
  }

  private async onGeneration(
    record: GenerationRecord,
    run: RunFile,
    candidates: Candidate[],
    signal: AbortSignal,
  ): Promise<void> {
    const before = this.prev;
    if (before) {
      const elites = record.elite.filter(Boolean).length;
      this.lineage.record(
        record.index,
        record.fitness.length,
        eliteIndices(before.record.fitness, elites),
        record.parents,
      );
    }
    const paced = this.view.completed(record.index);
    this.prev = { record, candidates, poses: paced?.poses ?? [] };
    // Saved already (the driver hands each generation to the sink first): once the page counts a
    // generation as done, a reload can no longer lose it.
    this.deps.events.generationDone(record, run);
    if (signal.aborted) return;
    // The view never holds the search up: the next generation starts now. If the view has
    // nothing newer to play, it plays this one.
    // Not while paused: the view stays as it is (a selection made then stays on its ragdoll).
    if (paced && this.stateValue !== 'paused') this.view.offer(paced);
    if (this.speedValue === 'max')
      this.view.showBest(record, candidates, run.config.task, paced?.poses[record.stats.bestIndex] ?? null);
  }
}
