/**
 * Play mode: one balance-controller genome simulated live in its own worker
 * (workers/play-service.ts), with no end, over the page. Push the walker (drag from a body part:
 * the push follows the drag; a click pushes with the default force; Space pushes from behind),
 * move its flag (drag it, or the arrow keys) and it turns and walks there, set its target speed,
 * reset. Nothing here is a replay: no record, no bit-for-bit check, and nothing is written to
 * the stored run; leaving returns to where the page was.
 *
 * Timing: the worker is asked for the physics steps wall-clock time has gone through, one call
 * in flight at a time, again as soon as an answer arrives (and at every drawn frame), so the
 * simulation keeps real time however often the page draws; when the worker cannot keep up, a
 * backlog beyond MAX_BACKLOG_STEPS is dropped (the walker runs slower than real time, it never
 * jumps) and the page says so, with the measured drawing and simulation rates.
 */
import * as THREE from 'three';
import { wrap, type Remote } from 'comlink';
import { PART } from '../../core/body/model.ts';
import { FRAME_FLOATS } from '../../core/body/pose.ts';
import { scenarioNames, scenarioTasks } from '../../core/scenario/scenarios.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { PlayFrame, PlayWorkerApi } from '../../workers/play-api.ts';
import { CameraRig } from '../camera.ts';
import { RagdollMeshes } from '../ragdoll-mesh.ts';
import { createStage, softwareRenderer, type Stage } from '../scene.ts';
import { CourseMarks } from '../scenario/course-marks.ts';
import { GroundMesh } from '../scenario/ground-mesh.ts';
import { PushArrows } from '../scenario/push-arrows.ts';
import { heading, pickPart, poleDistance, rayAtHeight } from './pick.ts';
import './play.css';

/** The page's default push: SIMBICON's walkers took 350 N for 0.2 s; the issue asks >= 150 N. */
export const DEFAULT_PUSH_NEWTONS = 200;
export const DEFAULT_PUSH_SECONDS = 0.2;
/** A drag pushes with this many newtons per metre dragged, up to MAX_DRAG_NEWTONS. */
const NEWTONS_PER_METRE = 400;
const MAX_DRAG_NEWTONS = 1500;
/** An arrow key moves the flag this far. */
const FLAG_STEP = 0.5;
/** Most steps asked of the worker at once; a larger backlog is dropped (slower than real time). */
const MAX_BACKLOG_STEPS = 30;
/** Below these the page says the machine cannot keep up. */
const MIN_FPS = 27,
  MIN_REAL_TIME = 0.9;
/**
 * Drawing below MIN_FPS, the view draws fewer pixels: its pixel ratio times PIXEL_STEP each
 * second, down to MIN_PIXEL_RATIO (never back up while open). A software rasteriser's frame cost
 * grows with the pixels: on 2 loaded cores in SwiftShader (scripts/play-tries.ts) play mode drew
 * 1-2 fps in a 1280 x 800 window and 28-30 fps in a 640 x 400 one.
 */
const PIXEL_STEP = 0.7,
  MIN_PIXEL_RATIO = 0.3;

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

/** Test and measurement hook (window.__ragdollPlay). */
export interface PlayHook {
  readonly open: boolean;
  readonly running: boolean;
  readonly step: number;
  readonly time: number;
  readonly fallen: boolean;
  readonly everFallen: boolean;
  readonly flag: { x: number; z: number };
  readonly pelvis: { x: number; y: number; z: number };
  /** The pelvis's forward direction on the ground (unit). */
  readonly heading: { x: number; z: number };
  /** Forward on the ground as the camera sees it (what the arrow keys move the flag along; unit). */
  readonly viewForward: { x: number; z: number };
  readonly fps: number;
  readonly realTime: number;
  readonly pushesApplied: number;
  /** Resets (and scenario restarts) since the page loaded. */
  readonly resets: number;
  readonly activePushes: number;
  /** Frames drawn with a push arrow on screen since the session started. */
  readonly arrowFrames: number;
  readonly zone: number;
  setFlag(x: number, z: number): void;
  pushFrom(side: 'behind' | 'left' | 'right'): void;
  /** What a press at these client coordinates would take hold of (nothing is pressed). */
  pickAt(clientX: number, clientY: number): 'flag' | 'part' | 'none';
  /** Client coordinates of a world point on the play canvas. */
  screenOf(x: number, y: number, z: number): { x: number; y: number };
}
declare global {
  interface Window {
    __ragdollPlay?: PlayHook;
  }
}

function h<K extends keyof HTMLElementTagNameMap>(
  doc: Document,
  tag: K,
  props: Record<string, string> = {},
  ...children: (Node | string)[]
): HTMLElementTagNameMap[K] {
  const el = doc.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'class') el.className = v;
    else if (k === 'text') el.textContent = v;
    else el.setAttribute(k, v);
  }
  el.append(...children);
  return el;
}

let instance: PlayView | null = null;

/** Opens play mode over the page (one at a time); `onClose` runs when it is left. */
export function openPlay(doc: Document, req: PlayRequest, onClose: () => void): Promise<void> {
  instance ??= new PlayView(doc);
  return instance.open(req, onClose);
}

/** Whether play mode covers the page (the live view then skips drawing). */
export function playIsOpen(): boolean {
  return !!instance && instance.isOpen;
}

class PlayView {
  private readonly el: HTMLElement;
  private readonly title: HTMLElement;
  private readonly canvas: HTMLCanvasElement;
  private readonly statusOut: HTMLElement;
  private readonly rateOut: HTMLElement;
  private readonly slowOut: HTMLElement;
  private readonly errorOut: HTMLElement;
  private readonly viewOut: HTMLElement;
  private readonly newtonsIn: HTMLInputElement;
  private readonly secondsIn: HTMLInputElement;
  private readonly speedOn: HTMLInputElement;
  private readonly speedIn: HTMLInputElement;
  private readonly speedOut: HTMLElement;
  private readonly scenarioSel: HTMLSelectElement;
  private readonly scenarioLabel: HTMLElement;
  private stage: Stage | null = null;
  private meshes: RagdollMeshes | null = null;
  private rig: CameraRig | null = null;
  private arrows: PushArrows | null = null;
  private ground: GroundMesh | null = null;
  private course: CourseMarks | null = null;
  private readonly raycaster = new THREE.Raycaster();
  private readonly ndc = new THREE.Vector2();

  private worker: Worker | null = null;
  private api: Remote<PlayWorkerApi> | null = null;
  private req: PlayRequest | null = null;
  /** The played scenario's task (no scenarios). */
  private task: TaskConfig | null = null;
  private onClose: () => void = () => {};
  isOpen = false;
  private ready = false;
  /** Bumped on every (re)start: answers of an older session are dropped. */
  private epoch = 0;

  // Clock and rates.
  private raf = 0;
  private lastDraw = 0;
  /** performance.now() the clock started at, and the seconds of backlog dropped since. */
  private clockOrigin = 0;
  private dropped = 0;
  /** Pushes of answers since the last drawn frame: each is drawn at least once. */
  private arrowsDue: PlayFrame['pushes'] = [];
  private asked = 0;
  private inflight = false;
  private frame: PlayFrame | null = null;
  private readonly pose = new Float32Array(FRAME_FLOATS);
  private fps = 0;
  /** The view's pixel ratio before drawFewerPixels lowered it (null: never lowered). */
  private fullPixelRatio: number | null = null;
  private realTime = 1;
  private rateSince = 0;
  private rateFrames = 0;
  private rateSteps = 0;
  private lastStep = 0;
  private slowSince = -1;

  // What the user did.
  private flag = { x: 0, z: 0 };
  private pushesApplied = 0;
  private arrowFrames = 0;
  private resets = 0;
  private everFallen = false;
  private drag:
    | { kind: 'flag' }
    | { kind: 'push'; part: number; from: THREE.Vector3; sx: number; sy: number; force: THREE.Vector3 }
    | null = null;
  private lastSteer = 0;
  private readonly minFrameMs: number;
  private infoTimer = 0;

  constructor(private readonly doc: Document) {
    const d = doc;
    this.title = h(d, 'h2', { class: 'replay-title' });
    const label = h(
      d,
      'span',
      {
        class: 'play-label',
        'data-testid': 'play-label',
        title:
          'Simulated now, in a worker of this page, from what you do: not a replay, not checked against any record, and never saved',
      },
      'LIVE · play mode · not a replay',
    );
    const leave = h(
      d,
      'button',
      { type: 'button', 'data-testid': 'play-leave', title: 'Leave play mode and return to where you were (Esc)' },
      'Leave play mode',
    );
    leave.addEventListener('click', () => this.close());
    this.canvas = h(d, 'canvas', {
      class: 'replay-canvas play-canvas',
      'data-testid': 'play-canvas',
      tabindex: '0',
      'aria-label': 'Live walker: drag from a body part to push it, drag the flag to move it',
    });
    this.statusOut = h(d, 'p', { class: 'play-status', 'data-testid': 'play-status', role: 'status' });
    this.rateOut = h(d, 'p', { class: 'play-rate', 'data-testid': 'play-rate' });
    this.slowOut = h(d, 'p', { class: 'play-slow', 'data-testid': 'play-slow', role: 'alert' });
    this.slowOut.hidden = true;
    this.errorOut = h(d, 'p', { class: 'play-error', 'data-testid': 'play-error', role: 'alert' });
    this.errorOut.hidden = true;
    this.viewOut = h(d, 'p', { class: 'play-slow', 'data-testid': 'play-no-view' });
    this.viewOut.hidden = true;

    this.newtonsIn = h(d, 'input', {
      type: 'number',
      min: '10',
      max: '1500',
      step: '10',
      value: String(DEFAULT_PUSH_NEWTONS),
      'data-testid': 'play-newtons',
      'aria-label': 'Push force (N)',
    });
    this.secondsIn = h(d, 'input', {
      type: 'number',
      min: '0.05',
      max: '1',
      step: '0.05',
      value: String(DEFAULT_PUSH_SECONDS),
      'data-testid': 'play-seconds',
      'aria-label': 'Push duration (s)',
    });
    const pushBtn = (side: 'behind' | 'left' | 'right', text: string, title: string) => {
      const b = h(d, 'button', { type: 'button', 'data-testid': `play-push-${side}`, title }, text);
      b.addEventListener('click', () => this.pushFrom(side));
      return b;
    };
    this.speedOn = h(d, 'input', { type: 'checkbox', 'data-testid': 'play-speed-on' });
    this.speedIn = h(d, 'input', {
      type: 'range',
      min: '0',
      max: '2',
      step: '0.05',
      value: '1',
      'data-testid': 'play-speed',
      'aria-label': 'Target speed (m/s)',
    });
    this.speedOut = h(d, 'output', { 'data-testid': 'play-speed-value' });
    const onSpeed = () => {
      this.showSpeed();
      void this.sendSpeed();
    };
    this.speedOn.addEventListener('change', onSpeed);
    this.speedIn.addEventListener('input', onSpeed);
    const reset = h(
      d,
      'button',
      {
        type: 'button',
        'data-testid': 'play-reset',
        title: "Back to the start: the spawn pose, the task's flag and speed (R)",
      },
      'Reset',
    );
    reset.addEventListener('click', () => void this.reset());
    const flagBack = h(
      d,
      'button',
      { type: 'button', 'data-testid': 'play-flag-back', title: 'Put the flag back where the task has it' },
      'Flag back',
    );
    flagBack.addEventListener('click', () => {
      if (this.task) this.moveFlag(this.task.target.x, this.task.target.z, true);
    });
    this.scenarioSel = h(d, 'select', { 'data-testid': 'play-scenario', 'aria-label': 'Scenario' });
    this.scenarioSel.addEventListener('change', () => void this.restart(Number(this.scenarioSel.value)));
    this.scenarioLabel = h(d, 'label', {}, 'Scenario ', this.scenarioSel);

    const help = h(
      d,
      'div',
      { class: 'play-help', 'data-testid': 'play-help' },
      h(d, 'h3', { text: 'How to play' }),
      h(
        d,
        'ul',
        {},
        h(
          d,
          'li',
          {},
          h(d, 'b', { text: 'Push: ' }),
          'drag from a body part; the push follows the drag (',
          String(NEWTONS_PER_METRE),
          ' N per metre, up to ',
          String(MAX_DRAG_NEWTONS),
          ' N) and acts for the duration below. A click on a part pushes it with the force below, away from you. ',
          h(d, 'kbd', { text: 'Space' }),
          ' pushes the pelvis from behind.',
        ),
        h(
          d,
          'li',
          {},
          h(d, 'b', { text: 'Flag: ' }),
          'drag the flag (its pole or its disc), or move it with the ',
          h(d, 'kbd', { text: '←' }),
          h(d, 'kbd', { text: '↑' }),
          h(d, 'kbd', { text: '→' }),
          h(d, 'kbd', { text: '↓' }),
          ' keys (',
          String(FLAG_STEP),
          ' m a press, as seen from the camera): the controller turns and walks there.',
        ),
        h(
          d,
          'li',
          {},
          h(d, 'b', { text: 'Camera: ' }),
          'drag empty space to orbit, right-drag to pan, scroll to zoom; it follows the walker.',
        ),
        h(d, 'li', {}, h(d, 'kbd', { text: 'R' }), ' resets, ', h(d, 'kbd', { text: 'Esc' }), ' leaves play mode.'),
      ),
      h(d, 'p', {
        class: 'note',
        text: 'Pushes are drawn as red arrows at the part while they act. What happens here is simulated live and is not recorded: the run is not changed.',
      }),
    );
    const side = h(
      d,
      'div',
      { class: 'replay-side play-side' },
      this.statusOut,
      this.rateOut,
      this.viewOut,
      this.slowOut,
      this.errorOut,
      this.scenarioLabel,
      h(d, 'h3', { text: 'Push the pelvis' }),
      h(
        d,
        'div',
        { class: 'play-row' },
        h(d, 'label', {}, 'force ', this.newtonsIn, ' N'),
        h(d, 'label', {}, 'for ', this.secondsIn, ' s'),
      ),
      h(
        d,
        'div',
        { class: 'play-row' },
        pushBtn('behind', 'From behind (Space)', 'Push the pelvis forward, from behind'),
        pushBtn('left', 'From the left', 'Push the pelvis toward its right'),
        pushBtn('right', 'From the right', 'Push the pelvis toward its left'),
      ),
      h(d, 'h3', { text: 'Target speed' }),
      h(
        d,
        'div',
        { class: 'play-row' },
        h(d, 'label', { title: "Off: the genome's own pace (no speed regulation)" }, this.speedOn, ' regulate'),
        this.speedIn,
        this.speedOut,
      ),
      h(d, 'div', { class: 'play-row' }, reset, flagBack),
      help,
    );
    this.el = h(
      d,
      'div',
      { class: 'replay-overlay play-overlay', 'data-testid': 'play-view', role: 'dialog', 'aria-label': 'Play mode' },
      h(d, 'div', { class: 'replay-head' }, h(d, 'div', { class: 'play-title' }, this.title, label), leave),
      h(d, 'div', { class: 'replay-body' }, h(d, 'div', { class: 'replay-stage' }, this.canvas), side),
    );
    this.el.hidden = true;
    d.body.append(this.el);

    this.minFrameMs = 1000 / (softwareRenderer() ? 30 : 60);
    this.wireCanvas();
    this.keys = this.keys.bind(this);
    this.installHook();
  }

  async open(req: PlayRequest, onClose: () => void): Promise<void> {
    if (this.isOpen) this.close();
    this.req = req;
    this.onClose = onClose;
    this.isOpen = true;
    this.el.hidden = false;
    this.title.textContent = `Play · ${req.label}`;
    const names = scenarioNames(req.task);
    this.scenarioLabel.hidden = names.length < 2;
    this.scenarioSel.replaceChildren(
      ...names.map((n, i) => h(this.doc, 'option', { value: String(i), text: `${i} · ${n}` })),
    );
    this.scenarioSel.value = String(req.scenario ?? 0);
    this.doc.defaultView?.addEventListener('keydown', this.keys, true);
    this.ensureScene();
    this.canvas.focus({ preventScroll: true });
    this.raf = requestAnimationFrame((t) => this.loop(t));
    this.infoTimer = window.setInterval(() => this.showInfo(), 250);
    await this.restart(req.scenario ?? 0);
  }

  close(): void {
    if (!this.isOpen) return;
    this.isOpen = false;
    this.epoch++;
    cancelAnimationFrame(this.raf);
    this.raf = 0;
    clearInterval(this.infoTimer);
    this.doc.defaultView?.removeEventListener('keydown', this.keys, true);
    this.stopWorker();
    this.el.hidden = true;
    const cb = this.onClose;
    this.onClose = () => {};
    cb();
  }

  /** A fresh worker and session on scenario `scenario`. */
  private async restart(scenario: number): Promise<void> {
    const req = this.req!;
    const my = ++this.epoch;
    this.stopWorker();
    this.ready = false;
    this.frame = null;
    this.errorOut.hidden = true;
    const task = (this.task = scenarioTasks(req.task)[scenario]);
    this.resetUi(task);
    this.statusOut.textContent = 'starting the live simulation …';
    const worker = (this.worker = new Worker(new URL('../../workers/play-worker.browser.ts', import.meta.url), {
      type: 'module',
      name: 'ragdoll-play',
    }));
    worker.addEventListener('error', (e) => {
      e.preventDefault();
      this.fail(`the play worker failed: ${e.message || 'error while loading or running it'}`);
    });
    this.api = wrap<PlayWorkerApi>(worker);
    try {
      await this.api.start(req.engine, req.task, req.genome.slice(), scenario);
    } catch (e) {
      if (my === this.epoch) this.fail(e instanceof Error ? e.message : String(e));
      return;
    }
    if (my !== this.epoch) return;
    await this.sendSpeed();
    this.clockStart();
    this.ready = true;
  }

  private async reset(): Promise<void> {
    if (!this.api || !this.task) return;
    const my = ++this.epoch;
    this.ready = false;
    await this.api.reset();
    if (my !== this.epoch) return;
    this.resetUi(this.task);
    await this.sendSpeed();
    this.frame = null;
    this.inflight = false;
    this.clockStart();
    this.ready = true;
    this.resets++;
  }

  private resetUi(task: TaskConfig): void {
    this.flag = { x: task.target.x, z: task.target.z };
    const v = task.encoding.targetSpeed;
    this.speedOn.checked = v !== undefined;
    this.speedIn.value = String(v ?? 1);
    this.showSpeed();
    this.everFallen = false;
    this.pushesApplied = 0;
    this.arrowFrames = 0;
    this.stage?.setZones(task);
    this.ground?.set(task);
    this.course?.set(task);
    this.course?.showWaypoints();
    this.arrows?.hide();
    // The spawn pose until the first answer (the worker's first frame replaces it).
    this.pose.fill(0);
  }

  private clockStart(): void {
    this.clockOrigin = performance.now();
    this.dropped = 0;
    this.arrowsDue = [];
    this.asked = 0;
    this.inflight = false;
    this.lastStep = 0;
    this.rateSince = performance.now();
    this.rateFrames = 0;
    this.rateSteps = 0;
    this.slowSince = -1;
  }

  private stopWorker(): void {
    const w = this.worker,
      api = this.api;
    this.worker = null;
    this.api = null;
    this.ready = false;
    if (api) void api.stop().catch(() => {});
    w?.terminate();
  }

  private fail(message: string): void {
    this.ready = false;
    this.errorOut.hidden = false;
    this.errorOut.textContent = `Play mode could not go on: ${message}`;
    this.statusOut.textContent = 'stopped';
  }

  private ensureScene(): void {
    if (this.stage) return;
    try {
      this.stage = createStage(this.canvas, softwareRenderer() ? 'low' : 'high');
    } catch (e) {
      // The walker is simulated all the same: the buttons and keys still push it and move its flag.
      this.canvas.hidden = true;
      this.viewOut.hidden = false;
      this.viewOut.textContent = `The 3D view is off (WebGL could not start: ${e instanceof Error ? e.message : String(e)}); the walker is still simulated live: the buttons and keys push it and move its flag (the arrow keys as seen from behind it).`;
      return;
    }
    this.meshes = new RagdollMeshes(this.stage.scene, 1);
    this.meshes.setVisibleCount(1);
    this.meshes.setColor(0, new THREE.Color(0x7fdbff));
    this.rig = new CameraRig(this.stage.camera, this.canvas);
    this.arrows = new PushArrows(this.stage.scene);
    this.ground = new GroundMesh(this.stage.scene);
    this.course = new CourseMarks(this.stage.scene);
  }

  // ---- the loop ----

  private loop(now: number): void {
    if (!this.isOpen) return;
    this.raf = requestAnimationFrame((t) => this.loop(t));
    if (now - this.lastDraw < this.minFrameMs - 2) return;
    const dt = Math.min(0.25, Math.max(0, (now - this.lastDraw) / 1000));
    this.lastDraw = now;
    if (this.ready) this.ask();
    this.draw(dt);
    this.rateFrames++;
    const span = now - this.rateSince;
    if (span >= 1000) {
      this.fps = (this.rateFrames * 1000) / span;
      const steps = this.rateSteps;
      this.realTime = this.task ? steps / this.task.stepHz / (span / 1000) : 1;
      this.rateFrames = 0;
      this.rateSteps = 0;
      this.rateSince = now;
      if (this.ready && this.stage && this.fps < MIN_FPS) this.drawFewerPixels(this.stage);
      const slow = this.ready && ((!!this.stage && this.fps < MIN_FPS) || this.realTime < MIN_REAL_TIME);
      this.slowSince = slow ? (this.slowSince < 0 ? now : this.slowSince) : -1;
    }
  }

  /** One step down in drawing resolution (stage.resize() applies it at the next frame). */
  private drawFewerPixels(stage: Stage): void {
    const pr = stage.renderer.getPixelRatio();
    if (pr <= MIN_PIXEL_RATIO) return;
    this.fullPixelRatio ??= pr;
    stage.renderer.setPixelRatio(Math.max(MIN_PIXEL_RATIO, pr * PIXEL_STEP));
  }

  /** Asks the worker for the steps real time has gone through (one call in flight). */
  private ask(): void {
    if (this.inflight || !this.api || !this.task) return;
    const hz = this.task.stepHz;
    let due = Math.floor(((performance.now() - this.clockOrigin) / 1000 - this.dropped) * hz) - this.asked;
    if (due > MAX_BACKLOG_STEPS) {
      // Behind: drop the backlog rather than fast-forward (the walker slows, it never jumps).
      this.dropped += (due - MAX_BACKLOG_STEPS) / hz;
      due = MAX_BACKLOG_STEPS;
    }
    if (due <= 0) return;
    this.asked += due;
    this.inflight = true;
    const my = this.epoch;
    this.api.advance(due).then(
      (f) => {
        if (my !== this.epoch) return;
        this.inflight = false;
        this.onFrame(f);
        if (this.ready) this.ask();
      },
      (e) => {
        if (my !== this.epoch) return;
        this.inflight = false;
        this.fail(e instanceof Error ? e.message : String(e));
      },
    );
  }

  private onFrame(f: PlayFrame): void {
    this.rateSteps += f.step - this.lastStep;
    // Every 6 steps (0.1 s at 60 Hz) a point of the path walked.
    const o = PART.pelvis * 7;
    if (Math.floor(f.step / 6) !== Math.floor(this.lastStep / 6) || this.lastStep === 0)
      this.course?.addPathPoint(f.pose[o], 0.02, f.pose[o + 2]);
    this.lastStep = f.step;
    this.frame = f;
    this.pose.set(f.pose);
    if (f.pushes.length > 0) this.arrowsDue = this.arrowsDue.concat(f.pushes);
    if (f.fallen) this.everFallen = true;
    this.course?.highlight(f.zone);
  }

  private draw(dt: number): void {
    const { stage, meshes, rig } = this;
    if (!stage || !meshes || !rig) return;
    let x = Number.NaN,
      y = 0,
      z = 0;
    if (this.frame) {
      meshes.writePose(0, this.pose, 0, 0, 0);
      meshes.commit();
      const p = meshes.pelvisPositions;
      x = p[0];
      y = p[1];
      z = p[2];
      const pushes = this.arrowsDue.length > 0 ? this.arrowsDue : this.frame.pushes;
      this.arrows!.show(pushes, this.pose);
      if (pushes.length > 0) this.arrowFrames++;
      this.arrowsDue = [];
      if (this.drag?.kind === 'push')
        this.arrows!.preview(
          { part: this.drag.part, fx: this.drag.force.x, fy: this.drag.force.y, fz: this.drag.force.z },
          this.pose,
        );
      else this.arrows!.preview(null, null);
    } else {
      meshes.hide(0);
      meshes.commit();
    }
    rig.update(dt, x, y, z);
    stage.aimSun(rig.target);
    stage.resize();
    stage.render();
  }

  private showInfo(): void {
    const f = this.frame,
      t = this.task;
    if (!t) return;
    if (f && this.ready) {
      const state = f.fallen ? 'fallen: press Reset (R)' : 'upright';
      const zone =
        t.waypoints && f.zone < t.waypoints.length
          ? ` · heading for waypoint ${f.zone + 1} of ${t.waypoints.length}`
          : '';
      this.statusOut.textContent = `t = ${(f.step / t.stepHz).toFixed(1)} s · ${state}${zone} · flag at (${this.flag.x.toFixed(1)}, ${this.flag.z.toFixed(1)}) · ${this.pushesApplied} push${this.pushesApplied === 1 ? '' : 'es'}`;
      this.el.dataset.state = f.fallen ? 'fallen' : 'upright';
    }
    const lowered =
      this.stage && this.fullPixelRatio
        ? ` at ${Math.round((100 * this.stage.renderer.getPixelRatio()) / this.fullPixelRatio)} % resolution`
        : '';
    this.rateOut.textContent = `${this.stage ? `drawing ${this.fps.toFixed(0)} fps${lowered} · ` : ''}simulating at ${(this.realTime * 100).toFixed(0)} % of real time`;
    const slow = this.slowSince >= 0 && performance.now() - this.slowSince > 2000;
    this.slowOut.hidden = !slow;
    if (slow)
      this.slowOut.textContent = `This machine cannot keep up with play mode: ${this.fps < MIN_FPS ? `it draws ${this.fps.toFixed(0)} frames a second (30 wanted)` : ''}${this.fps < MIN_FPS && this.realTime < MIN_REAL_TIME ? ' and ' : ''}${this.realTime < MIN_REAL_TIME ? `the walker runs at ${(this.realTime * 100).toFixed(0)} % of real time` : ''}.`;
  }

  // ---- actions ----

  private pushForce(): { newtons: number; seconds: number } {
    const n = Number(this.newtonsIn.value),
      s = Number(this.secondsIn.value);
    return {
      newtons: n >= 10 && n <= MAX_DRAG_NEWTONS ? n : DEFAULT_PUSH_NEWTONS,
      seconds: s > 0 && s <= 1 ? s : DEFAULT_PUSH_SECONDS,
    };
  }

  /** The default push on the pelvis, along the walker's heading (behind) or across it. */
  pushFrom(side: 'behind' | 'left' | 'right'): void {
    if (!this.frame) return;
    const hd = heading(this.pose, PART.pelvis);
    const { newtons } = this.pushForce();
    // Heading (hx, hz); its right is (-hz, hx) (core/control/balance.ts right()).
    const dx = side === 'behind' ? hd.x : side === 'left' ? -hd.z : hd.z;
    const dz = side === 'behind' ? hd.z : side === 'left' ? hd.x : -hd.x;
    this.applyPush(PART.pelvis, dx * newtons, 0, dz * newtons);
  }

  private applyPush(part: number, fx: number, fy: number, fz: number): void {
    if (!this.api || !this.ready) return;
    const n = Math.hypot(fx, fy, fz);
    if (n > MAX_DRAG_NEWTONS) {
      fx *= MAX_DRAG_NEWTONS / n;
      fy *= MAX_DRAG_NEWTONS / n;
      fz *= MAX_DRAG_NEWTONS / n;
    }
    const my = this.epoch;
    this.pushesApplied++;
    void this.api.push(part, { x: fx, y: fy, z: fz }, this.pushForce().seconds).catch((e) => {
      if (my === this.epoch) this.fail(e instanceof Error ? e.message : String(e));
    });
  }

  /** Moves the flag; `send` false while a drag goes on (sent at most 10 times a second). */
  moveFlag(x: number, z: number, send = true): void {
    if (!this.task || !Number.isFinite(x) || !Number.isFinite(z)) return;
    this.flag = { x, z };
    this.stage?.setZones({ ...this.task, target: { ...this.task.target, x, z } });
    // The controller now heads for this flag alone: the course is over.
    this.course?.hideWaypoints();
    const now = performance.now();
    if (!send && now - this.lastSteer < 100) return;
    this.lastSteer = now;
    const my = this.epoch;
    void this.api?.steer({ x, z }).catch((e) => {
      if (my === this.epoch) this.fail(e instanceof Error ? e.message : String(e));
    });
  }

  private showSpeed(): void {
    this.speedIn.disabled = !this.speedOn.checked;
    this.speedOut.textContent = this.speedOn.checked ? `${Number(this.speedIn.value).toFixed(2)} m/s` : 'its own pace';
  }

  private async sendSpeed(): Promise<void> {
    await this.api?.steer(null, this.speedOn.checked ? Number(this.speedIn.value) : null);
  }

  // ---- input ----

  private rayAt(clientX: number, clientY: number): THREE.Ray {
    const r = this.canvas.getBoundingClientRect();
    this.ndc.set(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(this.ndc, this.stage!.camera);
    return this.raycaster.ray;
  }

  /**
   * What a press at a client point takes hold of: whichever is nearer the camera, the flag's pole
   * or a body part; the flag's disc on the ground only where no part is hit.
   */
  private pickAt(
    clientX: number,
    clientY: number,
  ): { kind: 'flag' } | { kind: 'part'; part: number; point: THREE.Vector3 } | { kind: 'none' } {
    if (!this.stage) return { kind: 'none' };
    const ray = this.rayAt(clientX, clientY);
    const hit = pickPart(ray, this.pose);
    const pole = poleDistance(ray, this.flag.x, this.flag.z, 0.12);
    if (pole !== null && (!hit || pole < hit.distance)) return { kind: 'flag' };
    if (hit) return { kind: 'part', part: hit.part, point: hit.point };
    const onGround = rayAtHeight(ray, 0);
    const r = Math.max(0.4, this.task?.target.radius ?? 0.5);
    if (onGround && Math.hypot(onGround.x - this.flag.x, onGround.z - this.flag.z) < r) return { kind: 'flag' };
    return { kind: 'none' };
  }

  private wireCanvas(): void {
    const c = this.canvas;
    c.addEventListener('pointerdown', (e) => {
      if (e.button !== 0 || !this.stage || !this.frame) return;
      const pick = this.pickAt(e.clientX, e.clientY);
      if (pick.kind === 'flag') this.drag = { kind: 'flag' };
      else if (pick.kind === 'part')
        this.drag = {
          kind: 'push',
          part: pick.part,
          from: pick.point,
          sx: e.clientX,
          sy: e.clientY,
          force: new THREE.Vector3(),
        };
      else return;
      // The drag is ours, not the orbit's.
      this.rig!.controls.enabled = false;
      c.setPointerCapture(e.pointerId);
      e.preventDefault();
    });
    c.addEventListener('pointermove', (e) => {
      const d = this.drag;
      if (!d) return;
      const ray = this.rayAt(e.clientX, e.clientY);
      if (d.kind === 'flag') {
        const p = rayAtHeight(ray, 0);
        if (p) this.moveFlag(p.x, p.z, false);
      } else {
        const p = rayAtHeight(ray, d.from.y);
        if (p) d.force.subVectors(p, d.from).multiplyScalar(NEWTONS_PER_METRE).clampLength(0, MAX_DRAG_NEWTONS);
      }
    });
    const end = (e: PointerEvent) => {
      const d = this.drag;
      if (!d) return;
      this.drag = null;
      this.rig!.controls.enabled = true;
      if (c.hasPointerCapture(e.pointerId)) c.releasePointerCapture(e.pointerId);
      if (e.type === 'pointercancel') return;
      if (d.kind === 'flag') {
        this.moveFlag(this.flag.x, this.flag.z, true);
        return;
      }
      if (Math.hypot(e.clientX - d.sx, e.clientY - d.sy) < 6 || d.force.lengthSq() < 1) {
        // A click: the default force, away from the camera (horizontally).
        const dir = new THREE.Vector3().subVectors(d.from, this.stage!.camera.position).setY(0).normalize();
        const n = this.pushForce().newtons;
        this.applyPush(d.part, dir.x * n, 0, dir.z * n);
      } else this.applyPush(d.part, d.force.x, d.force.y, d.force.z);
    };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', end);
  }

  private keys(e: KeyboardEvent): void {
    if (!this.isOpen || e.altKey || e.ctrlKey || e.metaKey) return;
    const t = e.target;
    const typing =
      (t instanceof HTMLInputElement && (t.type === 'number' || t.type === 'range')) || t instanceof HTMLSelectElement;
    if (e.key === 'Escape') {
      this.stopKey(e);
      this.close();
      return;
    }
    if (typing) return;
    if (e.key === ' ') {
      this.stopKey(e);
      this.pushFrom('behind');
      return;
    }
    if (e.key === 'r' || e.key === 'R') {
      this.stopKey(e);
      void this.reset();
      return;
    }
    const arrows: Record<string, [number, number]> = {
      ArrowUp: [1, 0],
      ArrowDown: [-1, 0],
      ArrowLeft: [0, -1],
      ArrowRight: [0, 1],
    };
    const a = arrows[e.key];
    if (!a) return;
    this.stopKey(e);
    const fwd = this.viewForward();
    const right = new THREE.Vector3(-fwd.z, 0, fwd.x);
    this.moveFlag(
      this.flag.x + FLAG_STEP * (a[0] * fwd.x + a[1] * right.x),
      this.flag.z + FLAG_STEP * (a[0] * fwd.z + a[1] * right.z),
      true,
    );
  }

  /** Forward on the ground as the camera sees it (without a 3D view: as seen from behind the walker); unit. */
  private viewForward(): THREE.Vector3 {
    const fwd = new THREE.Vector3();
    if (this.stage) this.stage.camera.getWorldDirection(fwd);
    else {
      const hd = heading(this.pose, PART.pelvis);
      fwd.set(hd.x, 0, hd.z);
    }
    fwd.setY(0);
    if (fwd.lengthSq() < 1e-9) fwd.set(1, 0, 0);
    return fwd.normalize();
  }

  private stopKey(e: KeyboardEvent): void {
    // Keys of play mode are not the replay's underneath (candidate steps, play / pause).
    e.preventDefault();
    e.stopImmediatePropagation();
  }

  private installHook(): void {
    const self = this;
    window.__ragdollPlay = {
      get open() {
        return self.isOpen;
      },
      get running() {
        return self.ready && !!self.frame;
      },
      get step() {
        return self.frame?.step ?? 0;
      },
      get time() {
        return self.frame && self.task ? self.frame.step / self.task.stepHz : 0;
      },
      get fallen() {
        return self.frame?.fallen ?? false;
      },
      get everFallen() {
        return self.everFallen;
      },
      get flag() {
        return { ...self.flag };
      },
      get pelvis() {
        const o = PART.pelvis * 7;
        return { x: self.pose[o], y: self.pose[o + 1], z: self.pose[o + 2] };
      },
      get heading() {
        return heading(self.pose, PART.pelvis);
      },
      get viewForward() {
        const f = self.viewForward();
        return { x: f.x, z: f.z };
      },
      get fps() {
        return self.fps;
      },
      get realTime() {
        return self.realTime;
      },
      get pushesApplied() {
        return self.pushesApplied;
      },
      get resets() {
        return self.resets;
      },
      get activePushes() {
        return self.frame?.pushes.length ?? 0;
      },
      get arrowFrames() {
        return self.arrowFrames;
      },
      get zone() {
        return self.frame?.zone ?? 0;
      },
      setFlag: (x, z) => self.moveFlag(x, z, true),
      pushFrom: (side) => self.pushFrom(side),
      pickAt: (x, y) => self.pickAt(x, y).kind,
      screenOf(x, y, z) {
        const v = new THREE.Vector3(x, y, z).project(self.stage!.camera);
        const r = self.canvas.getBoundingClientRect();
        return { x: r.left + ((v.x + 1) / 2) * r.width, y: r.top + ((1 - v.y) / 2) * r.height };
      },
    };
  }
}
