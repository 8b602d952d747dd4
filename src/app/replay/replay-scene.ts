/**
 * The replay's 3D view: one ragdoll drawn from a recorded trajectory on the app's stage, a
 * follow camera on it, and a clock (the app's Playback) with play / pause / seek / speed.
 * Renders only while the replay is open.
 */
import * as THREE from 'three';
import type { TaskConfig } from '../../core/task.ts';
import { CameraRig } from '../camera.ts';
import type { GrowingMotion } from '../model/growing-motion.ts';
import { Playback } from '../model/playback.ts';
import { RagdollMeshes } from '../ragdoll-mesh.ts';
import { ScenarioDecor } from '../scenario/decor.ts';
import { createStage, type Quality, type Stage } from '../scene.ts';
import { acrossExtent, heading, layoutOffsets } from '../model/layout.ts';

const REPLAY_COLOR = new THREE.Color(0xffd166);

export class ReplayScene {
  private readonly stage: Stage;
  private readonly meshes: RagdollMeshes;
  readonly rig: CameraRig;
  readonly playback = new Playback();
  /** The task's ground, pushes and course (src/app/scenario). */
  private readonly decor: ScenarioDecor;
  private poses: Float32Array | null = null;
  private raf = 0;
  private last = 0;
  private readonly at = { a: 0, b: 0, alpha: 0 };
  private readonly lookAt = new THREE.Vector3();
  /**
   * A race (race.ts): several recordings side by side in lanes that never overlap (model/layout.ts),
   * on one clock; null: the one candidate of load(). Offsets: x, z per lane.
   */
  private raceTracks: Float32Array[] | null = null;
  private raceOffsets: Float32Array = new Float32Array(0);
  /** The recording still arriving that load() was given (follow()): its unsubscribe, null otherwise. */
  private growing: (() => void) | null = null;
  /** The frame (and blend) last drawn of that recording. */
  private heldAt = -1;
  /** Called every rendered frame with the clock's time (seconds) and frame. */
  onFrame: (time: number, frame: number) => void = () => {};

  readonly canvas: HTMLCanvasElement;

  /**
   * With keepBuffer, the canvas keeps the drawing buffer it came with (only the camera's aspect
   * follows the canvas's box; the browser scales the picture to it). Resizing a software
   * rasteriser's drawing buffer stalls the main thread for 0.3-1.5 s on a loaded 2-core machine,
   * once when the replay borrows the page's canvas and again when it gives it back, just when the
   * walker's first frame is awaited; the smaller buffer also draws each frame faster there.
   */
  private readonly keepBuffer: boolean;
  /** The canvas's box changed (or the replay restarted): read its size before the next frame. */
  private measure = true;

  /** On its own canvas, or on a renderer lent by the page (sharedGl in scene.ts), drawing into that one's canvas. */
  constructor(
    target: HTMLCanvasElement | THREE.WebGLRenderer,
    quality: Quality = 'high',
    opts: { keepBuffer?: boolean } = {},
  ) {
    this.stage = createStage(target, quality);
    const canvas = (this.canvas = this.stage.renderer.domElement);
    this.keepBuffer = opts.keepBuffer === true;
    if (this.keepBuffer && typeof ResizeObserver !== 'undefined')
      new ResizeObserver(() => {
        this.measure = true;
      }).observe(canvas);
    this.meshes = new RagdollMeshes(this.stage.scene, 1);
    this.meshes.setVisibleCount(1);
    this.meshes.setColor(0, REPLAY_COLOR);
    this.decor = new ScenarioDecor(this.stage.scene);
    this.rig = new CameraRig(this.stage.camera, canvas);
  }

  /** The first frame of a newly loaded trajectory is still to be drawn (then stamped on the canvas). */
  private stampPending = false;
  /**
   * Animation frames still to begin before that first frame is on screen (0: shown, or nothing
   * pending). A frame drawn in one animation frame is composited and swapped while the next one
   * waits, so the second one to begin after it finds it on screen (see firstShown).
   */
  private shownIn = 0;
  private shownWaiters: Array<() => void> = [];

  /** Whether a race is on screen (race()), until the next load(). */
  get racing(): boolean {
    return this.raceTracks !== null;
  }

  /**
   * Several recordings of one task side by side from their start, one lane each (in `colors`), on
   * one clock that runs to the longest; the camera follows the middle of the pack. The next load()
   * ends it. `lastFrame`: the longest track's last frame.
   */
  race(task: TaskConfig, tracks: readonly Float32Array[], lastFrame: number, colors: readonly THREE.Color[]): void {
    this.letGo();
    const n = tracks.length;
    this.stage.setZones(task);
    this.decor.load(task);
    this.raceTracks = tracks.slice();
    this.canvas.dataset.raceLanes = String(n);
    this.meshes.setVisibleCount(n);
    tracks.forEach((_, i) => this.meshes.setColor(i, colors[i % colors.length]));
    const head = heading(task.start, task.target);
    this.raceOffsets = layoutOffsets(
      'lanes',
      n,
      tracks.map((_, i) => i),
      head,
      undefined,
      tracks.map((t) => acrossExtent(t, task.start, head)),
    );
    this.poses = tracks[0];
    this.stampPending = true;
    this.shownIn = 0;
    const speed = this.playback.speed;
    this.playback.reset(n, task.stepHz, lastFrame);
    tracks.forEach((t, i) => this.playback.setTrack(i, t));
    this.playback.speed = speed;
    this.playback.paused = false;
    const offset = new THREE.Vector3().subVectors(this.stage.camera.position, this.rig.target);
    this.rig.target.set(task.start.x, 0.8, task.start.z);
    // Back far enough to take every lane in.
    const across = Math.max(...Array.from(this.raceOffsets).map(Math.abs), 1);
    offset.setLength(Math.max(offset.length(), 3 + across * 2));
    this.stage.camera.position.copy(this.rig.target).add(offset);
  }

  /**
   * Plays `m`'s frames as they arrive, the clock waiting at the last one in, and its whole
   * recording once it is done (`done` is called then); after load(task, m.poses, m.lastFrame).
   * The next load(), race() or clear() lets it go.
   */
  follow(m: GrowingMotion, done: () => void): void {
    const sync = () => {
      this.poses = m.poses;
      this.playback.setTrack(0, m.poses, m.frames);
      if (m.done) {
        this.growing?.();
        this.growing = null;
        this.playback.end(m.lastFrame);
        this.decor.track(m.poses);
        done();
      } else this.playback.bound = m.frames - 1;
    };
    this.heldAt = -1;
    this.growing = m.subscribe(sync);
    sync();
    // Its first frame waits for the episode's first steps: the stage's and the ragdoll's shaders
    // are compiled meanwhile, so that frame does not compile them (seconds on a software rasteriser).
    if (!m.done) void this.stage.renderer.compileAsync(this.stage.scene, this.stage.camera).catch(() => {});
  }

  private letGo(): void {
    this.growing?.();
    this.growing = null;
  }

  /** Shows a new trajectory from its start. Playing resumes unless paused. */
  load(task: TaskConfig, poses: Float32Array, steps: number): void {
    this.letGo();
    if (this.raceTracks) {
      this.raceTracks = null;
      delete this.canvas.dataset.raceLanes;
      this.meshes.setVisibleCount(1);
      this.meshes.setColor(0, REPLAY_COLOR);
    }
    this.stage.setZones(task);
    this.decor.load(task, poses);
    this.poses = poses;
    this.stampPending = true;
    this.shownIn = 0;
    const paused = this.playback.paused;
    const speed = this.playback.speed;
    this.playback.reset(1, task.stepHz, steps);
    this.playback.setTrack(0, poses);
    this.playback.paused = paused;
    this.playback.speed = speed;
    // Jump the camera to the new ragdoll rather than gliding across the arena.
    const px = poses[0],
      py = poses[1],
      pz = poses[2];
    const offset = new THREE.Vector3().subVectors(this.stage.camera.position, this.rig.target);
    this.rig.target.set(px, 0.8, pz);
    this.stage.camera.position.copy(this.rig.target).add(offset);
  }

  /**
   * Resolves once the loaded trajectory's first frame is on screen (the second animation frame
   * after it was drawn has begun: the browser does not begin one while a swap is pending, and on
   * a software rasteriser a swap can take 0.5-1 s), or when there is nothing to wait for: no
   * trajectory, the scene stopped or cleared, or the page hidden. Work that competes for the
   * CPU (the replay's check) waits for it, so the first frame is not slowed by it; with `maxMs`,
   * no longer than that (a frame slower than that is held up by more than the check).
   */
  firstShown(maxMs = Infinity): Promise<void> {
    // A hidden page begins no animation frames: nothing would be shown to wait for.
    if (!this.poses || !this.raf || (!this.stampPending && this.shownIn === 0) || this.canvas.ownerDocument.hidden)
      return Promise.resolve();
    return new Promise((resolve) => {
      this.shownWaiters.push(resolve);
      if (Number.isFinite(maxMs)) setTimeout(resolve, maxMs);
    });
  }

  private settleShown(): void {
    this.shownIn = 0;
    const w = this.shownWaiters;
    this.shownWaiters = [];
    for (const f of w) f();
  }

  clear(): void {
    this.letGo();
    this.settleShown();
    this.poses = null;
    if (this.raceTracks) {
      this.raceTracks = null;
      delete this.canvas.dataset.raceLanes;
      this.meshes.setVisibleCount(1);
      this.meshes.setColor(0, REPLAY_COLOR);
    }
    this.decor.clear();
    delete this.canvas.dataset.poseFrameAt;
    delete this.canvas.dataset.poseFrameShownAt;
    this.meshes.hide(0);
    this.meshes.commit();
  }

  get lastFrame(): number {
    return this.playback.lastFrame;
  }

  seek(frame: number): void {
    this.playback.frame = Math.max(0, Math.min(Math.round(frame), this.playback.lastFrame));
  }

  restart(): void {
    this.seek(0);
    this.playback.paused = false;
  }

  start(): void {
    this.rig.controls.enabled = true;
    this.measure = true;
    if (this.raf) return;
    this.last = performance.now();
    const loop = (now: number) => {
      this.raf = requestAnimationFrame(loop);
      const dt = (now - this.last) / 1000;
      this.last = now;
      this.frame(dt);
    };
    this.raf = requestAnimationFrame(loop);
  }

  stop(): void {
    // A lent canvas keeps this rig's listeners: they must not move this camera while the live view has it.
    this.rig.controls.enabled = false;
    if (this.raf) cancelAnimationFrame(this.raf);
    this.raf = 0;
    this.settleShown();
  }

  private frame(dt: number): void {
    if (this.shownIn > 0 && --this.shownIn === 0) {
      this.canvas.dataset.poseFrameShownAt = String(performance.now());
      performance.mark('ragdoll:replay-first-shown');
      this.settleShown();
    }
    if (!this.keepBuffer) this.stage.resize();
    else if (this.measure) {
      this.measure = false;
      const w = this.canvas.clientWidth,
        h = this.canvas.clientHeight;
      // A canvas the live view never sized (a link opened straight into its replay) still has the
      // default 300 x 150 buffer: drawn blocky, and a video of it that small. Size it once; this
      // comes while the first frames are awaited, and costs what the live view's own buffer does.
      const pr = this.stage.renderer.getPixelRatio();
      if (this.canvas.width * 2 < w * pr || this.canvas.height * 2 < h * pr) this.stage.resize();
      const cam = this.stage.camera;
      if (w > 0 && h > 0 && cam.aspect !== w / h) {
        cam.aspect = w / h;
        cam.updateProjectionMatrix();
      }
    }
    const pb = this.playback;
    let x = Number.NaN,
      y = 0,
      z = 0;
    const race = this.raceTracks;
    // Whether a ragdoll is drawn (not when its recording has no frame in yet: follow()).
    let drew = race !== null;
    if (race) {
      pb.advance(dt);
      let sx = 0,
        sz = 0,
        m = 0;
      race.forEach((t, i) => {
        if (!pb.sample(i, this.at)) return;
        this.meshes.writePose(
          i,
          t,
          this.at.a,
          this.at.b,
          this.at.alpha,
          this.raceOffsets[i * 2],
          this.raceOffsets[i * 2 + 1],
        );
        const p = this.meshes.pelvisPositions;
        sx += p[i * 3] - this.raceOffsets[i * 2];
        sz += p[i * 3 + 2] - this.raceOffsets[i * 2 + 1];
        m++;
      });
      this.meshes.commit();
      // The middle of the pack, where it was simulated (the lanes are centred on it).
      if (m > 0) {
        x = sx / m;
        y = 0.9;
        z = sz / m;
      }
      this.onFrame(pb.time, pb.frame);
    } else if (this.poses) {
      pb.advance(dt);
      drew = pb.sample(0, this.at);
      if (drew) {
        this.meshes.writePose(0, this.poses, this.at.a, this.at.b, this.at.alpha);
        // A recording still arriving has no path or pushes to draw yet (follow()).
        if (!this.growing) this.decor.frame(this.at.alpha < 0.5 ? this.at.a : this.at.b, this.poses);
        this.meshes.commit();
        const p = this.meshes.pelvisPositions;
        x = p[0];
        y = p[1];
        z = p[2];
      }
      this.onFrame(pb.time, pb.frame);
    }
    this.rig.update(dt, x, y, z);
    // A recording still arriving (follow()): no frame drawn before its first one is in, nor again
    // while the clock waits at the last one in; those frames would only take the cores its episode runs on.
    if (this.growing) {
      const at = drew ? this.at.a + this.at.alpha : -1;
      if (at < 0 || at === this.heldAt) return;
      this.heldAt = at;
    }
    this.lookAt.copy(this.rig.target);
    this.stage.aimSun(this.lookAt);
    this.stage.render();
    if (this.stampPending && this.poses && drew) {
      // When a ragdoll first stood on screen (performance.now()): the page's timings read it.
      this.stampPending = false;
      this.canvas.dataset.poseFrameAt = String(performance.now());
      performance.mark('ragdoll:replay-first-frame');
      this.shownIn = 2;
    }
  }
}
