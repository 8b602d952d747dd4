/**
 * The walker play mode shows: a session (play-session.ts) driven by the real-time clock
 * (model/play-clock.ts), one call in flight, again as soon as an answer arrives and at every
 * drawn frame, so the simulation keeps real time however often the page draws. The last answer
 * (pose, step, pushes acting, fallen, zone) is kept here for the view to draw.
 */
import { FRAME_FLOATS } from '../../core/body/pose.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { ActivePush, PlayFrame } from '../../workers/play-api.ts';
import { PlayClock } from '../model/play-clock.ts';
import { PlaySession } from './play-session.ts';

/** What play mode plays: a genome of a run, on its engine build. */
export interface PlayRequest {
  task: TaskConfig;
  genome: Float32Array;
  /** The run's engine build (engine id). */
  engine: string;
  /** What is played, for the title ("walker.json · generation 12, candidate 3"). */
  label: string;
  /** A task with scenarios: which one (its ground, pushes and flags). */
  scenario?: number;
}

export interface WalkerHooks {
  /** An answer is in; `pathPoint`: a point of the path walked is due. */
  onFrame(f: PlayFrame, pathPoint: boolean): void;
  onError(message: string): void;
}

export class LiveWalker {
  /** The session answering (null: starting, resetting, ended or failed). */
  session: PlaySession | null = null;
  clock: PlayClock | null = null;
  /** The last answer (null: none yet since the start or the reset). */
  frame: PlayFrame | null = null;
  readonly pose = new Float32Array(FRAME_FLOATS);
  everFallen = false;
  private cancel: AbortController | null = null;
  private inflight = false;
  /** Pushes of answers since the last drawn frame: each is drawn at least once. */
  private arrowsDue: ActivePush[] = [];

  constructor(private readonly hooks: WalkerHooks) {}

  get running(): boolean {
    return !!this.session && !!this.frame;
  }

  /** Ends the session: its worker stops at once, whatever it still answers is dropped. */
  end(): void {
    this.cancel?.abort();
    this.cancel = null;
    this.session = null;
    this.inflight = false;
  }

  /** A fresh session (its own worker) on `task`, scenario `scenario` of `request.task`; the one before ends. */
  async start(
    request: { engine: string; task: TaskConfig; genome: Float32Array },
    scenario: number,
    task: TaskConfig,
    speed: number | null,
  ): Promise<void> {
    this.end();
    const cancel = (this.cancel = new AbortController());
    this.clock = new PlayClock(task.stepHz);
    this.restartEpisode();
    const { engine, genome } = request;
    const onError = this.hooks.onError;
    try {
      const s = await PlaySession.start({
        engine,
        task: request.task,
        genome,
        scenario,
        signal: cancel.signal,
        onError,
      });
      await s.steer(null, speed);
      if (cancel.signal.aborted) return;
      this.session = s;
      this.clock.start(performance.now());
    } catch {
      // Said already: the session reports its failures through onError (and none once cancelled).
    }
  }

  /** Back to the start of the episode on the same worker; answers from before it are dropped. True when done. */
  async reset(speed: number | null): Promise<boolean> {
    const s = this.session,
      cancel = this.cancel;
    if (!s || !cancel) return false;
    this.session = null;
    this.inflight = false;
    this.restartEpisode();
    await s.reset();
    await s.steer(null, speed);
    if (cancel !== this.cancel || !s.live) return false;
    this.session = s;
    this.clock?.start(performance.now());
    return true;
  }

  private restartEpisode(): void {
    this.frame = null;
    this.everFallen = false;
    this.arrowsDue = [];
    // The spawn pose until the first answer (the worker's first frame replaces it).
    this.pose.fill(0);
  }

  /** The pushes to draw this frame: every one answered since the last frame, else those acting now. */
  takePushes(): ActivePush[] {
    const due = this.arrowsDue;
    this.arrowsDue = [];
    return due.length > 0 ? due : (this.frame?.pushes ?? []);
  }

  /** Asks the session for the steps real time has gone through (one call in flight). */
  ask(now: number): void {
    const s = this.session,
      clock = this.clock;
    if (this.inflight || !s || !clock) return;
    const due = clock.due(now);
    if (due <= 0) return;
    this.inflight = true;
    s.advance(due).then(
      (f) => {
        if (s !== this.session) return;
        this.inflight = false;
        this.frame = f;
        this.pose.set(f.pose);
        if (f.pushes.length > 0) this.arrowsDue = this.arrowsDue.concat(f.pushes);
        if (f.fallen) this.everFallen = true;
        this.hooks.onFrame(f, clock.answered(f.step));
        this.ask(performance.now());
      },
      () => {
        if (s === this.session) this.session = null;
      },
    );
  }
}
