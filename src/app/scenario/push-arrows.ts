/**
 * Pushes drawn as arrows at the part they act on, pointing the way they push, one metre per
 * ARROW_NEWTONS: play mode's live pushes and a replay's scheduled ones. A small pool of arrows,
 * re-used frame to frame (no allocation per frame).
 */
import * as THREE from 'three';
import { POSE_STRIDE } from '../../core/body/pose.ts';

/** Newtons per metre of arrow. */
export const ARROW_NEWTONS = 300;
const COLOR = 0xff5a5f;

export interface DrawnPush {
  part: number;
  fx: number;
  fy: number;
  fz: number;
}

export class PushArrows {
  private readonly arrows: THREE.ArrowHelper[] = [];
  private readonly dir = new THREE.Vector3();
  private readonly origin = new THREE.Vector3();

  constructor(private readonly scene: THREE.Scene) {}

  /** Draws these pushes on the pose's parts (frame 0 of `pose`, or the frame at `offset` floats); the rest hidden. */
  show(pushes: readonly DrawnPush[], pose: Float32Array, offset = 0): void {
    while (this.arrows.length < pushes.length) {
      const a = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, COLOR, 0.18, 0.1);
      a.visible = false;
      this.scene.add(a);
      this.arrows.push(a);
    }
    for (let i = 0; i < this.arrows.length; i++) {
      const a = this.arrows[i],
        p = pushes[i];
      if (!p) a.visible = false;
      else this.place(a, p, pose, offset);
    }
  }

  /** The push a drag would apply (drawn in another colour), or none. */
  preview(push: DrawnPush | null, pose: Float32Array | null): void {
    if (!this.previewArrow) {
      this.previewArrow = new THREE.ArrowHelper(
        new THREE.Vector3(1, 0, 0),
        new THREE.Vector3(),
        1,
        0xffd166,
        0.18,
        0.1,
      );
      this.previewArrow.visible = false;
      this.scene.add(this.previewArrow);
    }
    const a = this.previewArrow;
    if (!push || !pose) {
      a.visible = false;
      return;
    }
    this.place(a, push, pose, 0);
  }
  private previewArrow: THREE.ArrowHelper | null = null;

  private place(a: THREE.ArrowHelper, p: DrawnPush, pose: Float32Array, offset: number): void {
    const n = Math.hypot(p.fx, p.fy, p.fz);
    if (!(n > 0)) {
      a.visible = false;
      return;
    }
    const len = Math.max(0.3, n / ARROW_NEWTONS);
    this.dir.set(p.fx / n, p.fy / n, p.fz / n);
    const o = offset + p.part * POSE_STRIDE;
    // The tip at the part: the arrow shows where the push comes from.
    this.origin.set(pose[o], pose[o + 1], pose[o + 2]).addScaledVector(this.dir, -len);
    a.position.copy(this.origin);
    a.setDirection(this.dir);
    a.setLength(len, Math.min(0.25, len * 0.3), 0.1);
    a.visible = true;
  }

  hide(): void {
    for (const a of this.arrows) a.visible = false;
    if (this.previewArrow) this.previewArrow.visible = false;
  }
}
