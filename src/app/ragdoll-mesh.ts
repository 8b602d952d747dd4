/**
 * Draws a population of ragdolls from recorded poses, with the physics model's own shapes
 * (`PARTS` in core/body/model.ts): what is drawn is what was simulated.
 *
 * One InstancedMesh per distinct shape (all boxes share a unit cube scaled per part, all balls a
 * unit sphere; capsules cannot be scaled without distorting their caps, so there is one mesh per
 * capsule size), each holding that shape's parts for every drawn candidate: instance
 * `(drawn - 1 - d) * parts.length + k` for the slot drawn d-th (slots in ascending order), so
 * slot 0 is drawn last. Only drawn slots have instances: showing fewer ragdolls draws fewer
 * vertices (and shadow-map vertices), which is what a software renderer pays for. Children often move exactly
 * like the elites they came from (slots 0, 1, ...) for a while; with equal depth the last drawn
 * wins, and the highlighted elite stays visible instead of a copy in plain colours. Elites get a second, slightly larger back-face "hull" instance in
 * green: an outline like the thesis's (figures 18-19); the live view's selected candidate one in white. A slot may be drawn away from where it
 * was simulated (the live view's lanes and grid): `writePose` adds a ground offset to every
 * part, a drawing transform only. Per frame only matrices are written, through scratch
 * objects: no allocation in the render loop.
 */
import * as THREE from 'three';
import { PARTS, PART, type Shape } from '../core/body/model.ts';
import { FRAME_FLOATS, POSE_STRIDE } from '../core/body/pose.ts';

/** Outline thickness (m) added around each shape. */
const OUTLINE = 0.022;

interface Group {
  parts: number[];
  /** Scale applied to the unit geometry, per part (xyz). */
  scale: Float32Array;
  outlineScale: Float32Array;
  geometry: THREE.BufferGeometry;
  mesh: THREE.InstancedMesh;
  outline: THREE.InstancedMesh;
}

function groupKey(s: Shape): string {
  return s.kind === 'capsule' ? `capsule:${s.halfHeight}:${s.radius}` : s.kind;
}

function geometryFor(s: Shape): THREE.BufferGeometry {
  switch (s.kind) {
    case 'box':
      return new THREE.BoxGeometry(1, 1, 1);
    case 'ball':
      return new THREE.SphereGeometry(1, 20, 14);
    // Rapier's capsule: halfHeight is half the cylinder, along local Y, as three's.
    case 'capsule':
      return new THREE.CapsuleGeometry(s.radius, 2 * s.halfHeight, 6, 14);
  }
}

function scaleFor(s: Shape, pad: number): [number, number, number] {
  switch (s.kind) {
    case 'box':
      return [2 * s.hx + 2 * pad, 2 * s.hy + 2 * pad, 2 * s.hz + 2 * pad];
    case 'ball':
      return [s.radius + pad, s.radius + pad, s.radius + pad];
    case 'capsule': {
      const k = (s.radius + pad) / s.radius;
      return [k, (s.halfHeight + s.radius + pad) / (s.halfHeight + s.radius), k];
    }
  }
}

const _m = new THREE.Matrix4();
const _p = new THREE.Vector3();
const _q = new THREE.Quaternion();
const _s = new THREE.Vector3();
const _qa = new Float32Array(4);
const _c = new THREE.Color();
const HIDDEN = new THREE.Matrix4().makeScale(0, 0, 0);
/** The elites' outline (thesis figures 18-19). */
const ELITE_OUTLINE = new THREE.Color(0x39ff6a);

export class RagdollMeshes {
  private groups: Group[] = [];
  private capacity = 0;
  /** Slots in use (0..visible-1) and, of those, the ones drawn: slot -> draw index (-1: not drawn), and back. */
  private visible = 0;
  private drawIndex = new Int32Array(0);
  private drawnSlots = new Int32Array(0);
  private drawnCount = 0;
  /** Each slot's colour (rgb), re-applied when the drawn set changes (instances move). */
  private slotColor = new Float32Array(0);
  /** Outline slot j draws candidate outlined[j]; -1 maps a candidate to no outline. */
  private outlineOf = new Int32Array(0);
  private outlined: number[] = [];
  /** Pelvis position per slot (xyz), as last drawn: what the follow camera tracks. */
  private pelvisBuf = new Float32Array(0);
  private readonly root = new THREE.Group();
  private readonly material: THREE.MeshStandardMaterial;
  /** A translucent figure that casts no shadow (the live view's ghost of the previous best). */
  private readonly ghost: boolean;
  /** White: each outline instance has its own colour (an elite's green, the selected one's white). */
  private readonly outlineMaterial = new THREE.MeshBasicMaterial({ color: 0xffffff, side: THREE.BackSide });
  /** An outlined slot's own colour (undefined: the elites' green). */
  private outlineColorOf: (slot: number) => THREE.Color | undefined = () => undefined;

  constructor(scene: THREE.Scene, capacity: number, opts: { ghost?: boolean } = {}) {
    this.ghost = opts.ghost === true;
    this.material = new THREE.MeshStandardMaterial({
      color: 0xffffff,
      roughness: 0.55,
      metalness: 0.05,
      ...(this.ghost ? { transparent: true, opacity: 0.35, depthWrite: false } : {}),
    });
    scene.add(this.root);
    this.ensureCapacity(capacity);
  }

  get pelvisPositions(): Float32Array {
    return this.pelvisBuf;
  }

  /** (Re)builds the meshes when a population needs more slots than there are. Not a per-frame path. */
  ensureCapacity(n: number): void {
    if (n <= this.capacity) return;
    for (const g of this.groups) {
      this.root.remove(g.mesh, g.outline);
      g.mesh.dispose();
      g.outline.dispose();
      g.geometry.dispose();
    }
    this.groups = [];
    const byKey = new Map<string, number[]>();
    PARTS.forEach((p, i) => {
      const k = groupKey(p.shape);
      if (!byKey.has(k)) byKey.set(k, []);
      byKey.get(k)!.push(i);
    });
    for (const parts of byKey.values()) {
      const shape = PARTS[parts[0]].shape;
      const geometry = geometryFor(shape);
      const scale = new Float32Array(parts.length * 3),
        outlineScale = new Float32Array(parts.length * 3);
      parts.forEach((pi, k) => {
        scale.set(scaleFor(PARTS[pi].shape, 0), k * 3);
        outlineScale.set(scaleFor(PARTS[pi].shape, OUTLINE), k * 3);
      });
      const mesh = new THREE.InstancedMesh(geometry, this.material, n * parts.length);
      mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      mesh.castShadow = !this.ghost;
      mesh.receiveShadow = !this.ghost;
      // Instances move far from where a bounding sphere was last computed: never cull.
      mesh.frustumCulled = false;
      mesh.count = 0;
      const outline = new THREE.InstancedMesh(geometry, this.outlineMaterial, n * parts.length);
      outline.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      outline.frustumCulled = false;
      outline.count = 0;
      const white = new THREE.Color(0xffffff);
      for (let i = 0; i < n * parts.length; i++) {
        mesh.setColorAt(i, white);
        outline.setColorAt(i, ELITE_OUTLINE);
      }
      this.root.add(mesh, outline);
      this.groups.push({ parts, scale, outlineScale, geometry, mesh, outline });
    }
    this.capacity = n;
    this.outlineOf = new Int32Array(n).fill(-1);
    this.pelvisBuf = new Float32Array(n * 3);
    const colors = new Float32Array(n * 3).fill(1);
    colors.set(this.slotColor.subarray(0, Math.min(this.slotColor.length, n * 3)));
    this.slotColor = colors;
    this.drawIndex = new Int32Array(n).fill(-1);
    this.drawnSlots = new Int32Array(n);
    this.setVisibleCount(Math.min(this.visible, n));
    this.setOutlined(this.outlined.filter((s) => s < n));
  }

  /** Slots 0..n-1 are in use and all drawn (a slot without a pose yet stays hidden until `writePose`). */
  setVisibleCount(n: number): void {
    this.ensureCapacity(n);
    this.visible = n;
    const all: number[] = [];
    for (let i = 0; i < n; i++) all.push(i);
    this.setDrawnSlots(all);
  }

  /**
   * Of the slots in use, only `slots` (ascending) are drawn, every one hidden until its next
   * `writePose`; outlines are kept for drawn slots only. Not a per-frame path.
   */
  setDrawnSlots(slots: readonly number[]): void {
    this.drawIndex.fill(-1);
    let m = 0;
    for (const s of slots)
      if (s >= 0 && s < this.visible && this.drawIndex[s] < 0) {
        this.drawIndex[s] = m;
        this.drawnSlots[m++] = s;
      }
    this.drawnCount = m;
    for (const g of this.groups) {
      g.mesh.count = m * g.parts.length;
      for (let i = 0; i < g.mesh.count; i++) g.mesh.setMatrixAt(i, HIDDEN);
      g.mesh.instanceMatrix.needsUpdate = true;
    }
    for (let d = 0; d < m; d++) this.applyColor(this.drawnSlots[d]);
    this.setOutlined(this.outlined);
  }

  get count(): number {
    return this.visible;
  }

  /** Whether a slot in use has instances (is in the drawn set). */
  isDrawn(slot: number): boolean {
    return slot >= 0 && slot < this.visible && this.drawIndex[slot] >= 0;
  }

  /**
   * Candidates drawn with an outline: green (the elites carried over from the previous
   * generation) unless `colorOf` gives a slot its own (the live view's selection: white).
   */
  setOutlined(slots: readonly number[], colorOf?: (slot: number) => THREE.Color | undefined): void {
    this.outlined = slots.slice();
    if (colorOf) this.outlineColorOf = colorOf;
    this.outlineOf.fill(-1);
    let j = 0;
    for (const s of slots)
      if (s < this.capacity && this.drawIndex[s] >= 0 && this.outlineOf[s] < 0) this.outlineOf[s] = j++;
    for (const g of this.groups) {
      const n = g.parts.length;
      g.outline.count = j * n;
      for (let i = 0; i < g.outline.count; i++) g.outline.setMatrixAt(i, HIDDEN);
      for (const s of this.outlined) {
        const oj = s < this.capacity ? this.outlineOf[s] : -1;
        if (oj < 0) continue;
        const c = this.outlineColorOf(s) ?? ELITE_OUTLINE;
        for (let k = 0; k < n; k++) g.outline.setColorAt(oj * n + k, c);
      }
      g.outline.instanceMatrix.needsUpdate = true;
      if (g.outline.instanceColor) g.outline.instanceColor.needsUpdate = true;
    }
  }

  setColor(slot: number, color: THREE.Color): void {
    if (slot < 0 || slot >= this.capacity) return;
    this.slotColor[slot * 3] = color.r;
    this.slotColor[slot * 3 + 1] = color.g;
    this.slotColor[slot * 3 + 2] = color.b;
    this.applyColor(slot);
  }

  private applyColor(slot: number): void {
    if (this.drawIndex[slot] < 0) return;
    _c.setRGB(this.slotColor[slot * 3], this.slotColor[slot * 3 + 1], this.slotColor[slot * 3 + 2]);
    for (const g of this.groups) {
      const base = this.base(slot, g.parts.length);
      for (let k = 0; k < g.parts.length; k++) g.mesh.setColorAt(base + k, _c);
      if (g.mesh.instanceColor) g.mesh.instanceColor.needsUpdate = true;
    }
  }

  /** Hides one slot (e.g. its recording has not arrived). */
  hide(slot: number): void {
    if (this.drawIndex[slot] < 0) return;
    for (const g of this.groups) {
      const base = this.base(slot, g.parts.length);
      for (let k = 0; k < g.parts.length; k++) g.mesh.setMatrixAt(base + k, HIDDEN);
      const j = this.outlineOf[slot];
      if (j >= 0) for (let k = 0; k < g.parts.length; k++) g.outline.setMatrixAt(j * g.parts.length + k, HIDDEN);
    }
  }

  /**
   * Draws slot `slot` between recorded frames a and b of `poses` (blend alpha): positions
   * lerped, rotations slerped, straight from the Float32Array; (dx, dz) moves it on the ground
   * (drawing only). A slot not in the drawn set is skipped.
   */
  writePose(slot: number, poses: Float32Array, a: number, b: number, alpha: number, dx = 0, dz = 0): void {
    if (this.drawIndex[slot] < 0) return;
    const oj = this.outlineOf[slot];
    for (const g of this.groups) {
      const n = g.parts.length;
      for (let k = 0; k < n; k++) {
        const part = g.parts[k];
        const oa = a * FRAME_FLOATS + part * POSE_STRIDE,
          ob = b * FRAME_FLOATS + part * POSE_STRIDE;
        _p.set(
          poses[oa] + (poses[ob] - poses[oa]) * alpha + dx,
          poses[oa + 1] + (poses[ob + 1] - poses[oa + 1]) * alpha,
          poses[oa + 2] + (poses[ob + 2] - poses[oa + 2]) * alpha + dz,
        );
        // slerpFlat reads and writes any indexable array; its typings say number[] only.
        THREE.Quaternion.slerpFlat(
          _qa as unknown as number[],
          0,
          poses as unknown as number[],
          oa + 3,
          poses as unknown as number[],
          ob + 3,
          alpha,
        );
        _q.set(_qa[0], _qa[1], _qa[2], _qa[3]);
        _s.set(g.scale[k * 3], g.scale[k * 3 + 1], g.scale[k * 3 + 2]);
        _m.compose(_p, _q, _s);
        g.mesh.setMatrixAt(this.base(slot, n) + k, _m);
        if (oj >= 0) {
          _s.set(g.outlineScale[k * 3], g.outlineScale[k * 3 + 1], g.outlineScale[k * 3 + 2]);
          _m.compose(_p, _q, _s);
          g.outline.setMatrixAt(oj * n + k, _m);
        }
        if (part === PART.pelvis) {
          this.pelvisBuf[slot * 3] = _p.x;
          this.pelvisBuf[slot * 3 + 1] = _p.y;
          this.pelvisBuf[slot * 3 + 2] = _p.z;
        }
      }
    }
  }

  /** First instance of a drawn slot in a mesh of `n` parts per ragdoll (reverse order, see the class comment). */
  private base(slot: number, n: number): number {
    return (this.drawnCount - 1 - this.drawIndex[slot]) * n;
  }

  /** Uploads this frame's matrices. */
  commit(): void {
    for (const g of this.groups) {
      g.mesh.instanceMatrix.needsUpdate = true;
      if (g.outline.count > 0) g.outline.instanceMatrix.needsUpdate = true;
    }
  }

  /** The candidate slot under the ray, or -1. Only on clicks: bounding spheres are refreshed here. */
  pick(raycaster: THREE.Raycaster): number {
    let best = -1,
      bestDist = Infinity;
    for (const g of this.groups) {
      if (g.mesh.count === 0) continue;
      g.mesh.computeBoundingSphere();
      const hits = raycaster.intersectObject(g.mesh, false);
      for (const h of hits) {
        if (h.instanceId !== undefined && h.distance < bestDist) {
          bestDist = h.distance;
          best = this.drawnSlots[this.drawnCount - 1 - Math.floor(h.instanceId / g.parts.length)];
        }
      }
    }
    return best;
  }
}
