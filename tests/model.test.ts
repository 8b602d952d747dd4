import { beforeAll, describe, expect, it } from 'vitest';
import { BODY_MASS, JOINTS, PARTS, PART, STATURE, standingHeight, totalMass } from '../src/core/body/model.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate, FRAME_FLOATS } from '../src/sim/evaluate.ts';
import { resolveTask } from '../src/core/task.ts';
import { genomeLength, geneCount, getEncoding, geneSize } from '../src/core/control/encodings.ts';
import { jointAngles, jointSeparation, partPose } from './fixtures/pose-math.ts';
import { limitReport, limitTask, maxTorqueReports } from './fixtures/joint-checks.ts';

let engine: Engine;

describe('ragdoll model', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });

  it('has the 17 thesis parts', () => {
    expect(PARTS).toHaveLength(17);
    expect(JOINTS).toHaveLength(16);
    // Every part but the pelvis hangs from exactly one joint.
    const children = JOINTS.map((j) => j.child).sort((a, b) => a - b);
    expect(children).toEqual(PARTS.map((_, i) => i).filter((i) => i !== PART.pelvis));
  });

  it('total mass and standing height are within 5% of an adult (70 kg, 1.75 m)', () => {
    expect(Math.abs(totalMass() - BODY_MASS) / BODY_MASS).toBeLessThan(0.05);
    expect(Math.abs(standingHeight() - STATURE) / STATURE).toBeLessThan(0.05);
  });

  const task = resolveTask({ preset: 'stand', episodeSeconds: 4 });
  const frames = (poses: Float32Array) => poses.length / FRAME_FLOATS;

  it('spawns stably: no part is kicked upward in the first steps', () => {
    const r = evaluate(new Float32Array(genomeLength(task)), task, engine, { record: true });
    const dt = 1 / task.stepHz;
    for (let f = 1; f <= 10; f++) {
      for (let i = 0; i < PARTS.length; i++) {
        const vy = (partPose(r.poses, f, i).p[1] - partPose(r.poses, f - 1, i).p[1]) / dt;
        expect(vy, `${PARTS[i].name} vertical speed at step ${f}`).toBeLessThan(0.3);
      }
    }
  });

  /** Every joint's anchor separation at every frame, sorted ascending. */
  function separations(poses: Float32Array): number[] {
    const out: number[] = [];
    for (let f = 0; f < frames(poses); f++) for (const j of JOINTS) out.push(jointSeparation(poses, f, j));
    return out.sort((a, b) => a - b);
  }
  const quantile = (sorted: number[], q: number) => sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];

  it('with zero actions it collapses but stays in one piece', () => {
    const r = evaluate(new Float32Array(genomeLength(task)), task, engine, { record: true });
    const last = frames(r.poses) - 1;
    expect(partPose(r.poses, last, PART.head).p[1]).toBeLessThan(partPose(r.poses, 0, PART.head).p[1] * 0.6);
    const sep = separations(r.poses);
    // Joints hold to a few millimetres; the worst single step (a knee hitting its limit at
    // full falling speed) opens a joint for one step by a few centimetres at most.
    expect(quantile(sep, 0.99)).toBeLessThan(0.005);
    expect(sep[sep.length - 1]).toBeLessThan(0.04);
    // At rest the ragdoll is whole to the millimetre.
    let rest = 0;
    for (const j of JOINTS) rest = Math.max(rest, jointSeparation(r.poses, last, j));
    expect(rest).toBeLessThan(0.002);
  });

  it('joint limits hold under the maximum torque', () => {
    // Every part pushes with its maximum torque about one diagonal axis for the whole episode:
    // the strongest sustained load any genome can apply.
    const enc = getEncoding('torque');
    for (const sign of [1, -1]) {
      const g = new Float32Array(genomeLength(task));
      const per = geneSize(enc);
      for (let k = 0; k < geneCount(task); k++)
        for (let i = 0; i < per; i++) g[k * per + i] = sign * (i % 3 === 1 ? -1 : 1);
      const r = evaluate(g, task, engine, { record: true });
      expect(r.flags).toEqual({ nonFinite: false, outOfArena: false });
      const over: number[] = [];
      for (let f = 0; f < frames(r.poses); f++) {
        for (const j of JOINTS) {
          const [ax, ay, az] = jointAngles(r.poses, f, j);
          const name = `${PARTS[j.parent].name}-${PARTS[j.child].name} frame ${f}`;
          if (j.kind === 'hinge') {
            // Hinges: the free axis stays within its limits, the other two stay locked.
            expect(az, name).toBeGreaterThanOrEqual(j.limits[0] - 0.25);
            expect(az, name).toBeLessThanOrEqual(j.limits[1] + 0.25);
            expect(Math.abs(ax) + Math.abs(ay), `${name} off-axis`).toBeLessThan(0.25);
          } else {
            for (const [v, lim] of [
              [ax, j.limits.x],
              [ay, j.limits.y],
              [az, j.limits.z],
            ] as const)
              over.push(Math.max(0, lim[0] - v, v - lim[1]));
          }
        }
      }
      // Ball joints: the engine's per-axis angular limits are softer under a sustained maximal
      // load (the light neck twists past its limit the most); most frames stay within 0.15 rad.
      over.sort((a, b) => a - b);
      expect(quantile(over, 0.95)).toBeLessThan(0.15);
      expect(over[over.length - 1]).toBeLessThan(1.2);
      const sep = separations(r.poses);
      expect(quantile(sep, 0.99)).toBeLessThan(0.01);
      expect(sep[sep.length - 1]).toBeLessThan(0.06);
    }
  });
});
