/**
 * The 3D view of what the controller shows: per frame it advances the playback clock, writes
 * every ragdoll's interpolated pose into the instanced meshes, moves the selection ring and the
 * follow camera, and renders. Colours and outlines change only when the shown set changes
 * (`shown.version`), not per frame; the frame path allocates nothing.
 *
 * Layouts (model/layout.ts) draw the candidates side by side (lanes, grid) or where they were
 * simulated (overlap), and the show set draws the best only, the best and the elites, or all:
 * offsets are added when drawing, the recordings are never changed. The follow camera tracks
 * the followed candidate's simulated motion (the pack's centre moves with it), so switching
 * layouts does not swing the view sideways.
 */
import * as THREE from 'three';
import { CameraRig, type CameraMode } from './camera.ts';
import type { EvolveController, Shown } from './model/evolve-controller.ts';
import { RagdollMeshes } from './ragdoll-mesh.ts';
import { ScenarioDecor } from './scenario/decor.ts';
import type { TaskConfig } from '../core/task.ts';
import { createStage, sharedGl, type Quality, type Stage } from './scene.ts';
import { standingPose } from './model/standing.ts';
import { LiveGhost } from './live-ghost.ts';
import { LiveLabels } from './live-labels.ts';
import { baseColor, COLOR_SELECTED, paintShown } from './live-colors.ts';
import {
  heading,
  layoutOffsets,
  layoutRadius,
  nearestSlot,
  TrackExtents,
  visibleSlots,
  type Layout,
  type ShowSet,
} from './model/layout.ts';

/** Lowest angle (radians above the ground) the camera looks down at lanes and grids from, when it frames them. */
const MIN_ELEVATION = (38 * Math.PI) / 180;

/** How far (px) from a ragdoll's pelvis on screen a click still selects it. */
const PICK_RADIUS_PX = 36;

export class LiveView {
  private readonly canvas: HTMLCanvasElement;
  /** The candidate numbers over the ragdolls (setLabels: live-labels.ts). */
  private readonly labels: LiveLabels;
  readonly stage: Stage;
  readonly rig: CameraRig;
  private readonly meshes: RagdollMeshes;
  /** The shown task's ground, pushes and course, and the followed candidate's path (src/app/scenario). */
  private readonly decor: ScenarioDecor;
  /**
   * The decor's own node (a nested scene: the decor's parts add themselves to a scene), moved with
   * the followed candidate's layout offset so its path, pushes and flags stay on it in lanes and grids.
   */
  private readonly decorRoot = new THREE.Scene();
  private readonly ring: THREE.Mesh;
  private readonly raycaster = new THREE.Raycaster();
  private readonly ndc = new THREE.Vector2();
  private readonly sample = { a: 0, b: 0, alpha: 0 };
  private drawn = new Uint8Array(0);
  private shownRef: Shown | null = null;
  private shownVersion = -1;
  private zonesTask: unknown = null;
  /** Slot the user clicked (-1: follow the best). Cleared when a new set of ragdolls is shown. */
  selected = -1;
  /** The body standing at the start while nothing has run yet (null: not shown). */
  private standing: Float32Array | null = null;
  /** Something on screen changed since the last render (camera, poses, colours, size). */
  private dirty = true;
  private lastTime = -1;
  /** Mean cost of a render (ms, smoothed): the page paces its frames by it. */
  renderMs = 0;
  private layoutValue: Layout = 'lanes';
  private showValue: ShowSet = 'all';
  /** The drawn slots (ascending) and their ground offsets (x, z per slot), for the shown set as last laid out. */
  private visible: number[] = [];
  private offsets = new Float32Array(32);
  /** Layout, show set or best slot changed: lay out again on the next frame. */
  private relayout = true;
  /** Ground radius last framed by the camera (0: frame on the next layout). */
  private framedRadius = 0;
  /** The previous best, translucent (the Ghost toggle: live-ghost.ts). */
  private readonly ghost: LiveGhost;
  /** Per slot, how far its recording strays across the heading (lanes widen for it). */
  private readonly extents = new TrackExtents();

  constructor(
    canvas: HTMLCanvasElement,
    private readonly controller: EvolveController,
    quality: Quality = 'high',
  ) {
    this.stage = createStage(canvas, quality);
    this.canvas = canvas;
    this.labels = new LiveLabels(canvas);
    // The replay borrows this renderer (and its canvas) while it is open.
    sharedGl.renderer ??= this.stage.renderer;
    this.rig = new CameraRig(this.stage.camera, canvas);
    this.ghost = new LiveGhost(this.stage.scene, canvas, this.labels.el);
    const toggle = canvas.ownerDocument.getElementById('show-ghost') as HTMLInputElement | null;
    toggle?.addEventListener('change', () => this.setGhost(toggle.checked));
    this.meshes = new RagdollMeshes(this.stage.scene, 16);
    this.ring = new THREE.Mesh(
      // Wide and opaque: the selected ragdoll is found at a glance among sixteen.
      new THREE.RingGeometry(0.34, 0.5, 48),
      new THREE.MeshBasicMaterial({ color: COLOR_SELECTED, transparent: true, opacity: 0.95, depthWrite: false }),
    );
    this.ring.rotation.x = -Math.PI / 2;
    this.ring.visible = false;
    this.stage.scene.add(this.ring);
    this.stage.scene.add(this.decorRoot);
    this.decor = new ScenarioDecor(this.decorRoot);
    this.rig.controls.addEventListener('change', () => {
      this.dirty = true;
    });
    if (typeof ResizeObserver !== 'undefined')
      new ResizeObserver(() => {
        this.dirty = true;
      }).observe(canvas);
  }

  /** Shows a task's zones while nothing runs (the settings' task, before Evolve). */
  previewTask(task: TaskConfig): void {
    if (this.controller.busy) return;
    this.zonesTask = task;
    this.stage.setZones(task);
    this.decor.load(task);
    this.decorRoot.position.set(0, 0, 0);
    this.standing = standingPose(task);
    this.dirty = true;
  }

  /** The canvas is lent to the replay (true) or back (false): this camera ignores the pointer meanwhile. */
  setLent(lent: boolean): void {
    this.rig.controls.enabled = !lent;
    this.dirty = true;
  }

  setCameraMode(mode: CameraMode): void {
    this.rig.mode = mode;
    this.dirty = true;
  }

  get layout(): Layout {
    return this.layoutValue;
  }
  get show(): ShowSet {
    return this.showValue;
  }

  /** How the candidates are placed on screen; the camera steps back to take them all in. */
  setLayout(layout: Layout): void {
    if (layout === this.layoutValue) return;
    this.layoutValue = layout;
    this.relayout = true;
    this.framedRadius = 0;
    this.dirty = true;
  }

  /** Which candidates are drawn. A selected candidate no longer drawn is let go (the best is followed). */
  setShow(show: ShowSet): void {
    if (show === this.showValue) return;
    this.showValue = show;
    this.relayout = true;
    this.framedRadius = 0;
    this.dirty = true;
  }

  /** Slots drawn now (in the show set and with a pose on screen). For tests. */
  drawnSlots(): number[] {
    return this.visible.filter((s) => this.drawn[s] === 1);
  }

  /** The slot the camera follows and the info panel describes. */
  get focusSlot(): number {
    const s = this.controller.shown;
    if (this.selected >= 0 && this.selected < s.candidate.length) return this.selected;
    return s.bestSlot >= 0 ? s.bestSlot : s.candidate.length > 0 ? 0 : -1;
  }

  /** Selects the ragdoll under a click (client coordinates); a click on nothing returns to following the best. */
  pickAt(clientX: number, clientY: number): number {
    const rect = this.stage.renderer.domElement.getBoundingClientRect();
    this.ndc.set(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(this.ndc, this.stage.camera);
    let hit = this.meshes.pick(this.raycaster);
    // A miss near a figure still picks it: the nearest drawn pelvis within PICK_RADIUS_PX (a
    // 15-20 px figure is a small target, most of all on a touch screen).
    if (hit < 0)
      hit = nearestSlot(this.drawnSlots(), (slot) => this.screenPosition(slot), clientX, clientY, PICK_RADIUS_PX);
    this.select(hit);
    return this.selected;
  }

  /** Selects a slot (-1: none, the best is followed). */
  select(slot: number): void {
    this.selected = slot;
    this.shownVersion = -1; // re-colour (selection ring) on the next frame
    this.dirty = true;
    this.markSelection();
  }

  /**
   * The generation on screen and the selected candidate (-1: none) with what it is, on the canvas
   * (data-generation, data-selected, data-selected-kind): one read gives both, as the view has them
   * (the text over the scene follows only once a frame is drawn). For tests.
   */
  private markSelection(): void {
    const s = this.shownRef,
      d = this.canvas.dataset;
    const slot = this.selected;
    const on = s && slot >= 0 && slot < s.candidate.length;
    d.generation = s && s.kind !== 'none' ? String(s.generation) : '-1';
    d.selected = on ? String(s.candidate[slot]) : '-1';
    d.selectedKind = on ? (slot === s.bestSlot ? 'best' : s.elite[slot] ? 'elite' : 'child') : '';
  }

  /**
   * The keyboard's selection: the next (+1) or previous (-1) drawn candidate, from the selected one
   * (or the followed best), wrapping around.
   */
  selectStep(d: 1 | -1): number {
    const drawn = this.drawnSlots();
    if (drawn.length === 0) return -1;
    const at = drawn.indexOf(this.focusSlot);
    this.select(drawn[at < 0 ? 0 : (at + d + drawn.length) % drawn.length]);
    return this.selected;
  }

  /** Where slot `slot`'s pelvis is on screen (client coordinates), or null if it is not drawn. For tests. */
  screenPosition(slot: number): { x: number; y: number } | null {
    if (slot < 0 || slot >= this.meshes.count || !this.drawn[slot]) return null;
    const p = this.meshes.pelvisPositions;
    const v = new THREE.Vector3(p[slot * 3], p[slot * 3 + 1], p[slot * 3 + 2]).project(this.stage.camera);
    const rect = this.stage.renderer.domElement.getBoundingClientRect();
    return { x: rect.left + ((v.x + 1) / 2) * rect.width, y: rect.top + ((1 - v.y) / 2) * rect.height };
  }

  /** One animation frame: dt in seconds of wall time. Renders only when something moved; returns whether it rendered. */
  frame(dt: number): boolean {
    const { controller, meshes, stage } = this;
    const shown = controller.shown;
    if (shown.kind === 'none' && this.standing) return this.frameStanding(dt, this.standing);
    if (shown !== this.shownRef) this.onNewShown(shown);
    if (shown.version !== this.shownVersion) {
      this.recolor(shown);
      this.relayout = true;
      this.dirty = true;
    }
    const pb = controller.playback;
    if (this.layoutValue === 'lanes') this.measureTracks(shown);
    if (this.relayout) this.layOut(shown);

    pb.advance(dt);
    const n = Math.min(pb.count, meshes.count);
    const off = this.offsets;
    for (const i of this.visible) {
      if (i >= n) continue;
      const poses = pb.tracks[i];
      if (poses && pb.sample(i, this.sample)) {
        meshes.writePose(i, poses, this.sample.a, this.sample.b, this.sample.alpha, off[i * 2], off[i * 2 + 1]);
        // A ragdoll appearing (its recording arrived, or it was laid out again) is a change even while the clock stands.
        if (!this.drawn[i]) {
          this.drawn[i] = 1;
          this.dirty = true;
        }
      } else if (this.drawn[i]) {
        meshes.hide(i);
        this.drawn[i] = 0;
        this.dirty = true;
      }
    }
    meshes.commit();
    const b = shown.bestSlot;
    this.ghost.frame(shown, pb, b >= 0 ? off[b * 2] : 0, b >= 0 ? off[b * 2 + 1] : 0, stage.camera);

    const focus = this.focusSlot;
    const pel = meshes.pelvisPositions;
    if (focus >= 0 && focus < n && this.drawn[focus]) {
      const x = pel[focus * 3],
        y = pel[focus * 3 + 1],
        z = pel[focus * 3 + 2];
      // The camera follows where the candidate was simulated: the layout's centre moves with it.
      this.rig.update(dt, x - off[focus * 2], y, z - off[focus * 2 + 1]);
      this.ring.visible = this.selected >= 0;
      if (this.ring.visible) this.ring.position.set(x, 0.01, z);
      const fp = pb.tracks[focus];
      this.decorRoot.position.set(off[focus * 2], 0, off[focus * 2 + 1]);
      if (fp && pb.sample(focus, this.sample))
        this.decor.frame(this.sample.alpha < 0.5 ? this.sample.a : this.sample.b, fp);
    } else {
      this.rig.update(dt, NaN, 0, 0);
      this.ring.visible = false;
      this.decor.clear();
    }
    if (pb.time !== this.lastTime) {
      this.lastTime = pb.time;
      this.dirty = true;
    }
    const drew = this.render();
    if (drew && this.labels.shown)
      this.labels.place(
        this.visible,
        (slot) => this.drawn[slot] === 1 && slot < shown.candidate.length,
        meshes.pelvisPositions,
        stage.camera,
        (slot) => shown.candidate[slot],
        shown.bestSlot,
        this.selected,
      );
    return drew;
  }

  /** The previous best as a translucent ghost (the view's "Ghost" toggle). */
  setGhost(on: boolean): void {
    this.ghost.setOn(on);
    this.dirty = true;
  }

  /** Candidate numbers over the ragdolls (the view's "Numbers" toggle). */
  setLabels(on: boolean): void {
    this.labels.setOn(on);
    this.dirty = true;
  }

  /** Before the first run: the ragdoll standing at the start, the camera on it. */
  private frameStanding(dt: number, pose: Float32Array): boolean {
    if (this.shownRef !== null || this.meshes.count < 1 || !this.drawn[0]) {
      this.shownRef = null;
      this.labels.hideAll();
      this.meshes.setVisibleCount(1);
      this.meshes.setOutlined([]);
      this.meshes.setColor(0, baseColor(0));
      if (this.drawn.length < 1) this.drawn = new Uint8Array(16);
      this.meshes.writePose(0, pose, 0, 0, 0);
      this.meshes.commit();
      this.drawn[0] = 1;
      this.dirty = true;
    }
    this.ring.visible = false;
    const p = this.meshes.pelvisPositions;
    this.rig.update(dt, p[0], p[1], p[2]);
    return this.render();
  }

  private render(): boolean {
    if (!this.dirty) return false;
    this.dirty = false;
    const t0 = performance.now();
    this.stage.aimSun(this.rig.target);
    this.stage.resize();
    this.stage.render();
    const ms = performance.now() - t0;
    this.renderMs = this.renderMs === 0 ? ms : this.renderMs * 0.8 + ms * 0.2;
    return true;
  }

  /**
   * Which slots are drawn and where (the show set and layout, model/layout.ts); rebuilds the
   * meshes' drawn set only when it changed, and steps the camera back when the drawn ragdolls
   * need more room than it last framed.
   */
  private layOut(shown: Shown): void {
    this.relayout = false;
    const n = shown.candidate.length;
    const visible = visibleSlots(this.showValue, n, shown.bestSlot, shown.kind === 'generation' ? shown.elite : []);
    if (visible.length !== this.visible.length || visible.some((s, k) => s !== this.visible[k])) {
      this.visible = visible;
      this.meshes.setDrawnSlots(visible);
      this.drawn.fill(0);
    }
    if (this.selected >= 0 && !visible.includes(this.selected)) {
      this.selected = -1;
      this.markSelection();
    }
    const task = shown.task ?? (this.zonesTask as TaskConfig | null);
    const head = task ? heading(task.start, task.target) : { x: 1, z: 0 };
    if (this.offsets.length < n * 2) this.offsets = new Float32Array(n * 2);
    layoutOffsets(this.layoutValue, n, visible, head, this.offsets, this.extents.extents);
    let farthest = 0;
    for (const s of visible) farthest = Math.max(farthest, Math.hypot(this.offsets[s * 2], this.offsets[s * 2 + 1]));
    const radius = layoutRadius(this.layoutValue, visible.length, farthest);
    if (this.framedRadius === 0 || radius > this.framedRadius) this.frameRadius(radius);
  }

  /**
   * A recording that arrived for a drawn slot is measured across the heading once; lanes are laid
   * out again when it strays further than its lane allowed (model/layout.ts: lanes never overlap).
   */
  private measureTracks(shown: Shown): void {
    const task = shown.task ?? (this.zonesTask as TaskConfig | null);
    if (task && this.extents.update(this.visible, this.controller.playback.tracks, task.start, task.target))
      this.relayout = true;
  }

  /** Moves the camera along its line of sight so a ground disc of `radius` m around the target fits the view. */
  private frameRadius(radius: number): void {
    this.framedRadius = radius;
    const cam = this.stage.camera;
    const half = ((cam.fov * Math.PI) / 180 / 2) * Math.min(1, cam.aspect);
    // Never closer than the page's opening view (5.5 m).
    const d = Math.max(5.5, radius / Math.sin(half));
    const t = this.rig.target;
    const dir = cam.position.sub(t);
    // Lanes and rows seen from low down hide one another: look down at least MIN_ELEVATION.
    const flat = Math.hypot(dir.x, dir.z);
    if (this.layoutValue !== 'overlap' && flat > 1e-6 && dir.y < flat * Math.tan(MIN_ELEVATION))
      dir.y = flat * Math.tan(MIN_ELEVATION);
    cam.position.copy(dir.setLength(d)).add(t);
    this.rig.controls.update();
    this.dirty = true;
  }

  private onNewShown(shown: Shown): void {
    // The selection follows its candidate into the generation now shown (an elite carried over, a
    // child through its first parent: model/lineage.ts), else it is let go.
    const was = this.shownRef;
    const picked =
      was && this.selected >= 0 && this.selected < was.candidate.length ? was.candidate[this.selected] : -1;
    const line =
      was && picked >= 0 && shown.kind === 'generation' && was.kind === 'generation'
        ? this.controller.lineage.follow(was.generation, picked, shown.generation)
        : -1;
    this.shownRef = shown;
    this.selected = line >= 0 ? shown.candidate.indexOf(line) : -1;
    this.ghost.shownChanged(this.controller.run, shown);
    this.extents.clear();
    this.markSelection();
    const n = shown.candidate.length;
    this.meshes.setVisibleCount(n);
    this.visible = [];
    for (let i = 0; i < n; i++) this.visible.push(i);
    this.relayout = true;
    if (this.drawn.length < n) this.drawn = new Uint8Array(Math.max(n, this.drawn.length * 2));
    this.drawn.fill(0);
    paintShown(this.meshes, shown, this.selected);
    if (shown.task && shown.task !== this.zonesTask) {
      this.zonesTask = shown.task;
      this.stage.setZones(shown.task);
      this.decor.load(shown.task);
    }
  }

  private recolor(shown: Shown): void {
    this.shownVersion = shown.version;
    paintShown(this.meshes, shown, this.selected);
    this.markSelection();
  }
}
