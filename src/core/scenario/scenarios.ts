/**
 * Scenario-based evaluation (Wang, Fleet, Hertzmann 2009 optimised one walking controller over
 * several perturbed episodes at once): a task with `scenarios` is simulated once per scenario,
 * each the task with the scenario's fields replaced, and its fitness is the worst (or the mean)
 * of theirs. A scenario's task is an ordinary task without scenarios, so every part of the
 * simulator and the page treats it as one episode.
 */
import type { ScenarioConfig, TaskConfig } from '../task.ts';

/** The task of each scenario, in order; a task without scenarios is its own one scenario. */
export function scenarioTasks(task: TaskConfig): TaskConfig[] {
  if (!task.scenarios) return [task];
  return task.scenarios.map((sc) => scenarioTask(task, sc));
}

/** The task with a scenario's fields replaced (and no scenarios of its own). */
export function scenarioTask(task: TaskConfig, sc: ScenarioConfig): TaskConfig {
  const { scenarios: _s, aggregate: _a, scenarioGate: _g, ...base } = task;
  const out: TaskConfig = { ...base };
  if (sc.episodeSeconds !== undefined) out.episodeSeconds = sc.episodeSeconds;
  if (sc.pushes !== undefined) out.pushes = sc.pushes;
  if (sc.ground !== undefined) out.ground = sc.ground;
  if (sc.target !== undefined) out.target = sc.target;
  if (sc.waypoints !== undefined) out.waypoints = sc.waypoints;
  return out;
}

/** The scenarios' names, in order ('' for a task without scenarios). */
export function scenarioNames(task: TaskConfig): string[] {
  return task.scenarios ? task.scenarios.map((s) => s.name) : [''];
}

/** The candidate's fitness from its scenarios' fitnesses. */
export function aggregateFitness(task: TaskConfig, fitness: readonly number[]): number {
  if (fitness.length === 0) return 0;
  if ((task.aggregate ?? 'min') === 'min') return Math.min(...fitness);
  let s = 0;
  for (const f of fitness) s += f;
  return s / fitness.length;
}

/** Whether the scenarios after the first are simulated, given the first's fitness. */
export function passesGate(task: TaskConfig, first: number): boolean {
  return task.scenarioGate === undefined || first >= task.scenarioGate;
}
