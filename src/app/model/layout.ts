/**
 * Where the live view draws each candidate, and which ones it draws. Pure arithmetic on the
 * slots the controller shows: the offsets are a drawing transform only (every simulation starts
 * on the task's start spot, in its own world; nothing here reaches the physics).
 *
 * - overlap: every ragdoll where it was simulated (one pile at the start: what the physics saw);
 * - lanes: side by side across the task's heading, one lane per drawn candidate, centred on the
 *   start, so each walks its own track;
 * - grid: rows and columns around the start (for tasks where the ragdolls stay near it).
 *
 * Lanes and rows are given to the drawn candidates in slot order with no gaps, so hiding some
 * (best only, best + elites) packs the rest together. Lanes never overlap: given how far each
 * candidate's recorded motion strays across the heading (`acrossExtent`), neighbouring lanes are
 * moved apart until the strips their bodies sweep over the whole episode are LANE_GAP apart, so
 * a ragdoll that veers is never drawn over its neighbour.
 */
import { FRAME_FLOATS, POSE_STRIDE } from '../../core/body/pose.ts';

export const LAYOUTS = ['overlap', 'lanes', 'grid'] as const;
export type Layout = (typeof LAYOUTS)[number];
export const SHOW_SETS = ['best', 'elites', 'all'] as const;
export type ShowSet = (typeof SHOW_SETS)[number];

/** Metres between neighbouring lanes: wider than a ragdoll's shoulders and flung arms. */
export const LANE_SPACING = 1.2;
/** Least gap (m) between the strips two neighbouring lanes' bodies sweep (body centres: a limb's own half-width included). */
export const LANE_GAP = 0.3;

/** How far (m) a candidate's bodies stray across the heading, either side of the line through the start. */
export interface Extent {
  lo: number;
  hi: number;
}

/**
 * The across-heading extent of every body over a whole recording (poses: FRAME_FLOATS a frame,
 * position first), measured from the start along (head.z, -head.x), the direction lanes are laid out in.
 */
export function acrossExtent(
  poses: Float32Array,
  start: { x: number; z: number },
  head: { x: number; z: number },
): Extent {
  const ax = head.z,
    az = -head.x;
  let lo = Infinity,
    hi = -Infinity;
  for (let o = 0; o + FRAME_FLOATS <= poses.length; o += FRAME_FLOATS)
    for (let b = o; b < o + FRAME_FLOATS; b += POSE_STRIDE) {
      const u = (poses[b] - start.x) * ax + (poses[b + 2] - start.z) * az;
      if (u < lo) lo = u;
      if (u > hi) hi = u;
    }
  return lo <= hi ? { lo, hi } : { lo: 0, hi: 0 };
}

/**
 * Each drawn lane's centre (m along the across direction), centred on the start: LANE_SPACING
 * apart, more where the neighbours' extents (null: not known yet, taken as none) would come
 * closer than LANE_GAP.
 */
export function laneCentres(m: number, extentOf: (r: number) => Extent | null | undefined): number[] {
  const u: number[] = [];
  for (let r = 0; r < m; r++) {
    if (r === 0) {
      u.push(0);
      continue;
    }
    const a = extentOf(r - 1),
      b = extentOf(r);
    const need = (a ? a.hi : 0) - (b ? b.lo : 0) + LANE_GAP;
    u.push(u[r - 1] + Math.max(LANE_SPACING, need));
  }
  const mid = m > 0 ? (u[0] + u[m - 1]) / 2 : 0;
  return u.map((x) => x - mid);
}

/** Metres between grid columns (across the heading) and rows (along it). */
export const GRID_ACROSS = 1.6;
export const GRID_ALONG = 2.4;

export function isLayout(s: string): s is Layout {
  return (LAYOUTS as readonly string[]).includes(s);
}
export function isShowSet(s: string): s is ShowSet {
  return (SHOW_SETS as readonly string[]).includes(s);
}

/**
 * Slots to draw, ascending. `best`: the best known (slot 0 while no result is known: the slot the
 * view follows then); `elites`: that and every elite; `all`: every slot.
 */
export function visibleSlots(show: ShowSet, count: number, bestSlot: number, elite: readonly boolean[]): number[] {
  if (count <= 0) return [];
  const best = bestSlot >= 0 && bestSlot < count ? bestSlot : 0;
  const out: number[] = [];
  for (let i = 0; i < count; i++) {
    if (show === 'all' || i === best || (show === 'elites' && elite[i])) out.push(i);
  }
  return out;
}

/** The task's heading on the ground (unit x, z): from the start to the target, +x when they coincide. */
export function heading(start: { x: number; z: number }, target: { x: number; z: number }): { x: number; z: number } {
  const dx = target.x - start.x,
    dz = target.z - start.z;
  const len = Math.sqrt(dx * dx + dz * dz);
  return len > 1e-9 ? { x: dx / len, z: dz / len } : { x: 1, z: 0 };
}

/** Columns of a grid of `m` cells: the smallest square that holds them. */
export function gridColumns(m: number): number {
  return m <= 0 ? 0 : Math.ceil(Math.sqrt(m) - 1e-9);
}

/**
 * Per slot (x, z) drawing offsets into `out` (2 floats a slot, `count` slots; resized when
 * short): the drawn slots `visible` get their place in `layout`, every other slot 0. Lanes run
 * along `head`, side by side across it; their centre line and the grid's centre are the start.
 * `extents` (per slot, acrossExtent of its recording) widens lanes so that none overlaps.
 */
export function layoutOffsets(
  layout: Layout,
  count: number,
  visible: readonly number[],
  head: { x: number; z: number },
  out?: Float32Array,
  extents?: readonly (Extent | null | undefined)[],
): Float32Array {
  const offsets = out && out.length >= count * 2 ? out : new Float32Array(count * 2);
  offsets.fill(0);
  if (layout === 'overlap') return offsets;
  // "Across": the ground direction at right angles to the heading, (z, -x).
  const ax = head.z,
    az = -head.x;
  const m = visible.length;
  const cols = layout === 'lanes' ? m : gridColumns(m);
  const rows = cols > 0 ? Math.ceil(m / cols) : 0;
  const lanes = layout === 'lanes' ? laneCentres(m, (r) => extents?.[visible[r]]) : null;
  for (let r = 0; r < m; r++) {
    const slot = visible[r];
    if (slot < 0 || slot >= count) continue;
    const col = r % cols,
      row = Math.floor(r / cols);
    const u = lanes ? lanes[r] : (col - (cols - 1) / 2) * GRID_ACROSS;
    // Later rows behind the first, so a walker heads away from the rows behind it.
    const v = layout === 'grid' ? -(row - (rows - 1) / 2) * GRID_ALONG : 0;
    // `|| 0`: a centre lane is at 0, not -0 (0 times a negative direction).
    offsets[slot * 2] = u * ax + v * head.x || 0;
    offsets[slot * 2 + 1] = u * az + v * head.z || 0;
  }
  return offsets;
}

/**
 * Radius (m) of the ground around the start that the drawn ragdolls of a layout cover, with a
 * margin for a ragdoll's own size: the live view frames it when the layout changes. `farthest`:
 * the largest drawn offset (m from the start), when lanes were widened.
 */
export function layoutRadius(layout: Layout, m: number, farthest = 0): number {
  const margin = 1.5;
  if (layout === 'overlap' || m <= 1) return margin;
  // `farthest`: the drawn offset farthest from the start (lanes widened for candidates that veer).
  if (layout === 'lanes') return Math.max(((m - 1) / 2) * LANE_SPACING, farthest) + margin;
  const cols = gridColumns(m),
    rows = Math.ceil(m / cols);
  const w = ((cols - 1) / 2) * GRID_ACROSS,
    h = ((rows - 1) / 2) * GRID_ALONG;
  return Math.sqrt(w * w + h * h) + margin;
}

/**
 * Each drawn slot's acrossExtent, measured once per recording (a recording arriving for a slot is
 * measured; one already measured is not): what widens the lanes (layoutOffsets' `extents`).
 */
export class TrackExtents {
  readonly extents: (Extent | null)[] = [];
  private of: (Float32Array | null)[] = [];

  clear(): void {
    this.extents.length = 0;
    this.of = [];
  }

  /** Measures the slots whose recording changed; whether any did (then lay out again). */
  update(
    slots: readonly number[],
    tracks: readonly (Float32Array | null)[],
    start: { x: number; z: number },
    target: { x: number; z: number },
  ): boolean {
    let changed = false;
    for (const slot of slots) {
      const t = tracks[slot] ?? null;
      if (t === (this.of[slot] ?? null)) continue;
      this.of[slot] = t;
      this.extents[slot] = t ? acrossExtent(t, start, heading(start, target)) : null;
      changed = true;
    }
    return changed;
  }
}

/**
 * The slot nearest a click among `points` (client coordinates per slot; null: not drawn), within
 * `radius` px, the vertical distance counted at 0.6 (the pelvis is mid-height: a click on the head
 * or the feet is still that ragdoll); -1 when none is that near.
 */
export function nearestSlot(
  slots: readonly number[],
  point: (slot: number) => { x: number; y: number } | null,
  x: number,
  y: number,
  radius: number,
): number {
  let best = radius * radius,
    hit = -1;
  for (const slot of slots) {
    const p = point(slot);
    if (!p) continue;
    const dx = p.x - x,
      dy = (p.y - y) * 0.6;
    if (dx * dx + dy * dy < best) {
      best = dx * dx + dy * dy;
      hit = slot;
    }
  }
  return hit;
}
