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
import { episodeSteps } from '../../core/control/encodings.ts';
import type { RunConfig } from '../../core/search/config.ts';
import { runEvolution } from '../../core/search/driver.ts';
import { eliteIndices } from '../../core/search/ga/elitism.ts';
import { resultFromRecord } from '../../core/search/record.ts';
import type { Candidate, CandidateResult, GenerationRecord } from '../../core/search/types.ts';
import type { TermValues } from '../../core/fitness/terms.ts';
import type { GaitReport } from '../../core/fitness/gait-report.ts';
import { newRunFile, rebuildGeneration, type RunFile } from '../../core/runfile/runfile.ts';
import { prepareResume, type RunSink } from '../../core/runfile/lifecycle.ts';
import { checkKeptSources } from '../../core/runfile/resume-check.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { EvalResult } from '../../sim/evaluate.ts';
import { recordOne, type Evaluator } from '../../workers/evaluator.ts';
import { Lineage } from './lineage.ts';
import { Playback } from './playback.ts';
import { errorText } from '../../core/util/error-text.ts';

export type Speed = 1 | 2 | 4 | 8 | 'max';
export const SPEEDS: readonly Speed[] = [1, 2, 4, 8, 'max'];

/** Ragdolls drawn at once; a bigger population is still evaluated in full, only not all drawn. */
export const MAX_SHOWN = 48;

export type RunState = 'idle' | 'starting' | 'running' | 'paused' | 'stopping';

/** What the scene shows: a generation being played (paced), or one candidate on a loop (Max, or the end of a run). */
export interface Shown {
  kind: 'none' | 'generation' | 'best';
  generation: number;
  task: TaskConfig | null;
  /** Per slot: the candidate's index in its generation. */
  candidate: number[];
  /** Per slot: copied unchanged from the previous generation (drawn with a green outline). */
  elite: boolean[];
  /** Per slot: the simulation's result, once known. */
  fitness: (number | null)[];
  terms: (TermValues | null)[];
  /** Per slot: the strict gait report (distance, steps, upright), once known. */
  gait: (GaitReport | null)[];
  /** Slot with the highest known fitness (-1: none yet). */
  bestSlot: number;
  /** Bumped on every change, so the view re-colours only when needed. */
  version: number;
}

export interface ControllerEvents {
  state(s: RunState): void;
  /** A generation's evaluation begins (index, population). */
  generationStart(generation: number, population: number, run: RunFile): void;
  /** Candidates of the current generation whose result is known (elites count as known). */
  progress(done: number, total: number): void;
  /** One episode was simulated for the GA (for evaluations per second). */
  evaluated(): void;
  /** A generation completed and, when runs are stored, has been saved. */
  generationDone(record: GenerationRecord, run: RunFile): void;
  /** The run ended: complete, stopped by the user, or failed (message; run is null if it never started). */
  finished(run: RunFile | null, how: 'complete' | 'stopped' | 'error', message?: string): void;
}

/** Where the page keeps a run: a RunSink (core/runfile) for the stored run it continues (null: a new one); see persist.ts. */
export type RunSinks = (storeId: string | null) => RunSink;

/** What a run needs once the workers are up and their engine build is known. */
interface Launch {
  run: RunFile;
  /** The stored run it continues (null: a new run). */
  storeId: string | null;
  prev: Previous | null;
}

/** A completed generation: its candidates and whatever poses were recorded (by candidate). */
interface Previous {
  record: GenerationRecord;
  candidates: Candidate[];
  poses: (Float32Array | null)[];
}

/** A generation evaluated with recordings: what the view shows of it, and its recordings by slot. */
interface PacedGeneration {
  generation: number;
  task: TaskConfig;
  shown: Shown;
  /** By slot (= candidate index): its recording once in (null: not yet, or not drawn). */
  poses: (Float32Array | null)[];
  /** Slots whose recording will not come (an elite whose display recording failed). */
  dropped: Set<number>;
  complete: boolean;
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

/** The GA's view of a simulation: the result without the recording. */
export function stripPoses(r: EvalResult & { poses?: Float32Array }): CandidateResult {
  // Every field the search records (what a headless run records from the same result), without the poses.
  return {
    fitness: r.fitness,
    terms: r.terms,
    stateHash: r.stateHash,
    steps: r.steps,
    flags: { nonFinite: r.flags.nonFinite, outOfArena: r.flags.outOfArena },
    gait: r.gait,
    ...(r.quality ? { quality: r.quality } : {}),
    ...(r.scenarios
      ? {
          scenarios: r.scenarios.map(({ name, fitness, terms, gait, quality, skipped }) => ({
            name,
            fitness,
            terms,
            gait,
            quality,
            skipped,
          })),
        }
      : {}),
  };
}

function isAbort(e: unknown): boolean {
  return e instanceof Error && e.name === 'AbortError';
}

function termsAt(record: GenerationRecord, i: number): TermValues {
  return resultFromRecord(record, i).terms;
}

export class EvolveController {
  readonly playback = new Playback();
  /** Which candidate continues which from generation to generation (the view's selection follows it). */
  readonly lineage = new Lineage();
  private shownValue: Shown = {
    kind: 'none',
    generation: -1,
    task: null,
    candidate: [],
    elite: [],
    fitness: [],
    terms: [],
    gait: [],
    bestSlot: -1,
    version: 0,
  };
  private stateValue: RunState = 'idle';
  private runValue: RunFile | null = null;
  /** When the page is hidden nobody watches: paced generations do not wait for their playback. */
  private hiddenValue = false;
  /** The last `Shown.version` given: every change of what is shown takes the next one (changed()). */
  private shownVersion = 0;
  private speedValue: Speed = 2;
  private pool: Evaluator | null = null;
  private abort: AbortController | null = null;
  private pauseGate: Deferred | null = null;
  /** The last completed generation. */
  private prev: Previous | null = null;
  /** The generation being evaluated with recordings (paced speeds), and the newest completed one. */
  private inProgress: PacedGeneration | null = null;
  private latest: PacedGeneration | null = null;
  /** Generation whose playback is on screen (paced; -1: none), so late recordings of another are not drawn. */
  private playing = -1;
  /** Bumped with each playback started, so the end of an old one does not move the view on. */
  private playToken = 0;
  /** What to show once the playback on screen ends and nothing newer is waiting (the run's end: its best). */
  private afterPlayback: (() => void) | null = null;
  /** State hash of the candidate looped at Max, so an unchanged best is not recorded again. */
  private loopHash: string | null = null;

  constructor(
    private readonly deps: {
      /** A pool with `workers` workers (the page may reuse or replace its current one). */
      pool(workers: number): Promise<Evaluator>;
      sinks: RunSinks | null;
      events: ControllerEvents;
      maxShown?: number;
    },
  ) {
    this.playback.speed = 2;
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
    return this.shownValue;
  }
  get hidden(): boolean {
    return this.hiddenValue;
  }

  /** Marks `shown` (the one on screen, or about to be) as changed: the one place a version is given. */
  private changed(shown: Omit<Shown, 'version'> & { version?: number }): Shown {
    shown.version = ++this.shownVersion;
    return shown as Shown;
  }

  setSpeed(s: Speed): void {
    this.speedValue = s;
    if (s === 'max') {
      // Let a paced generation end now; the next ones run unthrottled.
      if (this.shown.kind === 'generation') this.playback.skip();
    } else {
      this.playback.speed = s;
    }
  }

  setHidden(hidden: boolean): void {
    this.hiddenValue = hidden;
    if (hidden && this.shown.kind === 'generation') this.playback.skip();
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
    if (this.latest && this.latest.generation > this.playing && this.speedValue !== 'max' && this.viewIdle())
      this.play(this.latest);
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
    this.loopHash = null;
    this.inProgress = this.latest = null;
    this.afterPlayback = null;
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
        evaluate: (task, genomes, onResult) => this.evaluate(task, genomes, onResult, abort.signal),
        sink,
        onGeneration: (record, r, candidates) => this.onGeneration(record, r, candidates, abort.signal),
      });
      // Done: keep the champion of the last generation moving on screen, once the view has played
      // the generations it has not shown yet (the search ran ahead of it).
      const prev = this.prev;
      if (prev) {
        const best = () => this.showBest(prev.record, prev.candidates, run.config.task);
        if (this.speedValue !== 'max' && this.shownValue.kind === 'generation' && !this.viewIdle())
          this.afterPlayback = best;
        else best();
      }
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
      this.inProgress = null;
      const out = await pool.evaluate(task, genomes, { signal, engine, onResult: (i, r) => tick(i, stripPoses(r)) });
      return out.map(stripPoses);
    }
    return this.evaluatePaced(pool, task, genomes, elites, generation, tick, { signal, engine });
  }

  /**
   * One paced generation: slots 0..elites-1 are the elites (their poses from the previous
   * generation's recordings, or re-recorded for display), then the bred candidates in order.
   */
  private async evaluatePaced(
    pool: Evaluator,
    task: TaskConfig,
    genomes: Float32Array[],
    elites: number,
    generation: number,
    tick: (i: number, r: CandidateResult) => void,
    call: { signal: AbortSignal; engine: string },
  ): Promise<CandidateResult[]> {
    const population = elites + genomes.length;
    const shownN = Math.min(population, this.deps.maxShown ?? MAX_SHOWN);
    const poses: (Float32Array | null)[] = new Array(population).fill(null);
    const gen: PacedGeneration = {
      generation,
      task,
      poses,
      dropped: new Set(),
      complete: false,
      shown: {
        kind: 'generation',
        generation,
        task,
        candidate: Array.from({ length: shownN }, (_, i) => i),
        elite: Array.from({ length: shownN }, (_, i) => i < elites),
        fitness: new Array(shownN).fill(null),
        terms: new Array(shownN).fill(null),
        gait: new Array(shownN).fill(null),
        bestSlot: -1,
        version: 0,
      },
    };
    this.inProgress = gen;
    // Its elites' line is known now (the view may show this generation before it completes).
    if (this.prev) this.lineage.record(generation, population, eliteIndices(this.prev.record.fitness, elites));
    // Nothing newer to play (the first generation, or the view has caught up): watch this one as it comes in.
    if (this.viewIdle()) this.play(gen);
    const shown = gen.shown;
    const current = () => this.playing === generation && this.shownValue === shown;
    const place = (slot: number, p: Float32Array, fitness: number, terms: TermValues, gait: GaitReport | null) => {
      if (slot >= shownN) return;
      poses[slot] = p;
      shown.fitness[slot] = fitness;
      shown.terms[slot] = terms;
      shown.gait[slot] = gait;
      if (shown.bestSlot < 0 || fitness > (shown.fitness[shown.bestSlot] ?? -Infinity)) shown.bestSlot = slot;
      if (!current()) return;
      this.playback.setTrack(slot, p);
      this.changed(shown);
    };
    const drop = (slot: number) => {
      gen.dropped.add(slot);
      if (current()) this.playback.drop(slot);
    };

    // Elites: results known; draw them from the previous generation's recordings when there are some.
    const display: Array<() => Promise<void>> = [];
    if (elites > 0 && this.prev) {
      const prev = this.prev;
      const src = eliteIndices(prev.record.fitness, elites);
      src.forEach((from, slot) => {
        if (slot >= shownN) return;
        const fitness = prev.record.fitness[from],
          terms = termsAt(prev.record, from);
        // The record keeps the report of its best only; a re-recording gives it for any elite.
        const gait = resultFromRecord(prev.record, from).gait ?? null;
        const p = prev.poses[from];
        if (p) {
          place(slot, p, fitness, terms, gait);
          return;
        }
        // Display only: a failure here must not fail the generation, the elite is just not drawn.
        display.push(() =>
          recordOne(pool, task, prev.candidates[from].genome, call).then(
            (r) => place(slot, r.poses, fitness, terms, r.gait),
            () => drop(slot),
          ),
        );
      });
    } else {
      for (let slot = 0; slot < Math.min(elites, shownN); slot++) drop(slot);
    }

    const results: CandidateResult[] = new Array(genomes.length);
    const recorded: number[] = [],
      rest: number[] = [];
    genomes.forEach((_, i) => (elites + i < shownN ? recorded : rest).push(i));
    const jobs: Array<() => Promise<void>> = recorded.map(
      (i) => () =>
        recordOne(pool, task, genomes[i], call).then((r) => {
          const res = stripPoses(r);
          results[i] = res;
          place(elites + i, r.poses, res.fitness, res.terms, res.gait ?? null);
          tick(i, res);
        }),
    );
    // Recordings go ahead of queued work, first come first served: submitted in slot order, they play roughly in order.
    const pending: Promise<void>[] = [...display, ...jobs].map((job) => job());
    if (rest.length > 0) {
      // Candidates beyond what is drawn: plain evaluation, no recording.
      pending.push(
        pool
          .evaluate(
            task,
            rest.map((i) => genomes[i]),
            { ...call, onResult: (k, r) => tick(rest[k], stripPoses(r)) },
          )
          .then((out) => {
            out.forEach((r, k) => {
              results[rest[k]] = stripPoses(r);
            });
          }),
      );
    }
    await Promise.all(pending);
    return results;
  }

  private async onGeneration(
    record: GenerationRecord,
    run: RunFile,
    candidates: Candidate[],
    signal: AbortSignal,
  ): Promise<void> {
    const paced = this.inProgress?.generation === record.index ? this.inProgress : null;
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
    this.prev = { record, candidates, poses: paced?.poses ?? [] };
    if (paced) {
      paced.complete = true;
      this.inProgress = null;
      this.latest = paced;
    }
    // Saved already (the driver hands each generation to the sink first): once the page counts a
    // generation as done, a reload can no longer lose it.
    this.deps.events.generationDone(record, run);
    if (signal.aborted) return;
    // The view never holds the search up: the next generation starts now. If the view has
    // nothing newer to play, it plays this one.
    // Not while paused: the view stays as it is (a selection made then stays on its ragdoll).
    if (paced && this.playing !== paced.generation && this.stateValue !== 'paused' && this.viewIdle()) this.play(paced);
    if (this.speedValue === 'max' && !signal.aborted) this.showBest(record, candidates, run.config.task);
  }

  /** The view has no generation left to play: none yet, its playback is over, or it loops a best. */
  private viewIdle(): boolean {
    return this.shownValue.kind !== 'generation' || this.playback.finished;
  }

  /**
   * Puts a paced generation on screen from its start: its recordings so far (all of them once it
   * is complete; the rest stream in through place()); when its playback ends, the view moves on.
   */
  private play(gen: PacedGeneration): void {
    const n = gen.shown.candidate.length;
    this.playing = gen.generation;
    this.playback.reset(n, gen.task.stepHz, episodeSteps(gen.task));
    this.playback.speed = this.speedValue === 'max' ? 1 : this.speedValue;
    for (let slot = 0; slot < n; slot++) {
      const p = gen.poses[slot];
      if (p) this.playback.setTrack(slot, p);
      else if (gen.dropped.has(slot) || (gen.complete && !p)) this.playback.drop(slot);
    }
    this.shownValue = this.changed(gen.shown);
    const my = ++this.playToken;
    void this.playback.whenFinished().then(() => {
      if (my === this.playToken && this.playing === gen.generation) this.playbackEnded();
    });
  }

  /** The playback on screen is over: the newest complete generation, else the one being evaluated, else what the run's end left. */
  private playbackEnded(): void {
    // Let go (Stop, a mode change) rather than played to its end: the view stays as it is.
    if (this.speedValue === 'max' || this.stateValue === 'stopping' || !this.playback.finished) return;
    const shownGen = this.playing;
    if (this.latest && this.latest.generation > shownGen) this.play(this.latest);
    else if (this.inProgress && this.inProgress.generation > shownGen && this.stateValue !== 'idle')
      this.play(this.inProgress);
    else if (this.afterPlayback) {
      const f = this.afterPlayback;
      this.afterPlayback = null;
      f();
    }
  }

  /** Loops one generation's best in the scene (recorded ahead of the queue if it was not already). */
  private showBest(record: GenerationRecord, candidates: Candidate[], task: TaskConfig): void {
    const best = record.stats.bestIndex;
    const hash = record.stateHash[best];
    if (hash === this.loopHash && this.shown.kind === 'best') {
      // Same champion (an elite carried over): keep looping it, only relabel the generation.
      this.shownValue = this.changed({ ...this.shownValue, generation: record.index });
      return;
    }
    this.loopHash = hash;
    const show = (poses: Float32Array) => {
      if (this.loopHash !== hash) return;
      this.playing = -1;
      this.playback.reset(1, task.stepHz, episodeSteps(task), true);
      this.playback.speed = 1;
      this.playback.setTrack(0, poses);
      this.shownValue = this.changed({
        kind: 'best',
        generation: record.index,
        task,
        candidate: [best],
        elite: [record.elite[best]],
        fitness: [record.fitness[best]],
        terms: [termsAt(record, best)],
        gait: [resultFromRecord(record, best).gait ?? null],
        bestSlot: 0,
      });
    };
    const known = this.prev?.record === record ? this.prev.poses[best] : null;
    if (known) {
      show(known);
      return;
    }
    const pool = this.pool;
    if (!pool) return;
    recordOne(pool, task, candidates[best].genome, { engine: this.run?.engine }).then(
      (r) => show(r.poses),
      () => {
        /* cancelled or failed: keep the old loop */
      },
    );
  }
}
