/**
 * Camera: OrbitControls for orbit / zoom / pan with the mouse, plus a follow mode that glides
 * the orbit target after a ragdoll (the thesis's camera that follows a character). Following
 * moves the camera by the same offset as the target, so whatever angle and distance the user
 * chose with the mouse is kept while the character walks away.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export type CameraMode = 'follow' | 'free';

/** How quickly the follow camera catches up (1/s): smooth but never far behind. */
const FOLLOW_RATE = 3.5;

const _delta = new THREE.Vector3();

export class CameraRig {
  readonly controls: OrbitControls;
  mode: CameraMode = 'follow';
  /** Where the camera wants to look (pelvis of the followed candidate, eased in height). */
  private readonly desired = new THREE.Vector3(0, 0.9, 0);

  constructor(
    private readonly camera: THREE.PerspectiveCamera,
    dom: HTMLElement,
  ) {
    this.controls = new OrbitControls(camera, dom);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.08;
    this.controls.minDistance = 1.2;
    this.controls.maxDistance = 60;
    // Never look from below the ground.
    this.controls.maxPolarAngle = Math.PI * 0.49;
    // Arrow keys pan while the canvas has focus (it is focusable), for people without a mouse.
    this.controls.listenToKeyEvents(dom);
    this.controls.target.set(1, 0.8, 0);
    this.controls.update();
  }

  get target(): THREE.Vector3 {
    return this.controls.target;
  }

  /**
   * Per frame: in follow mode ease the target towards (x, y, z) (the followed pelvis; pass
   * NaN x for "nothing to follow"), carrying the camera along.
   */
  update(dt: number, x: number, y: number, z: number): void {
    if (this.mode === 'follow' && Number.isFinite(x)) {
      // Keep the view steady in height while a ragdoll flails: follow y only loosely.
      this.desired.set(x, 0.35 + 0.5 * Math.max(0, Math.min(y, 1.2)), z);
      const k = 1 - Math.exp(-FOLLOW_RATE * Math.min(dt, 0.1));
      _delta.subVectors(this.desired, this.controls.target).multiplyScalar(k);
      this.controls.target.add(_delta);
      this.camera.position.add(_delta);
    }
    this.controls.update();
  }
}
