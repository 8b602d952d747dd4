/**
 * The coordinator's checks of its workers' results, re-simulated here on the run's engine build
 * and compared bit for bit: a random share of every chunk (verify.ts; the young-run rule on
 * top), and every result that would be kept (FarmOptions.kept) before its generation is
 * returned. A difference refuses the worker (the coordinator's `refuse`).
 */
import { safeText } from '../core/text.ts';
import { resultDifferences } from './protocol.ts';
import { sampledForCheck, YOUNG_GENERATIONS, type Refusal, type VerifyOptions } from './verify.ts';
import type { Chunk } from './job-layout.ts';
import type { FarmGeneration } from './farm-generation.ts';
import type { Trust, Unit } from './trust.ts';

export interface CheckContext {
  run: string;
  verify: VerifyOptions | undefined;
  kept: ((generation: number, fitness: readonly number[]) => number[]) | undefined;
  trust: Trust;
  refuse(r: Refusal): void;
  /** A check could not run here: the call fails with this. */
  failed(gen: FarmGeneration, message: string): void;
}

/** The random share of a chunk's results, re-simulated (not awaited: the generation's hold waits for it). */
export function sampleChunk(c: CheckContext, gen: FarmGeneration, chunk: Chunk, worker: string, units: Unit[]): void {
  const v = c.verify;
  if (!v || v.share <= 0) return;
  const { start } = chunk.data;
  const picked: number[] = [];
  units.forEach((_, k) => {
    if (sampledForCheck(v, c.run, gen.island, gen.generation, start + k, chunk.data.scenario)) picked.push(k);
  });
  // While the run is young, every worker has at least one result of every generation checked: a liar is caught in its first generation.
  if (picked.length === 0 && gen.generation < (v.young ?? YOUNG_GENERATIONS) && !gen.checked.has(worker))
    picked.push(0);
  if (picked.length === 0) return;
  gen.checked.add(worker);
  void verifyUnits(
    c,
    gen,
    picked.map((k) => ({ i: start + k, unit: units[k] })),
  );
}

/**
 * The kept results, re-simulated before the generation is returned: it is held until every one
 * of them is checked; a refusal meanwhile reopens what the worker gave, and the check runs again
 * on the new results once they are in.
 */
export function checkKept(c: CheckContext, gen: FarmGeneration): void {
  if (!gen.waitsForKept || gen.keptRunning || !gen.complete_ || gen.collector.done) return;
  const todo = gen.unchecked(c.kept ? c.kept(gen.generation, gen.fitness()) : []);
  if (todo.length === 0) {
    gen.releaseKept();
    return;
  }
  gen.keptRunning = true;
  void verifyUnits(c, gen, todo).then(() => {
    gen.keptRunning = false;
    checkKept(c, gen);
  });
}

/** Re-simulates units here and compares them bit for bit; a difference refuses the unit's worker. */
export async function verifyUnits(
  c: CheckContext,
  gen: FarmGeneration,
  todo: { i: number; unit: Unit }[],
): Promise<void> {
  const release = gen.collector.hold();
  try {
    for (const slot of new Set(todo.map((t) => t.unit.slot))) {
      const group = todo.filter((t) => t.unit.slot === slot);
      const local = await c.verify!.simulate(
        gen.layout.plan.tasks[slot],
        group.map(({ i }) => gen.genome(i)),
      );
      c.trust.checks += group.length;
      group.forEach(({ i, unit }, k) => {
        c.trust.checkedSteps += local[k].steps;
        const diff = resultDifferences(unit.result, local[k]);
        if (!diff.length) {
          unit.checked = true;
          return;
        }
        c.refuse({
          worker: unit.worker,
          kind: 'differs',
          generation: gen.generation,
          island: gen.island,
          index: i,
          reason: `its result differs from the re-simulation here (${diff.join(', ')})`,
        });
      });
    }
  } catch (e) {
    c.failed(gen, `cannot re-simulate a result here to check it: ${safeText(e instanceof Error ? e.message : e, 600)}`);
  } finally {
    release();
  }
}
