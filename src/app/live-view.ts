/**
 * The 3D view of what the controller shows: per frame it advances the playback clock, writes
 * every ragdoll's interpolated pose into the instanced meshes, moves the selection ring and the
 * follow camera, and renders. Colours and outlines change only when the shown set changes
 * (`shown.version`), not per frame; the frame path allocates nothing.
 */
import * as THREE from 'three';
import { CameraRig, type CameraMode } from './camera.ts';
import type { EvolveController, Shown } from './model/evolve-controller.ts';
import { RagdollMeshes } from './ragdoll-mesh.ts';
import { ScenarioDecor } from './scenario/decor.ts';
import type { TaskConfig } from '../core/task.ts';
import { createStage, sharedGl, type Quality, type Stage } from './scene.ts';
import { standingPose } from './model/standing.ts';

const COLOR_BEST = new THREE.Color(0xffc83d);
const COLOR_ELITE = new THREE.Color(0x6fdc7a);
const COLOR_SELECTED_RING = 0xffffff;

/**
 * New candidates in muted slate tones (a small spread tells neighbours apart), darker than the
 * gold best and the green elites, so those stand out of the heap at the start zone.
 */
function baseColor(slot: number, out: THREE.Color): THREE.Color {
  const k = (slot * 7) % 12;
  return out.setHSL(0.58 + k * 0.01, 0.12 + (k % 3) * 0.04, 0.36 + (k % 4) * 0.035);
}

export class LiveView {
  readonly stage: Stage;
  readonly rig: CameraRig;
  private readonly meshes: RagdollMeshes;
  /** The shown task's ground, pushes and course, and the followed candidate's path (src/app/scenario). */
  private readonly decor: ScenarioDecor;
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

  constructor(canvas: HTMLCanvasElement, private readonly controller: EvolveController, quality: Quality = 'high') {
    this.stage = createStage(canvas, quality);
    // The replay borrows this renderer (and its canvas) while it is open.
    sharedGl.renderer ??= this.stage.renderer;
    this.rig = new CameraRig(this.stage.camera, canvas);
    this.meshes = new RagdollMeshes(this.stage.scene, 16);
    this.ring = new THREE.Mesh(
      new THREE.RingGeometry(0.32, 0.38, 40),
      new THREE.MeshBasicMaterial({ color: COLOR_SELECTED_RING, transparent: true, opacity: 0.85, depthWrite: false }),
    );
    this.ring.rotation.x = -Math.PI / 2;
    this.ring.visible = false;
    this.stage.scene.add(this.ring);
    this.decor = new ScenarioDecor(this.stage.scene);
    this.rig.controls.addEventListener('change', () => { this.dirty = true; });
    if (typeof ResizeObserver !== 'undefined') new ResizeObserver(() => { this.dirty = true; }).observe(canvas);
  }

  /** Shows a task's zones while nothing runs (the settings' task, before Evolve). */
  previewTask(task: TaskConfig): void {
    if (this.controller.busy) return;
    this.zonesTask = task;
    this.stage.setZones(task);
    this.decor.load(task);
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
    this.selected = this.meshes.pick(this.raycaster);
    this.shownVersion = -1; // re-colour (selection ring) on the next frame
    this.dirty = true;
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
    if (shown.version !== this.shownVersion) { this.recolor(shown); this.dirty = true; }

    const pb = controller.playback;
    pb.advance(dt);
    const n = Math.min(pb.count, meshes.count);
    for (let i = 0; i < n; i++) {
      const poses = pb.tracks[i];
      if (poses && pb.sample(i, this.sample)) {
        meshes.writePose(i, poses, this.sample.a, this.sample.b, this.sample.alpha);
        this.drawn[i] = 1;
      } else if (this.drawn[i]) {
        meshes.hide(i);
        this.drawn[i] = 0;
      }
    }
    meshes.commit();

    const focus = this.focusSlot;
    const pel = meshes.pelvisPositions;
    if (focus >= 0 && focus < n && this.drawn[focus]) {
      const x = pel[focus * 3], y = pel[focus * 3 + 1], z = pel[focus * 3 + 2];
      this.rig.update(dt, x, y, z);
      this.ring.visible = this.selected >= 0;
      if (this.ring.visible) this.ring.position.set(x, 0.01, z);
      const fp = pb.tracks[focus];
      if (fp && pb.sample(focus, this.sample)) this.decor.frame(this.sample.alpha < 0.5 ? this.sample.a : this.sample.b, fp);
    } else {
      this.rig.update(dt, NaN, 0, 0);
      this.ring.visible = false;
      this.decor.clear();
    }
    if (pb.time !== this.lastTime) { this.lastTime = pb.time; this.dirty = true; }
    return this.render();
  }

  /** Before the first run: the ragdoll standing at the start, the camera on it. */
  private frameStanding(dt: number, pose: Float32Array): boolean {
    if (this.shownRef !== null || this.meshes.count < 1 || !this.drawn[0]) {
      this.shownRef = null;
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

  private onNewShown(shown: Shown): void {
    this.shownRef = shown;
    this.selected = -1;
    const n = shown.candidate.length;
    this.meshes.setVisibleCount(n);
    if (this.drawn.length < n) this.drawn = new Uint8Array(Math.max(n, this.drawn.length * 2));
    this.drawn.fill(0);
    this.meshes.setOutlined(shown.elite.flatMap((e, i) => (e && shown.kind === 'generation' ? [i] : [])));
    if (shown.task && shown.task !== this.zonesTask) {
      this.zonesTask = shown.task;
      this.stage.setZones(shown.task);
      this.decor.load(shown.task);
    }
  }

  private recolor(shown: Shown): void {
    this.shownVersion = shown.version;
    for (let i = 0; i < shown.candidate.length; i++) {
      const c = i === shown.bestSlot ? COLOR_BEST : shown.elite[i] ? COLOR_ELITE : baseColor(i, this.scratchColor);
      this.meshes.setColor(i, c);
    }
  }
}
