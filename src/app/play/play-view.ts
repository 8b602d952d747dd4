/**
 * Play mode: one balance-controller genome simulated live in its own worker (play-session.ts),
 * with no end, over the page. Push the walker (drag from a body part: the push follows the drag;
 * a click pushes with the default force; Space pushes from behind), move its flag (drag it, or
 * the arrow keys) and it turns and walks there, set its target speed, reset. Nothing here is a
 * replay: no record, no bit-for-bit check, and nothing is written to the stored run; leaving
 * returns to where the page was.
 *
 * One play mode per page (mountPage makes it); the page's render loop calls frame() while it is
 * open, which asks the session for the steps real time has gone through (model/play-clock.ts)
 * and draws on the page's one renderer (play-scene.ts). A new scenario or leaving ends the
 * session through its AbortSignal: its worker stops at once; a reset drops the answers of the
 * episode before it.
 */
import { PART } from '../../core/body/model.ts';
import { POSE_STRIDE } from '../../core/body/pose.ts';
import { scenarioNames, scenarioTasks } from '../../core/scenario/scenarios.ts';
import type { TaskConfig } from '../../core/task.ts';
import { errorText } from '../../core/util/error-text.ts';
import type { PlayFrame } from '../../workers/play-api.ts';
import { MIN_FPS, type PlayClock } from '../model/play-clock.ts';
import { h } from '../ui/dom.ts';
import { installPlayHook } from './play-hook.ts';
import { PlayInput, type InputTarget } from './play-input.ts';
import { MAX_DRAG_NEWTONS, PlayPanel, type PushSide } from './play-panel.ts';
import { PlayScene } from './play-scene.ts';
import { LiveWalker, type PlayRequest } from './live-walker.ts';
import { heading } from './pick.ts';
import { mountPlayExport, type PlayExport } from '../export/play-export.ts';
import './play.css';

export type { PlayRequest } from './live-walker.ts';

export class PlayView implements InputTarget {
  readonly panel: PlayPanel;
  readonly input: PlayInput;
  /** The 3D view (null: WebGL could not start; the walker is simulated all the same). */
  scene: PlayScene | null = null;
  private readonly slot: HTMLCanvasElement;
  private req: PlayRequest | null = null;
  /** The played scenario's task (no scenarios). */
  task: TaskConfig | null = null;
  private onClose: () => void = () => {};
  isOpen = false;
  /** The session, its clock and its last answer (live-walker.ts). */
  readonly walker: LiveWalker;
  flag = { x: 0, z: 0 };
  pushesApplied = 0;
  arrowFrames = 0;
  resets = 0;
  private lastSteer = 0;
  private infoTimer = 0;
  /** Save picture / Record video (export/play-export.ts). */
  private readonly exporter: PlayExport;

  constructor(
    private readonly doc: Document,
    private readonly opts: { onOpenChange?(open: boolean): void } = {},
  ) {
    this.panel = new PlayPanel(doc, {
      leave: () => this.close(),
      pushFrom: (side) => this.pushFrom(side),
      speedChanged: () => void this.walker.session?.steer(null, this.panel.speed()).catch(() => {}),
      reset: () => this.reset(),
      flagBack: () => this.task && this.moveFlag(this.task.target.x, this.task.target.z, true),
      scenario: (i) => void this.restart(i),
    });
    this.slot = h(doc, 'canvas', { class: 'replay-canvas play-canvas', 'data-testid': 'play-canvas', tabindex: '0' });
    this.slot.setAttribute('aria-label', 'Live walker: drag from a body part to push it, drag the flag to move it');
    this.panel.stage.append(this.slot);
    this.walker = new LiveWalker({
      onFrame: (f, pathPoint) => {
        const o = PART.pelvis * POSE_STRIDE;
        if (pathPoint) this.scene?.course.addPathPoint(f.pose[o], 0.02, f.pose[o + 2]);
        this.scene?.course.highlight(f.zone);
      },
      onError: (m) => this.panel.fail(m),
    });
    this.input = new PlayInput(this);
    this.exporter = mountPlayExport(doc, this.panel.tools, {
      canvas: () => this.scene?.canvas ?? null,
      label: () => this.req?.label ?? 'walker',
      seconds: () => (this.frameData && this.task ? this.frameData.step / this.task.stepHz : 0),
    });
    installPlayHook(this);
  }

  // What the input reads and does (InputTarget).
  get camera() {
    return this.scene?.stage.camera ?? null;
  }
  get canvas() {
    return this.scene?.canvas ?? null;
  }
  get running(): boolean {
    return this.walker.running;
  }
  get pose(): Float32Array {
    return this.walker.pose;
  }
  get frameData(): PlayFrame | null {
    return this.walker.frame;
  }
  get clock(): PlayClock | null {
    return this.walker.clock;
  }
  get everFallen(): boolean {
    return this.walker.everFallen;
  }
  get flagRadius(): number {
    return this.task?.target.radius ?? 0.5;
  }
  orbit(on: boolean): void {
    if (this.scene) this.scene.rig.controls.enabled = on;
  }
  newtons(): number {
    return this.panel.pushForce().newtons;
  }
  leave(): void {
    this.close();
  }

  /** Opens play mode on a genome; `onClose` runs when it is left. */
  open(req: PlayRequest, onClose: () => void): Promise<void> {
    if (this.isOpen) this.close();
    this.req = req;
    this.onClose = onClose;
    this.isOpen = this.input.active = true;
    const scenario = req.scenario ?? 0;
    this.panel.open(req.label, scenarioNames(req.task), scenario);
    this.doc.defaultView?.addEventListener('keydown', this.input.keys, true);
    this.ensureScene()?.take();
    this.exporter.setAvailable(this.scene !== null);
    (this.scene?.canvas ?? this.slot).focus({ preventScroll: true });
    this.infoTimer = window.setInterval(() => this.showInfo(), 250);
    this.opts.onOpenChange?.(true);
    return this.restart(scenario);
  }

  close(): void {
    if (!this.isOpen) return;
    this.isOpen = this.input.active = false;
    this.input.drag = null;
    // A recording under way is saved before the canvas goes back to the page.
    this.exporter.stop();
    this.walker.end();
    clearInterval(this.infoTimer);
    this.doc.defaultView?.removeEventListener('keydown', this.input.keys, true);
    this.scene?.giveBack();
    this.panel.close();
    this.opts.onOpenChange?.(false);
    const cb = this.onClose;
    this.onClose = () => {};
    cb();
  }

  /** A fresh session (its own worker) on scenario `scenario`; the one before ends. */
  private async restart(scenario: number): Promise<void> {
    const req = this.req;
    if (!req || !this.isOpen) return;
    this.panel.error.hidden = true;
    const task = (this.task = scenarioTasks(req.task)[scenario]);
    this.showStart(task);
    this.panel.status.textContent = 'starting the live simulation …';
    await this.walker.start(req, scenario, task, this.panel.speed());
  }

  /** Back to the start of the episode (the same worker). */
  reset(): void {
    if (!this.task || !this.walker.session) return;
    this.showStart(this.task);
    void this.walker.reset(this.panel.speed()).then((done) => done && this.resets++);
  }

  /** The start of an episode on screen: the task's flag and speed, no pushes. */
  private showStart(task: TaskConfig): void {
    this.flag = { x: task.target.x, z: task.target.z };
    this.panel.setSpeed(task.encoding.targetSpeed);
    this.pushesApplied = this.arrowFrames = 0;
    this.scene?.show(task);
  }

  /** One frame of the page's render loop while play mode is open. */
  frame(dt: number, now = performance.now()): void {
    const w = this.walker;
    w.ask(now);
    const pushes = w.takePushes();
    if (this.scene) {
      const d = this.input.drag;
      const preview = d?.kind === 'push' ? { part: d.part, fx: d.force.x, fy: d.force.y, fz: d.force.z } : null;
      this.scene.draw(dt, w.frame ? w.pose : null, pushes, preview);
    }
    if (w.frame && pushes.length > 0) this.arrowFrames++;
    const running = !!w.session;
    if (w.clock?.frame(now, running, !!this.scene) && running && this.scene && w.clock.fps < MIN_FPS)
      this.scene.lowerPixels();
  }

  private showInfo(): void {
    const { clock, task } = this;
    if (!task || !clock) return;
    if (this.frameData && this.walker.session)
      this.panel.showStatus(this.frameData, task, this.flag, this.pushesApplied);
    this.panel.showRates(clock, this.scene?.resolutionText() ?? null);
  }

  /** The default push on the pelvis, along the walker's heading (behind) or across it. */
  pushFrom(side: PushSide): void {
    if (!this.frameData) return;
    const hd = heading(this.pose, PART.pelvis);
    const { newtons } = this.panel.pushForce();
    // Heading (hx, hz); its right is (-hz, hx) (core/control/balance.ts right()). One entry per side.
    const along: Record<PushSide, [number, number]> = {
      behind: [hd.x, hd.z],
      left: [-hd.z, hd.x],
      right: [hd.z, -hd.x],
    };
    const [dx, dz] = along[side];
    this.push(PART.pelvis, dx * newtons, 0, dz * newtons);
  }

  push(part: number, fx: number, fy: number, fz: number): void {
    const s = this.walker.session;
    if (!s) return;
    const n = Math.hypot(fx, fy, fz),
      k = n > MAX_DRAG_NEWTONS ? MAX_DRAG_NEWTONS / n : 1;
    this.pushesApplied++;
    s.push(part, { x: fx * k, y: fy * k, z: fz * k }, this.panel.pushForce().seconds);
  }

  /** Moves the flag; `send` false while a drag goes on (sent at most 10 times a second). */
  moveFlag(x: number, z: number, send = true): void {
    if (!this.task || !Number.isFinite(x) || !Number.isFinite(z)) return;
    this.flag = { x, z };
    this.scene?.moveFlag(this.task, x, z);
    const now = performance.now();
    if (!send && now - this.lastSteer < 100) return;
    this.lastSteer = now;
    void this.walker.session?.steer({ x, z }).catch(() => {});
  }

  private ensureScene(): PlayScene | null {
    if (this.scene || this.slot.hidden) return this.scene;
    try {
      this.scene = new PlayScene(this.slot);
      this.input.wire(this.scene.canvas);
    } catch (e) {
      // The walker is simulated all the same: the buttons and keys still push it and move its flag.
      this.slot.hidden = true;
      this.panel.showNoView(errorText(e));
    }
    return this.scene;
  }
}
