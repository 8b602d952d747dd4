/**
 * Play mode's 3D view: the walker, its pushes as arrows, the task's ground and course, a follow
 * camera, drawn on the page's one WebGL renderer (sharedGl, the live view's), whose canvas is
 * lent to play mode while it is open. Drawing is the page's render loop's (render-loop.ts): it
 * calls draw() once a frame, at the page's frame cap (?fps, renderQuality).
 *
 * Drawing below MIN_FPS, the view draws fewer pixels: its pixel ratio times PIXEL_STEP each second,
 * down to MIN_PIXEL_RATIO (put back when play mode is left: the renderer is the page's). A software
 * rasteriser's frame cost grows with the pixels: on 2 loaded cores in SwiftShader play mode drew
 * 1-2 fps in a 1280 x 800 window and 28-30 fps in a 640 x 400 one.
 */
import * as THREE from 'three';
import type { TaskConfig } from '../../core/task.ts';
import type { ActivePush } from '../../workers/play-api.ts';
import { CameraRig } from '../camera.ts';
import { RagdollMeshes } from '../ragdoll-mesh.ts';
import { renderQuality } from '../render-quality.ts';
import { createStage, sharedGl, type Stage } from '../scene.ts';
import { CourseMarks } from '../scenario/course-marks.ts';
import { GroundMesh } from '../scenario/ground-mesh.ts';
import { PushArrows } from '../scenario/push-arrows.ts';
import { lendCanvas, type LentCanvas } from '../ui/lend-canvas.ts';

const PIXEL_STEP = 0.7,
  MIN_PIXEL_RATIO = 0.3;
const WALKER_COLOR = 0x7fdbff;

export class PlayScene {
  readonly stage: Stage;
  readonly rig: CameraRig;
  readonly canvas: HTMLCanvasElement;
  private readonly meshes: RagdollMeshes;
  private readonly arrows: PushArrows;
  private readonly ground: GroundMesh;
  readonly course: CourseMarks;
  private readonly lent: LentCanvas | null;
  /** The renderer's pixel ratio before lowerPixels (null: not lowered). */
  private fullPixelRatio: number | null = null;

  /**
   * On the page's renderer, its canvas put in place of `slot`; on a canvas of its own only where
   * the page has none (then WebGL may fail here too: the constructor throws).
   */
  constructor(slot: HTMLCanvasElement) {
    const shared = sharedGl.renderer;
    const quality = renderQuality(shared?.getContext()).quality;
    this.stage = createStage(shared ?? slot, quality);
    this.canvas = this.stage.renderer.domElement;
    this.lent = shared
      ? lendCanvas(this.canvas, slot, { className: 'replay-canvas play-canvas', testid: 'play-canvas' })
      : null;
    this.meshes = new RagdollMeshes(this.stage.scene, 1);
    this.meshes.setVisibleCount(1);
    this.meshes.setColor(0, new THREE.Color(WALKER_COLOR));
    this.rig = new CameraRig(this.stage.camera, this.canvas);
    this.rig.controls.enabled = false;
    this.arrows = new PushArrows(this.stage.scene);
    this.ground = new GroundMesh(this.stage.scene);
    this.course = new CourseMarks(this.stage.scene);
  }

  /** Play mode opens: the canvas comes here and this camera takes the pointer. */
  take(): void {
    this.lent?.take();
    this.rig.controls.enabled = true;
  }

  /** Play mode is left: the canvas and its pixel ratio go back. */
  giveBack(): void {
    this.rig.controls.enabled = false;
    if (this.fullPixelRatio !== null) this.stage.renderer.setPixelRatio(this.fullPixelRatio);
    this.fullPixelRatio = null;
    this.lent?.giveBack();
  }

  /** A task's zones, ground and course, with no push on screen. */
  show(task: TaskConfig): void {
    this.stage.setZones(task);
    this.ground.set(task);
    this.course.set(task);
    this.course.showWaypoints();
    this.arrows.hide();
  }

  /** The flag moved: the controller now heads for it alone (the course is over). */
  moveFlag(task: TaskConfig, x: number, z: number): void {
    this.stage.setZones({ ...task, target: { ...task.target, x, z } });
    this.course.hideWaypoints();
  }

  /** One frame: the pose (null: none yet), the pushes acting and a drag's push being aimed. */
  draw(dt: number, pose: Float32Array | null, pushes: readonly ActivePush[], preview: ActivePush | null): void {
    const { meshes } = this;
    let x = Number.NaN,
      y = 0,
      z = 0;
    if (pose) {
      meshes.writePose(0, pose, 0, 0, 0);
      meshes.commit();
      [x, y, z] = meshes.pelvisPositions;
      this.arrows.show(pushes, pose);
      this.arrows.preview(preview, preview && pose);
    } else {
      meshes.hide(0);
      meshes.commit();
    }
    this.rig.update(dt, x, y, z);
    this.stage.aimSun(this.rig.target);
    this.stage.resize();
    this.stage.render();
  }

  /** One step down in drawing resolution (stage.resize() applies it at the next frame). */
  lowerPixels(): void {
    const r = this.stage.renderer,
      pr = r.getPixelRatio();
    if (pr <= MIN_PIXEL_RATIO) return;
    this.fullPixelRatio ??= pr;
    r.setPixelRatio(Math.max(MIN_PIXEL_RATIO, pr * PIXEL_STEP));
  }

  /** " at 49 % resolution" once lowered, else "". */
  resolutionText(): string {
    if (this.fullPixelRatio === null) return '';
    return ` at ${Math.round((100 * this.stage.renderer.getPixelRatio()) / this.fullPixelRatio)} % resolution`;
  }

  /** Client coordinates of a world point on the canvas. */
  screenOf(x: number, y: number, z: number): { x: number; y: number } {
    const v = new THREE.Vector3(x, y, z).project(this.stage.camera);
    const r = this.canvas.getBoundingClientRect();
    return { x: r.left + ((v.x + 1) / 2) * r.width, y: r.top + ((1 - v.y) / 2) * r.height };
  }
}
