/**
 * Play mode's real-time clock: how many physics steps to ask the play worker for, and the drawing
 * and simulation rates the page shows. Pure; the caller passes the time (performance.now in the
 * page), which keeps it testable and off any simulation path (the worker's steps are the same
 * whatever the clock asks; only how many per call changes).
 *
 * The worker is asked for the steps wall-clock time has gone through, one call in flight at a
 * time; when it cannot keep up, a backlog beyond MAX_BACKLOG_STEPS is dropped (the walker runs
 * slower than real time, it never jumps) and `slow` says so once it has lasted SLOW_NOTICE_MS.
 */

/** Most steps asked of the worker at once; a larger backlog is dropped (slower than real time). */
export const MAX_BACKLOG_STEPS = 30;
/** Below these the page says the machine cannot keep up. */
export const MIN_FPS = 27;
export const MIN_REAL_TIME = 0.9;
/** How long the machine must lag before the page says so (ms). */
export const SLOW_NOTICE_MS = 2000;
/** A point of the path walked every this many steps (0.1 s at 60 Hz). */
export const PATH_EVERY_STEPS = 6;

export class PlayClock {
  private origin = 0;
  /** Seconds of backlog dropped since the start. */
  private dropped = 0;
  private asked = 0;
  private lastStep = 0;
  private rateSince = 0;
  private rateFrames = 0;
  private rateSteps = 0;
  private slowSince = -1;
  /** Frames drawn per second over the last full second. */
  fps = 0;
  /** Simulated seconds per wall-clock second over the last full second. */
  realTime = 1;

  constructor(private readonly stepHz: number) {}

  /** The session (re)starts at `nowMs`: step 0, no backlog, the rates measured afresh. */
  start(nowMs: number): void {
    this.origin = this.rateSince = nowMs;
    this.dropped = 0;
    this.asked = 0;
    this.lastStep = 0;
    this.rateFrames = 0;
    this.rateSteps = 0;
    this.slowSince = -1;
  }

  /** Steps real time has gone through and nobody asked for yet (counted as asked); 0: none due. */
  due(nowMs: number): number {
    const hz = this.stepHz;
    let due = Math.floor(((nowMs - this.origin) / 1000 - this.dropped) * hz) - this.asked;
    if (due > MAX_BACKLOG_STEPS) {
      // Behind: drop the backlog rather than fast-forward (the walker slows, it never jumps).
      this.dropped += (due - MAX_BACKLOG_STEPS) / hz;
      due = MAX_BACKLOG_STEPS;
    }
    if (due <= 0) return 0;
    this.asked += due;
    return due;
  }

  /** An answer reached `step`; true when it is the first or crosses a path point (PATH_EVERY_STEPS). */
  answered(step: number): boolean {
    const point =
      this.lastStep === 0 || Math.floor(step / PATH_EVERY_STEPS) !== Math.floor(this.lastStep / PATH_EVERY_STEPS);
    this.rateSteps += step - this.lastStep;
    this.lastStep = step;
    return point;
  }

  /**
   * A frame went by at `nowMs`; once a second the rates are measured again (true then).
   * `running`: the session answers (a lag before that is no lag); `drawn`: there is a 3D view
   * whose frame rate counts.
   */
  frame(nowMs: number, running: boolean, drawn: boolean): boolean {
    this.rateFrames++;
    const span = nowMs - this.rateSince;
    if (span < 1000) return false;
    this.fps = (this.rateFrames * 1000) / span;
    this.realTime = this.rateSteps / this.stepHz / (span / 1000);
    this.rateFrames = 0;
    this.rateSteps = 0;
    this.rateSince = nowMs;
    const slow = running && ((drawn && this.fps < MIN_FPS) || this.realTime < MIN_REAL_TIME);
    this.slowSince = slow ? (this.slowSince < 0 ? nowMs : this.slowSince) : -1;
    return true;
  }

  /** The machine has lagged for SLOW_NOTICE_MS: what to tell the user, or null. */
  slowText(nowMs: number, drawn: boolean): string | null {
    if (this.slowSince < 0 || nowMs - this.slowSince <= SLOW_NOTICE_MS) return null;
    const parts: string[] = [];
    if (drawn && this.fps < MIN_FPS) parts.push(`it draws ${this.fps.toFixed(0)} frames a second (30 wanted)`);
    if (this.realTime < MIN_REAL_TIME)
      parts.push(`the walker runs at ${(this.realTime * 100).toFixed(0)} % of real time`);
    return `This machine cannot keep up with play mode: ${parts.join(' and ')}.`;
  }
}
