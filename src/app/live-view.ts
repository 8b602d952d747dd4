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
import { frameCount } from '../core/body/pose.ts';
import {
  acrossExtent,
  heading,
  layoutOffsets,
  layoutRadius,
  visibleSlots,
  type Extent,
  type Layout,
  type ShowSet,
} from './model/layout.ts';

const COLOR_BEST = new THREE.Color(0xffc83d);
const COLOR_ELITE = new THREE.Color(0x6fdc7a);
const COLOR_SELECTED_RING = 0xff4fd8;
const COLOR_SELECTED_OUTLINE = new THREE.Color(0xff4fd8);
const COLOR_GHOST = new THREE.Color(0xdfe8ff);
/** Lowest angle (radians above the ground) the camera looks down at lanes and grids from, when it frames them. */
const MIN_ELEVATION = (38 * Math.PI) / 180;

/**
 * New candidates in muted slate tones (a small spread tells neighbours apart), darker than the
 * gold best and the green elites, so those stand out of the heap at the start zone.
 */
function baseColor(slot: number, out: THREE.Color): THREE.Color {
  const k = (slot * 7) % 12;
  return out.setHSL(0.58 + k * 0.01, 0.12 + (k % 3) * 0.04, 0.36 + (k % 4) * 0.035);
}

/** How far (px) from a ragdoll's pelvis on screen a click still selects it. */
const PICK_RADIUS_PX = 36;

export class LiveView {
  private readonly canvas: HTMLCanvasElement;
  /** The candidate numbers over the ragdolls (setLabels), one span per slot. */
  private readonly labels: HTMLDivElement;
  private readonly labelEls: HTMLSpanElement[] = [];
  private labelsOn = false;
  private readonly scratchV = new THREE.Vector3();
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
  private readonly scratchColor = new THREE.Color();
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
  /**
   * The ghost (the "Ghost" toggle, index.html #show-ghost): the best of the generation shown before
   * this one, translucent, in the best's lane and on the same clock. `lastBest`: the shown
   * generation's best recording as last seen (it becomes the ghost when the next one is shown).
   */
  private ghostOn = false;
  private ghostMeshes: RagdollMeshes | null = null;
  private ghost: { poses: Float32Array; frames: number; generation: number } | null = null;
  private lastBest: { poses: Float32Array; generation: number } | null = null;
  /** The run the ghost's generations belong to. */
  private ghostRun: unknown = null;
  private readonly ghostLabel: HTMLSpanElement;
  private readonly ghostSample = { a: 0, b: 0, alpha: 0 };
  /** Per slot, how far its recording strays across the heading (lanes widen for it), and the recording it was measured on. */
  private extents: (Extent | null)[] = [];
  private extentOf: (Float32Array | null)[] = [];

  constructor(
    canvas: HTMLCanvasElement,
    private readonly controller: EvolveController,
    quality: Quality = 'high',
  ) {
    this.stage = createStage(canvas, quality);
    this.canvas = canvas;
    this.labels = canvas.ownerDocument.createElement('div');
    this.labels.className = 'ragdoll-labels';
    this.labels.setAttribute('aria-hidden', 'true');
    this.labels.hidden = true;
    canvas.after(this.labels);
    this.ghostLabel = canvas.ownerDocument.createElement('span');
    this.ghostLabel.className = 'ragdoll-ghost-label';
    this.ghostLabel.dataset.testid = 'ghost-label';
    this.ghostLabel.setAttribute('aria-hidden', 'true');
    this.ghostLabel.hidden = true;
    this.labels.after(this.ghostLabel);
    const toggle = canvas.ownerDocument.getElementById('show-ghost') as HTMLInputElement | null;
    toggle?.addEventListener('change', () => this.setGhost(toggle.checked));
    // The replay borrows this renderer (and its canvas) while it is open.
    sharedGl.renderer ??= this.stage.renderer;
    this.rig = new CameraRig(this.stage.camera, canvas);
    this.meshes = new RagdollMeshes(this.stage.scene, 16);
    this.ring = new THREE.Mesh(
      // Wide and opaque: the selected ragdoll is found at a glance among sixteen.
      new THREE.RingGeometry(0.34, 0.5, 48),
      new THREE.MeshBasicMaterial({ color: COLOR_SELECTED_RING, transparent: true, opacity: 0.95, depthWrite: false }),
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
    if (hit < 0) {
      let best = PICK_RADIUS_PX * PICK_RADIUS_PX;
      for (const slot of this.drawnSlots()) {
        const p = this.screenPosition(slot);
        if (!p) continue;
        // The pelvis is mid-height: a click on the head or the feet is still this ragdoll.
        const dx = p.x - clientX,
          dy = (p.y - clientY) * 0.6;
        if (dx * dx + dy * dy < best) {
          best = dx * dx + dy * dy;
          hit = slot;
        }
      }
    }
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
    // The best's recording as it stands: the ghost of the next generation shown.
    if (shown.kind === 'generation' && shown.bestSlot >= 0 && pb.tracks[shown.bestSlot])
      this.lastBest = { poses: pb.tracks[shown.bestSlot]!, generation: shown.generation };
    if (this.ghostOn || this.ghostMeshes) this.drawGhost(shown);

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
    if (drew) this.placeLabels(shown);
    return drew;
  }

  /** The previous best as a translucent ghost (the view's "Ghost" toggle). */
  setGhost(on: boolean): void {
    this.ghostOn = on;
    if (on) this.ghostMeshes ??= new RagdollMeshes(this.stage.scene, 1, { ghost: true });
    if (this.ghostMeshes) {
      this.ghostMeshes.setVisibleCount(on ? 1 : 0);
      this.ghostMeshes.setColor(0, COLOR_GHOST);
    }
    if (!on) this.ghostLabel.hidden = true;
    this.dirty = true;
  }

  /** The generation the ghost comes from (-1: none drawn). For tests. */
  get ghostGeneration(): number {
    return this.ghostOn && this.ghost && !this.ghostLabel.hidden ? this.ghost.generation : -1;
  }

  /** Draws the ghost in the best's lane at the clock's frame (its last frame once its episode ended). */
  private drawGhost(shown: Shown): void {
    const gm = this.ghostMeshes;
    if (!gm) return;
    const g = this.ghost;
    const pb = this.controller.playback;
    const best = shown.bestSlot;
    if (!this.ghostOn || !g || shown.kind !== 'generation' || g.generation >= shown.generation || best < 0) {
      gm.hide(0);
      gm.commit();
      this.ghostLabel.hidden = true;
      return;
    }
    const at = this.ghostSample;
    const last = g.frames - 1;
    at.a = Math.min(pb.frame, last);
    at.b = Math.min(at.a + 1, last);
    at.alpha = at.a < last && pb.sample(best, this.sample) ? this.sample.alpha : 0;
    const off = this.offsets;
    gm.writePose(0, g.poses, at.a, at.b, at.alpha, off[best * 2] ?? 0, off[best * 2 + 1] ?? 0);
    gm.commit();
    const p = gm.pelvisPositions;
    this.scratchV.set(p[0], p[1] + 1.05, p[2]).project(this.stage.camera);
    const text = `ghost: best of generation ${g.generation}`;
    if (this.ghostLabel.textContent !== text) this.ghostLabel.textContent = text;
    const w = this.canvas.clientWidth,
      h = this.canvas.clientHeight;
    this.ghostLabel.style.transform = `translate(${(((this.scratchV.x + 1) / 2) * w).toFixed(1)}px, ${(((1 - this.scratchV.y) / 2) * h).toFixed(1)}px) translate(-50%, -100%)`;
    this.ghostLabel.hidden = this.scratchV.z > 1;
  }

  /** Candidate numbers over the ragdolls (the view's "Numbers" toggle). */
  setLabels(on: boolean): void {
    this.labelsOn = on;
    this.labels.hidden = !on;
    this.dirty = true;
  }

  /** Each drawn ragdoll's candidate number, over its head, where the frame just drawn has it (only while shown). */
  private placeLabels(shown: Shown): void {
    if (!this.labelsOn) return;
    const cam = this.stage.camera;
    const w = this.canvas.clientWidth,
      h = this.canvas.clientHeight;
    const pel = this.meshes.pelvisPositions;
    const used = new Set<number>();
    for (const slot of this.visible) {
      if (!this.drawn[slot] || slot >= shown.candidate.length) continue;
      this.scratchV.set(pel[slot * 3], pel[slot * 3 + 1] + 0.95, pel[slot * 3 + 2]).project(cam);
      if (this.scratchV.z > 1) continue;
      let el = this.labelEls[slot];
      if (!el) {
        el = this.labelEls[slot] = this.canvas.ownerDocument.createElement('span');
        el.className = 'ragdoll-label';
        this.labels.append(el);
      }
      const text = String(shown.candidate[slot]);
      if (el.textContent !== text) el.textContent = text;
      el.classList.toggle('ragdoll-label-selected', slot === this.selected);
      el.classList.toggle('ragdoll-label-best', slot === shown.bestSlot);
      el.style.transform = `translate(${(((this.scratchV.x + 1) / 2) * w).toFixed(1)}px, ${(((1 - this.scratchV.y) / 2) * h).toFixed(1)}px) translate(-50%, -100%)`;
      el.hidden = false;
      used.add(slot);
    }
    this.labelEls.forEach((el, slot) => {
      if (el && !used.has(slot)) el.hidden = true;
    });
  }

  /** Before the first run: the ragdoll standing at the start, the camera on it. */
  private frameStanding(dt: number, pose: Float32Array): boolean {
    if (this.shownRef !== null || this.meshes.count < 1 || !this.drawn[0]) {
      this.shownRef = null;
      for (const el of this.labelEls) if (el) el.hidden = true;
      this.meshes.setVisibleCount(1);
      this.meshes.setOutlined([]);
      this.meshes.setColor(0, baseColor(0, this.scratchColor));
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
    layoutOffsets(this.layoutValue, n, visible, head, this.offsets, this.extents);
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
    if (!task) return;
    const tracks = this.controller.playback.tracks;
    for (const slot of this.visible) {
      const t = tracks[slot] ?? null;
      if (t === (this.extentOf[slot] ?? null)) continue;
      this.extentOf[slot] = t;
      this.extents[slot] = t ? acrossExtent(t, task.start, heading(task.start, task.target)) : null;
      this.relayout = true;
    }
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
    // The best of the generation shown before becomes the ghost (a new run starts without one).
    if (this.controller.run !== this.ghostRun) {
      this.ghostRun = this.controller.run;
      this.lastBest = this.ghost = null;
    }
    const lb = this.lastBest;
    this.ghost =
      lb && shown.kind === 'generation' && lb.generation < shown.generation
        ? { poses: lb.poses, frames: frameCount(lb.poses), generation: lb.generation }
        : shown.kind === 'generation' && this.ghost && this.ghost.generation < shown.generation
          ? this.ghost
          : null;
    this.extents = [];
    this.extentOf = [];
    this.markSelection();
    const n = shown.candidate.length;
    this.meshes.setVisibleCount(n);
    this.visible = [];
    for (let i = 0; i < n; i++) this.visible.push(i);
    this.relayout = true;
    if (this.drawn.length < n) this.drawn = new Uint8Array(Math.max(n, this.drawn.length * 2));
    this.drawn.fill(0);
    this.outlineShown(shown);
    if (shown.task && shown.task !== this.zonesTask) {
      this.zonesTask = shown.task;
      this.stage.setZones(shown.task);
      this.decor.load(shown.task);
    }
  }

  /** Outlines: the elites green, the selected candidate magenta (unlike any body colour; the ring under it too). */
  private outlineShown(shown: Shown): void {
    const slots = shown.elite.flatMap((e, i) => (e && shown.kind === 'generation' ? [i] : []));
    const sel = this.selected;
    if (sel >= 0 && sel < shown.candidate.length && !slots.includes(sel)) slots.push(sel);
    this.meshes.setOutlined(slots, (s) => (s === this.selected ? COLOR_SELECTED_OUTLINE : undefined));
  }

  private recolor(shown: Shown): void {
    this.shownVersion = shown.version;
    this.outlineShown(shown);
    this.markSelection();
    for (let i = 0; i < shown.candidate.length; i++) {
      const c = i === shown.bestSlot ? COLOR_BEST : shown.elite[i] ? COLOR_ELITE : baseColor(i, this.scratchColor);
      this.meshes.setColor(i, c);
    }
  }
}
