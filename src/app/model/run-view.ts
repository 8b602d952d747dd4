/**
 * What the scene shows of a run, and when it moves on. At 1x-8x it plays one generation at real
 * time x speed; when that playback ends it plays the newest generation whose recordings are all in
 * (skipping older ones), or joins the one being evaluated, whose recordings stream in as they
 * arrive. At Max, and at a run's end, it loops one best. It never holds the search up: the
 * controller tells it what was evaluated, it decides what is on screen.
 */
import { episodeSteps } from '../../core/control/encodings.ts';
import { resultFromRecord } from '../../core/search/record.ts';
import type { Candidate, GenerationRecord } from '../../core/search/types.ts';
import type { TaskConfig } from '../../core/task.ts';
import { Playback } from './playback.ts';
import { termsAt, type PacedGeneration, type PacedSink } from './paced-evaluation.ts';
import type { RunState, Shown, Speed } from './run-types.ts';

export interface RunViewDeps {
  speed(): Speed;
  state(): RunState;
  /** Records one candidate for the loop at Max and the run's end (null: no pool to record with). */
  record(task: TaskConfig, genome: Float32Array): Promise<Float32Array> | null;
}

export class RunView implements PacedSink {
  readonly playback = new Playback();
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
  /** The last `Shown.version` given: every change of what is shown takes the next one (changed()). */
  private shownVersion = 0;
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

  constructor(private readonly deps: RunViewDeps) {
    this.playback.speed = 2;
  }

  get shown(): Readonly<Shown> {
    return this.shownValue;
  }

  /** A new run: nothing of the last one is waiting to be played. */
  clear(): void {
    this.loopHash = null;
    this.inProgress = this.latest = null;
    this.afterPlayback = null;
  }

  /** Marks `shown` (the one on screen, or about to be) as changed: the one place a version is given. */
  private changed(shown: Omit<Shown, 'version'> & { version?: number }): Shown {
    shown.version = ++this.shownVersion;
    return shown as Shown;
  }

  setSpeed(s: Speed): void {
    if (s === 'max') {
      // Let a paced generation end now; the next ones run unthrottled.
      if (this.shownValue.kind === 'generation') this.playback.skip();
    } else {
      this.playback.speed = s;
    }
  }

  setHidden(hidden: boolean): void {
    if (hidden && this.shownValue.kind === 'generation') this.playback.skip();
  }

  /** The view has no generation left to play: none yet, its playback is over, or it loops a best. */
  idle(): boolean {
    return this.shownValue.kind !== 'generation' || this.playback.finished;
  }

  /** A generation is evaluated without recordings (Max). */
  unpaced(): void {
    this.inProgress = null;
  }

  begin(gen: PacedGeneration): void {
    this.inProgress = gen;
    // Nothing newer to play (the first generation, or the view has caught up): watch this one as it comes in.
    if (this.idle()) this.play(gen);
  }

  private current(gen: PacedGeneration): boolean {
    return this.playing === gen.generation && this.shownValue === gen.shown;
  }

  placed(gen: PacedGeneration, slot: number): void {
    if (!this.current(gen)) return;
    this.playback.setTrack(slot, gen.poses[slot]!);
    this.changed(gen.shown);
  }

  dropped(gen: PacedGeneration, slot: number): void {
    if (this.current(gen)) this.playback.drop(slot);
  }

  /** Generation `index` completed: its paced recordings if it was evaluated with them (null at Max). */
  completed(index: number): PacedGeneration | null {
    const paced = this.inProgress?.generation === index ? this.inProgress : null;
    if (!paced) return null;
    paced.complete = true;
    this.inProgress = null;
    this.latest = paced;
    return paced;
  }

  /** Plays a generation just completed if the view has nothing left to play and does not show it already. */
  offer(paced: PacedGeneration): void {
    if (this.playing !== paced.generation && this.idle()) this.play(paced);
  }

  /** Plays the newest complete generation if the view has not shown it and has nothing left to play. */
  catchUp(): void {
    if (this.latest && this.latest.generation > this.playing && this.deps.speed() !== 'max' && this.idle())
      this.play(this.latest);
  }

  /** The run's end: its best once the view has played the generations it has not shown yet. */
  finish(best: () => void): void {
    if (this.deps.speed() !== 'max' && this.shownValue.kind === 'generation' && !this.idle()) this.afterPlayback = best;
    else best();
  }

  /**
   * Puts a paced generation on screen from its start: its recordings so far (all of them once it
   * is complete; the rest stream in through placed()); when its playback ends, the view moves on.
   */
  private play(gen: PacedGeneration): void {
    const n = gen.shown.candidate.length;
    this.playing = gen.generation;
    const speed = this.deps.speed();
    this.playback.reset(n, gen.task.stepHz, episodeSteps(gen.task));
    this.playback.speed = speed === 'max' ? 1 : speed;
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
    const state = this.deps.state();
    // Let go (Stop, a mode change) rather than played to its end: the view stays as it is.
    if (this.deps.speed() === 'max' || state === 'stopping' || !this.playback.finished) return;
    const shownGen = this.playing;
    if (this.latest && this.latest.generation > shownGen) this.play(this.latest);
    else if (this.inProgress && this.inProgress.generation > shownGen && state !== 'idle') this.play(this.inProgress);
    else if (this.afterPlayback) {
      const f = this.afterPlayback;
      this.afterPlayback = null;
      f();
    }
  }

  /**
   * Loops one generation's best in the scene: `known` its recording if there is one, else it is
   * recorded (ahead of the queue).
   */
  showBest(record: GenerationRecord, candidates: Candidate[], task: TaskConfig, known: Float32Array | null): void {
    const best = record.stats.bestIndex;
    const hash = record.stateHash[best];
    if (hash === this.loopHash && this.shownValue.kind === 'best') {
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
    if (known) {
      show(known);
      return;
    }
    this.deps.record(task, candidates[best].genome)?.then(show, () => {
      /* cancelled or failed: keep the old loop */
    });
  }
}
