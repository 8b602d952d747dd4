/**
 * The scenario plan (core/scenario/plan.ts) that evaluate(), the pool's scenario units and the
 * farm share: which episodes a candidate takes and when they are enough. Pure, no engine.
 */
import { describe, expect, it } from 'vitest';
import { scenarioPlan } from '../src/core/scenario/plan.ts';
import { scenarioTasks } from '../src/core/scenario/scenarios.ts';
import { resolveTask } from '../src/core/task.ts';

const SCENARIOS = [
  { name: 'flat' },
  { name: 'slope', ground: { kind: 'slope', degrees: 4 } },
  { name: 'short', episodeSeconds: 1 },
];
const ep = (fitness: number) => ({ fitness });

describe('scenarioPlan', () => {
  it('a task without scenarios is one episode, and complete once it is in', () => {
    const plan = scenarioPlan(resolveTask({ preset: 'stand' }));
    expect(plan.tasks).toHaveLength(1);
    expect(plan.names).toEqual(['']);
    expect(plan.later(5)).toEqual([]);
    expect(plan.complete([undefined])).toBe(false);
    expect(plan.complete([ep(1)])).toBe(true);
  });

  it('without a gate every later scenario follows the first', () => {
    const task = resolveTask({ preset: 'stand', scenarios: SCENARIOS });
    const plan = scenarioPlan(task);
    expect(plan.tasks).toEqual(scenarioTasks(task));
    expect(plan.names).toEqual(['flat', 'slope', 'short']);
    expect(plan.first).toBe(0);
    expect(plan.later(-1e9)).toEqual([1, 2]);
    expect(plan.complete([ep(0), ep(0), undefined])).toBe(false);
    expect(plan.complete([ep(0), ep(0), ep(0)])).toBe(true);
    expect(plan.complete([undefined, ep(0), ep(0)])).toBe(false);
  });

  it('below the gate the first episode is all; at or above it, every later one is needed', () => {
    const plan = scenarioPlan(resolveTask({ preset: 'stand', scenarios: SCENARIOS, scenarioGate: 0.5 }));
    expect(plan.later(0.49)).toEqual([]);
    expect(plan.later(0.5)).toEqual([1, 2]);
    expect(plan.complete([ep(0.2), undefined, undefined])).toBe(true);
    expect(plan.complete([ep(0.7), undefined, ep(1)])).toBe(false);
    expect(plan.complete([ep(0.7), ep(1), ep(1)])).toBe(true);
  });

  it('names the scenarios there are when asked for one that is not', () => {
    const plan = scenarioPlan(resolveTask({ preset: 'stand', scenarios: SCENARIOS }));
    expect(plan.task(2).episodeSeconds).toBe(1);
    expect(() => plan.task(3)).toThrow('scenario 3 does not exist: the task has 3 (0-2)');
    expect(() => plan.task(0.5)).toThrow(/scenario 0.5 does not exist/);
  });
});
