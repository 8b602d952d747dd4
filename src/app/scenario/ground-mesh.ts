/**
 * The ground a task walks on, drawn from the same model the simulator builds its colliders from
 * (core/scenario/ground.ts groundModel): nothing for flat ground (the stage's grid is it), a
 * tilted strip for a slope, the heightfield's own heights as a mesh for bumps. Shaded by height
 * so that 3 cm bumps can be seen.
 */
import * as THREE from 'three';
import {
  BUMPS_BEHIND,
  groundHeight,
  groundModel,
  type GroundModel,
  type GroundTask,
} from '../../core/scenario/ground.ts';
import { unreachable } from '../../core/util/unreachable.ts';

/** Drawn slope: from SLOPE_BEHIND metres behind the start to SLOPE_AHEAD ahead, SLOPE_WIDTH across. */
const SLOPE_BEHIND = 4,
  SLOPE_AHEAD = 60,
  SLOPE_WIDTH = 12;
/** Lifted this far over the collider's surface so the stage's flat grid does not show through. */
const LIFT = 0.003;

export class GroundMesh {
  private mesh: THREE.Mesh | null = null;
  private key = '';
  private readonly material = new THREE.MeshStandardMaterial({
    vertexColors: true,
    roughness: 0.9,
    metalness: 0,
    side: THREE.DoubleSide,
  });

  constructor(private readonly scene: THREE.Scene) {}

  /** Shows the task's ground (rebuilt only when it changes). */
  set(task: GroundTask): void {
    const key = JSON.stringify([task.ground ?? null, task.start, task.target]);
    if (key === this.key) return;
    this.key = key;
    if (this.mesh) {
      this.scene.remove(this.mesh);
      this.mesh.geometry.dispose();
      this.mesh = null;
    }
    const m = groundModel(task);
    const geometry = groundGeometry(m);
    if (!geometry) return;
    this.mesh = new THREE.Mesh(geometry, this.material);
    this.mesh.receiveShadow = true;
    this.mesh.name = `ground-${m.kind}`;
    this.scene.add(this.mesh);
  }

  /** The mesh on screen (null: flat ground). For tests. */
  get drawn(): THREE.Mesh | null {
    return this.mesh;
  }
}

/** The mesh of a ground model (null: flat, which the stage's grid is). */
function groundGeometry(m: GroundModel): THREE.BufferGeometry | null {
  switch (m.kind) {
    case 'flat':
      return null;
    case 'slope':
      return slopeGeometry(m);
    case 'bumps':
      return bumpsGeometry(m);
    default:
      return unreachable(m, 'ground kind');
  }
}

/** A grid over (along, across) in the walk's frame, each vertex at the model's height there. */
function grid(
  m: Exclude<GroundModel, { kind: 'flat' }>,
  along: number[],
  across: number[],
  height: (i: number, j: number, x: number, z: number) => number,
  range: [number, number],
): THREE.BufferGeometry {
  const nu = along.length,
    nv = across.length;
  const pos = new Float32Array(nu * nv * 3),
    col = new Float32Array(nu * nv * 3);
  const lo = new THREE.Color(0x26303f),
    hi = new THREE.Color(0x6b7f9e),
    c = new THREE.Color();
  for (let i = 0; i < nu; i++) {
    for (let j = 0; j < nv; j++) {
      const a = along[i],
        b = across[j];
      const x = m.sx + a * m.dx - b * m.dz,
        z = m.sz + a * m.dz + b * m.dx;
      const y = height(i, j, x, z);
      const k = (i * nv + j) * 3;
      pos[k] = x;
      pos[k + 1] = y + LIFT;
      pos[k + 2] = z;
      const t = range[1] > range[0] ? (y - range[0]) / (range[1] - range[0]) : 0.5;
      // Every metre along the walk a lighter line: distance reads on a slope too.
      const line = Math.abs(a - Math.round(a)) < 0.02 ? 0.25 : 0;
      c.copy(lo).lerp(hi, Math.min(1, Math.max(0, t)) * 0.75 + line);
      col[k] = c.r;
      col[k + 1] = c.g;
      col[k + 2] = c.b;
    }
  }
  const index: number[] = [];
  for (let i = 0; i < nu - 1; i++) {
    for (let j = 0; j < nv - 1; j++) {
      const p = i * nv + j,
        q = p + nv;
      index.push(p, p + 1, q, q, p + 1, q + 1);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.BufferAttribute(col, 3));
  g.setIndex(index);
  g.computeVertexNormals();
  return g;
}

function slopeGeometry(m: Extract<GroundModel, { kind: 'slope' }>): THREE.BufferGeometry {
  const along: number[] = [];
  for (let a = -SLOPE_BEHIND; a <= SLOPE_AHEAD; a += 0.5) along.push(a);
  const across = [-SLOPE_WIDTH / 2, 0, SLOPE_WIDTH / 2];
  const h = (x: number, z: number) => groundHeight(m, x, z);
  return grid(m, along, across, (_i, _j, x, z) => h(x, z), [
    -SLOPE_BEHIND * Math.abs(m.tan),
    SLOPE_AHEAD * Math.abs(m.tan),
  ]);
}

function bumpsGeometry(m: Extract<GroundModel, { kind: 'bumps' }>): THREE.BufferGeometry {
  const along: number[] = [],
    across: number[] = [];
  for (let c = 0; c <= m.cols; c++) along.push(c * m.cell - BUMPS_BEHIND);
  for (let r = 0; r <= m.rows; r++) across.push(r * m.cell - (m.rows * m.cell) / 2);
  let max = 0;
  for (const v of m.heights) max = Math.max(max, v);
  // The collider's own heights (Rapier's column-major layout: row + col * (rows + 1)).
  return grid(m, along, across, (i, j) => m.heights[j + i * (m.rows + 1)], [0, max]);
}
