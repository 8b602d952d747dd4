/**
 * Play mode's input: a drag from a body part pushes it (the push follows the drag), a click
 * pushes it with the default force away from the camera, a drag of the flag moves it; Space
 * pushes from behind, the arrow keys move the flag as the camera sees it, R resets, Esc leaves.
 * What a press takes hold of is decided from the pose on screen (pick.ts); what the input does
 * is the view's (InputTarget).
 */
import * as THREE from 'three';
import { PART } from '../../core/body/model.ts';
import { FLAG_STEP, MAX_DRAG_NEWTONS, NEWTONS_PER_METRE, type PushSide } from './play-panel.ts';
import { heading, pickPart, poleDistance, rayAtHeight } from './pick.ts';

export interface InputTarget {
  /** The 3D view's camera and canvas (null: no view; the keys still work). */
  readonly camera: THREE.PerspectiveCamera | null;
  readonly canvas: HTMLCanvasElement | null;
  /** The pose on screen and whether the walker is simulated yet. */
  readonly pose: Float32Array;
  readonly running: boolean;
  readonly flag: { x: number; z: number };
  /** The flag's disc on the ground takes a press within this radius (m). */
  readonly flagRadius: number;
  /** Whether the camera's orbit follows the pointer (off while a drag is play mode's). */
  orbit(enabled: boolean): void;
  /** Moves the flag; `send` false while a drag goes on. */
  moveFlag(x: number, z: number, send: boolean): void;
  push(part: number, fx: number, fy: number, fz: number): void;
  pushFrom(side: PushSide): void;
  /** The force a click or a key pushes with (N). */
  newtons(): number;
  reset(): void;
  leave(): void;
}

export type Pick = { kind: 'flag' } | { kind: 'part'; part: number; point: THREE.Vector3 } | { kind: 'none' };

export type Drag =
  { kind: 'flag' } | { kind: 'push'; part: number; from: THREE.Vector3; sx: number; sy: number; force: THREE.Vector3 };

const ARROWS: Record<string, [number, number]> = {
  ArrowUp: [1, 0],
  ArrowDown: [-1, 0],
  ArrowLeft: [0, -1],
  ArrowRight: [0, 1],
};

export class PlayInput {
  /** The drag under way (null: none); a push's force is drawn as a preview while it lasts. */
  drag: Drag | null = null;
  /** Whether the input is play mode's now (the canvas is shared with the views underneath). */
  active = false;
  private readonly raycaster = new THREE.Raycaster();
  private readonly ndc = new THREE.Vector2();
  private readonly wired = new WeakSet<HTMLCanvasElement>();

  constructor(private readonly t: InputTarget) {}

  /** Listens on a canvas (once per canvas); only while `active` does it act. */
  wire(c: HTMLCanvasElement): void {
    if (this.wired.has(c)) return;
    this.wired.add(c);
    // Capture: before the camera's orbit controls (registered on this canvas earlier) see the press.
    c.addEventListener('pointerdown', (e) => this.down(c, e), { capture: true });
    c.addEventListener('pointermove', (e) => this.move(e));
    c.addEventListener('pointerup', (e) => this.end(c, e));
    c.addEventListener('pointercancel', (e) => this.end(c, e));
  }

  private rayAt(clientX: number, clientY: number): THREE.Ray | null {
    const { camera, canvas } = this.t;
    if (!camera || !canvas) return null;
    const r = canvas.getBoundingClientRect();
    this.ndc.set(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(this.ndc, camera);
    return this.raycaster.ray;
  }

  /**
   * What a press at a client point takes hold of: whichever is nearer the camera, the flag's pole
   * or a body part; the flag's disc on the ground only where no part is hit.
   */
  pickAt(clientX: number, clientY: number): Pick {
    const ray = this.rayAt(clientX, clientY);
    if (!ray) return { kind: 'none' };
    const { flag } = this.t;
    const hit = pickPart(ray, this.t.pose);
    const pole = poleDistance(ray, flag.x, flag.z, 0.12);
    if (pole !== null && (!hit || pole < hit.distance)) return { kind: 'flag' };
    if (hit) return { kind: 'part', part: hit.part, point: hit.point };
    const onGround = rayAtHeight(ray, 0);
    const r = Math.max(0.4, this.t.flagRadius);
    if (onGround && Math.hypot(onGround.x - flag.x, onGround.z - flag.z) < r) return { kind: 'flag' };
    return { kind: 'none' };
  }

  private down(c: HTMLCanvasElement, e: PointerEvent): void {
    if (!this.active || e.button !== 0 || !this.t.running) return;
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
    this.t.orbit(false);
    c.setPointerCapture(e.pointerId);
    e.preventDefault();
  }

  private move(e: PointerEvent): void {
    const d = this.drag;
    const ray = d && this.rayAt(e.clientX, e.clientY);
    if (!d || !ray) return;
    if (d.kind === 'flag') {
      const p = rayAtHeight(ray, 0);
      if (p) this.t.moveFlag(p.x, p.z, false);
    } else {
      const p = rayAtHeight(ray, d.from.y);
      if (p) d.force.subVectors(p, d.from).multiplyScalar(NEWTONS_PER_METRE).clampLength(0, MAX_DRAG_NEWTONS);
    }
  }

  private end(c: HTMLCanvasElement, e: PointerEvent): void {
    const d = this.drag;
    if (!d) return;
    this.drag = null;
    this.t.orbit(true);
    if (c.hasPointerCapture(e.pointerId)) c.releasePointerCapture(e.pointerId);
    if (e.type === 'pointercancel') return;
    if (d.kind === 'flag') {
      this.t.moveFlag(this.t.flag.x, this.t.flag.z, true);
      return;
    }
    const camera = this.t.camera;
    if (camera && (Math.hypot(e.clientX - d.sx, e.clientY - d.sy) < 6 || d.force.lengthSq() < 1)) {
      // A click: the default force, away from the camera (horizontally).
      const dir = new THREE.Vector3().subVectors(d.from, camera.position).setY(0).normalize();
      const n = this.t.newtons();
      this.t.push(d.part, dir.x * n, 0, dir.z * n);
    } else this.t.push(d.part, d.force.x, d.force.y, d.force.z);
  }

  /** The window's keys while play mode is open (capture phase: the views underneath do not see them). */
  readonly keys = (e: KeyboardEvent): void => {
    if (!this.active || e.altKey || e.ctrlKey || e.metaKey) return;
    const target = e.target;
    const typing =
      (target instanceof HTMLInputElement && (target.type === 'number' || target.type === 'range')) ||
      target instanceof HTMLSelectElement;
    if (e.key === 'Escape') return this.take(e, () => this.t.leave());
    if (typing) return;
    if (e.key === ' ') return this.take(e, () => this.t.pushFrom('behind'));
    if (e.key === 'r' || e.key === 'R') return this.take(e, () => this.t.reset());
    const a = ARROWS[e.key];
    if (!a) return;
    this.take(e, () => {
      const fwd = this.viewForward();
      const { flag } = this.t;
      // Right of forward (x, z) on the ground is (-z, x).
      this.t.moveFlag(
        flag.x + FLAG_STEP * (a[0] * fwd.x - a[1] * fwd.z),
        flag.z + FLAG_STEP * (a[0] * fwd.z + a[1] * fwd.x),
        true,
      );
    });
  };

  /** A key of play mode: not the replay's underneath (candidate steps, play / pause). */
  private take(e: KeyboardEvent, act: () => void): void {
    e.preventDefault();
    e.stopImmediatePropagation();
    act();
  }

  /** Forward on the ground as the camera sees it (without a 3D view: as seen from behind the walker); unit. */
  viewForward(): { x: number; z: number } {
    const fwd = new THREE.Vector3();
    if (this.t.camera) this.t.camera.getWorldDirection(fwd);
    else {
      const hd = heading(this.t.pose, PART.pelvis);
      fwd.set(hd.x, 0, hd.z);
    }
    fwd.setY(0);
    if (fwd.lengthSq() < 1e-9) fwd.set(1, 0, 0);
    fwd.normalize();
    return { x: fwd.x, z: fwd.z };
  }
}
