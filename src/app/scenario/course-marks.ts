/**
 * A course on the stage: a flag (ring and pole) per waypoint, the one the walker heads for
 * highlighted, and the path walked as a line under the pelvis. The start and the final target
 * are the stage's own markers (scene.ts setZones).
 */
import * as THREE from 'three';
import type { TaskConfig } from '../../core/task.ts';

const WAYPOINT = 0x7aa7ff,
  NEXT = 0xffd166,
  PATH = 0x3ddc84;
/** Points of the path walked the line holds at most (older ones are dropped in halves). */
const PATH_POINTS = 4096;

export class CourseMarks {
  private readonly group = new THREE.Group();
  private marks: THREE.Object3D[] = [];
  private readonly ringGeo = new THREE.RingGeometry(0.92, 1, 48);
  private readonly poleGeo = new THREE.CylinderGeometry(0.015, 0.015, 1.2, 6);
  private readonly pathPos = new Float32Array(PATH_POINTS * 3);
  private readonly pathGeo = new THREE.BufferGeometry();
  private pathCount = 0;
  private key = '';

  constructor(scene: THREE.Scene) {
    this.pathGeo.setAttribute('position', new THREE.BufferAttribute(this.pathPos, 3));
    this.pathGeo.setDrawRange(0, 0);
    const line = new THREE.Line(
      this.pathGeo,
      new THREE.LineBasicMaterial({ color: PATH, transparent: true, opacity: 0.8 }),
    );
    line.frustumCulled = false;
    this.group.add(line);
    scene.add(this.group);
  }

  /** Shows the task's waypoints (none: nothing) and clears the path. */
  set(task: Pick<TaskConfig, 'waypoints'>): void {
    this.clearPath();
    const key = JSON.stringify(task.waypoints ?? []);
    if (key === this.key) return;
    this.key = key;
    for (const m of this.marks) this.group.remove(m);
    this.marks = (task.waypoints ?? []).map((w) => {
      const g = new THREE.Group();
      const ring = new THREE.Mesh(
        this.ringGeo,
        new THREE.MeshBasicMaterial({ color: WAYPOINT, transparent: true, opacity: 0.9 }),
      );
      ring.rotation.x = -Math.PI / 2;
      ring.scale.setScalar(w.radius);
      ring.position.y = 0.006;
      const pole = new THREE.Mesh(this.poleGeo, new THREE.MeshBasicMaterial({ color: WAYPOINT }));
      pole.position.y = 0.6;
      g.add(ring, pole);
      g.position.set(w.x, 0, w.z);
      this.group.add(g);
      return g;
    });
  }

  /** Highlights the waypoint the walker heads for (an index past the waypoints: none). */
  highlight(zone: number): void {
    this.marks.forEach((g, i) => {
      for (const c of g.children)
        ((c as THREE.Mesh).material as THREE.MeshBasicMaterial).color.setHex(
          i === zone ? NEXT : i < zone ? 0x4a5568 : WAYPOINT,
        );
    });
  }

  /** Hides the waypoints (a move of the flag replaces the course). */
  hideWaypoints(): void {
    for (const g of this.marks) g.visible = false;
  }

  showWaypoints(): void {
    for (const g of this.marks) g.visible = true;
  }

  clearPath(): void {
    this.pathCount = 0;
    this.pathGeo.setDrawRange(0, 0);
  }

  /** Adds a point of the path walked (the pelvis on the ground). */
  addPathPoint(x: number, y: number, z: number): void {
    if (this.pathCount === PATH_POINTS) {
      // Keep the newer half.
      this.pathPos.copyWithin(0, (PATH_POINTS / 2) * 3);
      this.pathCount = PATH_POINTS / 2;
    }
    const o = this.pathCount++ * 3;
    this.pathPos[o] = x;
    this.pathPos[o + 1] = y;
    this.pathPos[o + 2] = z;
    (this.pathGeo.attributes.position as THREE.BufferAttribute).needsUpdate = true;
    this.pathGeo.setDrawRange(0, this.pathCount);
  }

  /** The path of a whole recording (every `every` frames), up to frame `upTo`. */
  setPath(points: Float32Array, count: number): void {
    const n = Math.min(count, PATH_POINTS);
    this.pathPos.set(points.subarray(0, n * 3));
    this.pathCount = n;
    (this.pathGeo.attributes.position as THREE.BufferAttribute).needsUpdate = true;
    this.pathGeo.setDrawRange(0, n);
  }
}
