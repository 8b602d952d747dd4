/**
 * The scenario task and candidates the scenario-unit tests share: three short scenarios of the
 * stand preset (torque encoding), six drawn candidates, and a gate set
 * between their first-scenario fitnesses, so some candidates are simulated in every scenario
 * and the others only in the first.
 */
import { randomGenome } from '../src/core/control/encodings.ts';
import { scenarioTasks } from '../src/core/scenario/scenarios.ts';
import { resolveTask, type TaskConfig } from '../src/core/task.ts';
import { Rng } from '../src/core/util/rng.ts';
import type { Engine } from '../src/sim/engine.ts';
import { evaluate, type EvalResult } from '../src/sim/evaluate.ts';

const SCENARIOS = [
  { name: 'flat' },
  { name: 'pushed', pushes: [{ at: 0.3, part: 'pelvis', force: { x: -200, y: 0, z: 100 }, seconds: 0.2 }] },
  { name: 'uphill', ground: { kind: 'slope', degrees: 4 } },
];

export interface UnitFixture {
  task: TaskConfig;
  genomes: Float32Array[];
  /** evaluate(genome, task) of each candidate in this thread: the whole-candidate results. */
  whole: EvalResult[];
  /** Candidates whose first scenario passes the gate. */
  passing: number[];
}

/** The fixture on `engine` (the whole-candidate results are simulated in this thread). */
export function unitFixture(engine: Engine): UnitFixture {
  const open = resolveTask({ preset: 'stand', episodeSeconds: 1, scenarios: SCENARIOS });
  const rng = Rng.from(17, 'scenario-units');
  const genomes = Array.from({ length: 6 }, () => randomGenome(open, rng));
  // The gate: the median of the candidates' first-scenario fitnesses, so that both sides are taken.
  const first = genomes.map((g) => evaluate(g, scenarioTasks(open)[0], engine).fitness);
  const sorted = [...first].sort((a, b) => a - b);
  const gate = sorted[Math.floor(sorted.length / 2)];
  const task = resolveTask({ preset: 'stand', episodeSeconds: 1, scenarios: SCENARIOS, scenarioGate: gate });
  const passing = first.flatMap((f, i) => (f >= gate ? [i] : []));
  if (passing.length === 0 || passing.length === genomes.length)
    throw new Error(`the fixture's gate ${gate} does not split the candidates (${first.join(', ')})`);
  return { task, genomes, whole: genomes.map((g) => evaluate(g, task, engine)), passing };
}
