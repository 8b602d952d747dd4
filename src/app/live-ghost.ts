/**
 * The live view's ghost (the "Ghost" toggle, index.html #show-ghost): the best of the generation
 * shown before the one on screen, translucent, labelled with its generation, in the best's lane
 * and on the same clock, so how far the new best has come shows beside it. Drawing only: it is
 * the recording the view already had.
 */
import * as THREE from 'three';
import { frameCount } from '../core/body/pose.ts';
import type { Playback } from './model/playback.ts';
import type { Shown } from './model/evolve-controller.ts';
import { RagdollMeshes } from './ragdoll-mesh.ts';

const COLOR_GHOST = new THREE.Color(0xdfe8ff);

export class LiveGhost {
  private on = false;
  private meshes: RagdollMeshes | null = null;
  private ghost: { poses: Float32Array; frames: number; generation: number } | null = null;
  /** The shown generation's best recording as last seen: the ghost once the next one is shown. */
  private lastBest: { poses: Float32Array; generation: number } | null = null;
  /** The run the generations belong to (a new run starts without a ghost). */
  private run: unknown = null;
  private readonly label: HTMLSpanElement;
  private readonly at = { a: 0, b: 0, alpha: 0 };
  private readonly best = { a: 0, b: 0, alpha: 0 };
  private readonly v = new THREE.Vector3();

  constructor(
    private readonly scene: THREE.Scene,
    private readonly canvas: HTMLCanvasElement,
    after: Element,
  ) {
    const doc = canvas.ownerDocument;
    this.label = doc.createElement('span');
    this.label.className = 'ragdoll-ghost-label';
    this.label.dataset.testid = 'ghost-label';
    this.label.setAttribute('aria-hidden', 'true');
    this.label.hidden = true;
    after.after(this.label);
  }

  setOn(on: boolean): void {
    this.on = on;
    if (on) this.meshes ??= new RagdollMeshes(this.scene, 1, { ghost: true });
    if (this.meshes) {
      this.meshes.setVisibleCount(on ? 1 : 0);
      this.meshes.setColor(0, COLOR_GHOST);
    }
    if (!on) this.label.hidden = true;
  }

  /** A new set of ragdolls on screen: the best of the one before becomes the ghost. */
  shownChanged(run: unknown, shown: Shown): void {
    if (run !== this.run) {
      this.run = run;
      this.lastBest = this.ghost = null;
    }
    const lb = this.lastBest;
    if (shown.kind !== 'generation') this.ghost = null;
    else if (lb && lb.generation < shown.generation)
      this.ghost = { poses: lb.poses, frames: frameCount(lb.poses), generation: lb.generation };
    else if (this.ghost && this.ghost.generation >= shown.generation) this.ghost = null;
  }

  /**
   * One frame: notes the best's recording, and draws the ghost (when on) at the clock's frame (its
   * last once its episode ended), shifted by the best's lane offset (x, z).
   */
  frame(shown: Shown, pb: Playback, dx: number, dz: number, camera: THREE.Camera): void {
    const best = shown.bestSlot;
    if (shown.kind === 'generation' && best >= 0 && pb.tracks[best])
      this.lastBest = { poses: pb.tracks[best]!, generation: shown.generation };
    const gm = this.meshes;
    if (!gm) return;
    const g = this.ghost;
    if (!this.on || !g || shown.kind !== 'generation' || g.generation >= shown.generation || best < 0) {
      gm.hide(0);
      gm.commit();
      this.label.hidden = true;
      return;
    }
    const at = this.at;
    const last = g.frames - 1;
    at.a = Math.min(pb.frame, last);
    at.b = Math.min(at.a + 1, last);
    at.alpha = at.a < last && pb.sample(best, this.best) ? this.best.alpha : 0;
    gm.writePose(0, g.poses, at.a, at.b, at.alpha, dx, dz);
    gm.commit();
    const p = gm.pelvisPositions;
    this.v.set(p[0], p[1] + 1.05, p[2]).project(camera);
    const text = `ghost: best of generation ${g.generation}`;
    if (this.label.textContent !== text) this.label.textContent = text;
    const w = this.canvas.clientWidth,
      h = this.canvas.clientHeight;
    this.label.style.transform = `translate(${(((this.v.x + 1) / 2) * w).toFixed(1)}px, ${(((1 - this.v.y) / 2) * h).toFixed(1)}px) translate(-50%, -100%)`;
    this.label.hidden = this.v.z > 1;
  }
}
