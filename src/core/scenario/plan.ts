/**
 * Which episodes a scenario task's candidate takes, and when they are enough: the first
 * scenario always; the later ones only if the first passes the gate (task.scenarioGate). One
 * plan for every scheduler of scenario episodes (evaluate() in one thread, the pool's
 * (candidate, scenario) units, the farm's jobs), so they cannot disagree on which episodes a
 * candidate's result is made of. Pure: no engine here.
 */
import type { TaskConfig } from '../task.ts';
import { passesGate, scenarioNames, scenarioTasks } from './scenarios.ts';

export interface ScenarioPlan {
  /** Each scenario's own task, in order (a task without scenarios: itself, alone). */
  readonly tasks: readonly TaskConfig[];
  /** The scenarios' names, in order ('' for a task without scenarios). */
  readonly names: readonly string[];
  /** The scenario to simulate first, for every candidate. */
  readonly first: 0;
  /**
   * The scenarios simulated once the first one's fitness is known: every later one if it
   * passes the gate, none otherwise (and none for a task of one scenario).
   */
  later(firstFitness: number): readonly number[];
  /**
   * Whether a candidate's episodes (by scenario; undefined: not in yet) are all its result
   * needs: the first, and every later one unless the first was gated out.
   */
  complete(episodes: readonly ({ fitness: number } | undefined)[]): boolean;
  /** Scenario `i`'s task; throws a RangeError naming the scenarios there are. */
  task(i: number): TaskConfig;
}

export function scenarioPlan(task: TaskConfig): ScenarioPlan {
  const tasks = scenarioTasks(task);
  const rest = tasks.map((_, i) => i).slice(1);
  const later = (firstFitness: number): readonly number[] => (passesGate(task, firstFitness) ? rest : []);
  return {
    tasks,
    names: scenarioNames(task),
    first: 0,
    later,
    complete(episodes) {
      const first = episodes[0];
      if (!first) return false;
      return later(first.fitness).every((s) => episodes[s] !== undefined);
    },
    task(i) {
      if (!(Number.isInteger(i) && i >= 0 && i < tasks.length))
        throw new RangeError(`scenario ${i} does not exist: the task has ${tasks.length} (0-${tasks.length - 1})`);
      return tasks[i];
    },
  };
}
