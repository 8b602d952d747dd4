/**
 * The live view's colours: gold for the best of the generation on screen, green (with a green
 * outline) for the elites carried over, muted slate tones for new candidates, and a magenta
 * outline (and ring) for the selected one, unlike any body colour.
 */
import * as THREE from 'three';
import type { Shown } from './model/evolve-controller.ts';
import type { RagdollMeshes } from './ragdoll-mesh.ts';

const COLOR_BEST = new THREE.Color(0xffc83d);
const COLOR_ELITE = new THREE.Color(0x6fdc7a);
export const COLOR_SELECTED = 0xff4fd8;
const COLOR_SELECTED_OUTLINE = new THREE.Color(COLOR_SELECTED);
const scratch = new THREE.Color();

/**
 * New candidates in muted slate tones (a small spread tells neighbours apart), darker than the
 * gold best and the green elites, so those stand out of the heap at the start zone.
 */
export function baseColor(slot: number, out: THREE.Color = scratch): THREE.Color {
  const k = (slot * 7) % 12;
  return out.setHSL(0.58 + k * 0.01, 0.12 + (k % 3) * 0.04, 0.36 + (k % 4) * 0.035);
}

/** Every slot's colour and the outlines (the elites', the selected slot's; -1: none selected). */
export function paintShown(meshes: RagdollMeshes, shown: Shown, selected: number): void {
  const slots = shown.elite.flatMap((e, i) => (e && shown.kind === 'generation' ? [i] : []));
  if (selected >= 0 && selected < shown.candidate.length && !slots.includes(selected)) slots.push(selected);
  meshes.setOutlined(slots, (s) => (s === selected ? COLOR_SELECTED_OUTLINE : undefined));
  for (let i = 0; i < shown.candidate.length; i++)
    meshes.setColor(i, i === shown.bestSlot ? COLOR_BEST : shown.elite[i] ? COLOR_ELITE : baseColor(i));
}
