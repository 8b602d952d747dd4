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
 * (best only, best + elites) packs the rest together.
 */

export const LAYOUTS = ['overlap', 'lanes', 'grid'] as const;
export type Layout = (typeof LAYOUTS)[number];
export const SHOW_SETS = ['best', 'elites', 'all'] as const;
export type ShowSet = (typeof SHOW_SETS)[number];

/** Metres between neighbouring lanes: wider than a ragdoll's shoulders and flung arms. */
export const LANE_SPACING = 1.2;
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
 */
export function layoutOffsets(
  layout: Layout,
  count: number,
  visible: readonly number[],
  head: { x: number; z: number },
  out?: Float32Array,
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
  const across = layout === 'lanes' ? LANE_SPACING : GRID_ACROSS;
  for (let r = 0; r < m; r++) {
    const slot = visible[r];
    if (slot < 0 || slot >= count) continue;
    const col = r % cols,
      row = Math.floor(r / cols);
    const u = (col - (cols - 1) / 2) * across;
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
 * margin for a ragdoll's own size: the live view frames it when the layout changes.
 */
export function layoutRadius(layout: Layout, m: number): number {
  const margin = 1.5;
  if (layout === 'overlap' || m <= 1) return margin;
  if (layout === 'lanes') return ((m - 1) / 2) * LANE_SPACING + margin;
  const cols = gridColumns(m),
    rows = Math.ceil(m / cols);
  const w = ((cols - 1) / 2) * GRID_ACROSS,
    h = ((rows - 1) / 2) * GRID_ALONG;
  return Math.sqrt(w * w + h * h) + margin;
}
