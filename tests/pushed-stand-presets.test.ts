/**
 * The reach and course presets scored pushed while standing at their last flag: their eight
 * pushes are the task's own (not scenarios of another length), so the thesis's version
 * (--encoding torque) and a shorter episode stay valid runs, and a short episode never meets them
 * (the golden vectors' 3 s cases replay unchanged). Real Rapier.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { resolvePushes } from '../src/core/scenario/pushes.ts';
import { resolveTask } from '../src/core/task.ts';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { decodeGenome } from '../src/core/runfile/codec.ts';
import type { Push } from '../src/core/scenario/pushes.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';

let engine: Engine;
beforeAll(async () => {
  engine = await loadEngine();
});

describe('the reach preset, pushed while standing', () => {
  const task = resolveTask({ preset: 'reach' });
  const pushes = resolvePushes(task.pushes);

  it('pushes eight times from directions 45 degrees apart, none within 20 degrees of the judge’s eight', () => {
    expect(pushes).toHaveLength(8);
    const degrees = pushes.map((p) => (Math.atan2(p.force.z, p.force.x) * 180) / Math.PI);
    const sorted = [...degrees].sort((a, b) => a - b);
    for (let i = 1; i < sorted.length; i++) expect(sorted[i] - sorted[i - 1]).toBeCloseTo(45, 6);
    // The judge pushes at multiples of 45 degrees from the walking direction (+x here): the
    // trained directions lie between them, so a stand cannot pass by learning the judged ones.
    for (const d of degrees) {
      const off = Math.abs(d - 45 * Math.round(d / 45));
      expect(off).toBeGreaterThanOrEqual(19.9);
      expect(off).toBeLessThanOrEqual(25.1);
    }
    for (const p of pushes) {
      expect(p.part).toBe('pelvis');
      expect(Math.hypot(p.force.x, p.force.z)).toBeCloseTo(150, 9);
      expect(p.seconds).toBe(0.2);
    }
  });

  it('pushes only once it stands (after 14 s), at least 2.3 s apart, the last 3 s before the end', () => {
    expect(pushes[0].at).toBeGreaterThan(14);
    for (let i = 1; i < pushes.length; i++) expect(pushes[i].at - pushes[i - 1].at).toBeGreaterThan(2.3);
    expect(task.episodeSeconds - pushes[pushes.length - 1].at).toBeGreaterThan(3);
  });

  it('every encoding’s reach is a valid run: the torque genome sized by the episode, and a shorter episode', () => {
    const torque = resolveRunConfig({ task: { preset: 'reach', encoding: { name: 'torque' } } });
    expect(torque.task.episodeSeconds).toBe(40);
    expect(torque.task.pushes).toEqual(task.pushes);
    const short = resolveRunConfig({ task: { preset: 'reach', episodeSeconds: 10, encoding: { name: 'torque' } } });
    expect(short.task.episodeSeconds).toBe(10);
  });

  it('a 3 s episode meets none of the pushes: bit for bit the same episode as with none', () => {
    const nominal = decodeGenome(resolveRunConfig({ task: { preset: 'reach' } }).ga.init!.genome);
    const three = resolveTask({ preset: 'reach', episodeSeconds: 3 });
    const pushed = evaluate(nominal, three, engine);
    const none = evaluate(nominal, { ...three, pushes: [] }, engine);
    expect(pushed.stateHash).toBe(none.stateHash);
    expect(Object.is(pushed.fitness, none.fitness)).toBe(true);
    // ... and the pushes do act once the episode reaches them (the first at 14.5 s).
    const first = pushes[0];
    const early = { ...three, pushes: [{ ...first, at: 1 }] };
    expect(evaluate(nominal, early, engine).stateHash).not.toBe(none.stateHash);
  });
});

/** Degrees of a push from a walking direction (dx, dz), and how far it lies from the nearest multiple of 45. */
function offJudged(p: Push, dx: number, dz: number): number {
  const d = ((Math.atan2(p.force.z, p.force.x) - Math.atan2(dz, dx)) * 180) / Math.PI;
  return Math.abs(d - 45 * Math.round(d / 45));
}

describe('the course preset, pushed while standing at the last flag', () => {
  const task = resolveTask({ preset: 'course' });
  const pushes = resolvePushes(task.pushes);

  it('pushes eight times, 45 degrees apart, 21-24 degrees from the judge’s directions (from the start-to-target line)', () => {
    expect(pushes).toHaveLength(8);
    const dx = task.target.x - task.start.x,
      dz = task.target.z - task.start.z;
    for (const p of pushes) {
      expect(offJudged(p, dx, dz)).toBeGreaterThan(21);
      expect(offJudged(p, dx, dz)).toBeLessThan(24);
      expect(Math.hypot(p.force.x, p.force.z)).toBeCloseTo(150, 9);
    }
    const degrees = pushes.map((p) => (Math.atan2(p.force.z, p.force.x) * 180) / Math.PI).sort((a, b) => a - b);
    for (let i = 1; i < degrees.length; i++) expect(degrees[i] - degrees[i - 1]).toBeCloseTo(45, 6);
  });

  it('pushes after the nominal walk reaches the last flag (about 24 s), at least 2 s apart, the last 3 s before the end', () => {
    expect(pushes[0].at).toBeGreaterThan(31);
    for (let i = 1; i < pushes.length; i++) expect(pushes[i].at - pushes[i - 1].at).toBeGreaterThan(2);
    expect(task.episodeSeconds - pushes[pushes.length - 1].at).toBeGreaterThan(3);
    expect(() => resolveRunConfig({ task: { preset: 'course', encoding: { name: 'torque' } } })).not.toThrow();
  });
});
