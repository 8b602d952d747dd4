/**
 * The live view's candidate numbers (the "Numbers" toggle): each drawn ragdoll's number in a
 * span over its head, where the frame just drawn has it; the best's in gold, the selected one
 * outlined. Only while shown; nothing is written when nothing moved.
 */
import * as THREE from 'three';

export class LiveLabels {
  readonly el: HTMLDivElement;
  private readonly spans: HTMLSpanElement[] = [];
  private on = false;
  private readonly v = new THREE.Vector3();

  constructor(private readonly canvas: HTMLCanvasElement) {
    this.el = canvas.ownerDocument.createElement('div');
    this.el.className = 'ragdoll-labels';
    this.el.setAttribute('aria-hidden', 'true');
    this.el.hidden = true;
    canvas.after(this.el);
  }

  get shown(): boolean {
    return this.on;
  }

  setOn(on: boolean): void {
    this.on = on;
    this.el.hidden = !on;
  }

  /**
   * Places a number over each slot in `slots` that `drawn` says is on screen, from the pelvis
   * positions (xyz per slot) and the camera; `number(slot)` is its candidate number.
   */
  place(
    slots: readonly number[],
    drawn: (slot: number) => boolean,
    pelvis: Float32Array,
    camera: THREE.Camera,
    number: (slot: number) => number,
    best: number,
    selected: number,
  ): void {
    if (!this.on) return;
    const w = this.canvas.clientWidth,
      h = this.canvas.clientHeight;
    const used = new Set<number>();
    for (const slot of slots) {
      if (!drawn(slot)) continue;
      this.v.set(pelvis[slot * 3], pelvis[slot * 3 + 1] + 0.95, pelvis[slot * 3 + 2]).project(camera);
      if (this.v.z > 1) continue;
      let el = this.spans[slot];
      if (!el) {
        el = this.spans[slot] = this.canvas.ownerDocument.createElement('span');
        el.className = 'ragdoll-label';
        this.el.append(el);
      }
      const text = String(number(slot));
      if (el.textContent !== text) el.textContent = text;
      el.classList.toggle('ragdoll-label-selected', slot === selected);
      el.classList.toggle('ragdoll-label-best', slot === best);
      el.style.transform = `translate(${(((this.v.x + 1) / 2) * w).toFixed(1)}px, ${(((1 - this.v.y) / 2) * h).toFixed(1)}px) translate(-50%, -100%)`;
      el.hidden = false;
      used.add(slot);
    }
    this.spans.forEach((el, slot) => {
      if (el && !used.has(slot)) el.hidden = true;
    });
  }

  hideAll(): void {
    for (const el of this.spans) if (el) el.hidden = true;
  }
}
