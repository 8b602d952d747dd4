/**
 * What the page draws of a task's scenario (src/app/scenario): the ground mesh lies on the
 * simulator's own ground model (core/scenario/ground.ts) at every vertex, and a recording's pushes
 * are drawn exactly at the frames they act, on their part.
 */
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { FRAME_FLOATS, POSE_STRIDE } from '../src/core/body/pose.ts';
import { PART } from '../src/core/body/model.ts';
import { groundHeight, groundModel } from '../src/core/scenario/ground.ts';
import { resolveTask } from '../src/core/task.ts';
import { GroundMesh } from '../src/app/scenario/ground-mesh.ts';
import { ScenarioDecor } from '../src/app/scenario/decor.ts';

const LIFT = 0.003;

describe('GroundMesh', () => {
  for (const ground of [
    { kind: 'slope', degrees: 5 },
    { kind: 'slope', degrees: -8 },
    { kind: 'bumps', amplitude: 0.03, wavelength: 0.8, seed: 7 },
  ] as const) {
    it(`${ground.kind} ${JSON.stringify(ground)}: every vertex on the ground model's surface`, () => {
      const task = resolveTask({ preset: 'walk', ground, target: { x: 3, z: 4, radius: 0.5 } });
      const scene = new THREE.Scene();
      const g = new GroundMesh(scene);
      g.set(task);
      const pos = g.drawn!.geometry.attributes.position;
      const m = groundModel(task);
      let worst = 0,
        nonzero = 0;
      for (let i = 0; i < pos.count; i++) {
        const want = groundHeight(m, pos.getX(i), pos.getZ(i));
        worst = Math.max(worst, Math.abs(pos.getY(i) - LIFT - want));
        if (Math.abs(want) > 1e-3) nonzero++;
      }
      // float32 vertex positions: within a micrometre of the model, and the ground is not flat.
      expect(worst).toBeLessThan(1e-5);
      expect(nonzero).toBeGreaterThan(pos.count / 4);
    });
  }

  it('flat ground draws nothing (the stage grid is the ground)', () => {
    const scene = new THREE.Scene();
    const g = new GroundMesh(scene);
    g.set(resolveTask({ preset: 'walk' }));
    expect(g.drawn).toBeNull();
  });
});

describe('ScenarioDecor', () => {
  it('draws a push as an arrow at its part exactly from its first to its last step', () => {
    const task = resolveTask({
      preset: 'walk',
      pushes: [{ at: 0.5, part: 'chest', force: { x: 0, y: 0, z: 250 }, seconds: 0.2 }],
    });
    const frames = 61;
    const poses = new Float32Array(frames * FRAME_FLOATS);
    for (let k = 0; k < frames; k++) poses[k * FRAME_FLOATS + PART.chest * POSE_STRIDE + 1] = 1 + k / 100;
    const scene = new THREE.Scene();
    const d = new ScenarioDecor(scene);
    d.load(task, poses);
    const arrows = () =>
      scene.children.filter((c): c is THREE.ArrowHelper => c instanceof THREE.ArrowHelper && c.visible);
    const shown: number[] = [];
    for (let k = 0; k < frames; k++) {
      d.frame(k, poses);
      const a = arrows();
      if (a.length > 0) {
        shown.push(k);
        // The tip at the part: origin + direction * length is the chest's position at frame k.
        const tip = a[0].position.clone().add(new THREE.Vector3(0, 0, 1).multiplyScalar(250 / 300));
        expect(tip.y).toBeCloseTo(1 + k / 100, 5);
        expect(tip.z).toBeCloseTo(0, 5);
      }
    }
    // 0.5 s at 60 Hz = step 30, for 0.2 s = 12 steps.
    expect(shown).toEqual(Array.from({ length: 12 }, (_, i) => 30 + i));
  });
});
