/**
 * The coordinator's checks of its workers' results, re-simulated here on the run's engine build
 * and compared bit for bit: a random share of every chunk as it comes in (verify.ts), and before
 * its generation is returned every result that would be kept (FarmOptions.kept) and, in each
 * worker's first generations, one of its results if none is checked. Each unit is checked once,
 * whichever reason picks it first. A difference refuses the worker (the coordinator's `refuse`).
 */
import { safeText } from '../core/text.ts';
import { resultDifferences } from './protocol.ts';
import { sampledForCheck, youngPick, YOUNG_GENERATIONS, type Refusal, type VerifyOptions } from './verify.ts';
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
export function sampleChunk(c: CheckContext, gen: FarmGeneration, chunk: Chunk, units: Unit[]): void {
  const v = c.verify;
  if (!v || v.share <= 0) return;
  const { start } = chunk.data;
  const picked: number[] = [];
  units.forEach((_, k) => {
    if (sampledForCheck(v, c.run, gen.island, gen.generation, start + k, chunk.data.scenario)) picked.push(k);
  });
  if (picked.length === 0) return;
  // Once done, the kept check may find the generation complete and nothing left to check (or this check's units among its own).
  void verifyUnits(
    c,
    gen,
    picked.map((k) => ({ i: start + k, unit: units[k] })),
  ).then(() => checkKept(c, gen));
}

/**
 * The young-run rule: one result of each worker that gave this generation results, is in one of
 * its first YOUNG_GENERATIONS generations of this session (a worker that joins later included),
 * and has none of them checked (kept, sampled, or being checked): a worker that lies about
 * everything is caught in its first generation, and a worker whose results are checked anyway
 * costs nothing more.
 */
function youngChecks(c: CheckContext, gen: FarmGeneration, kept: ReadonlySet<number>): { i: number; unit: Unit }[] {
  const v = c.verify;
  if (!v || v.share <= 0) return [];
  const young = v.young ?? YOUNG_GENERATIONS;
  const out: { i: number; unit: Unit }[] = [];
  for (const [worker, units] of gen.unitsByWorker()) {
    if (c.trust.generationsOf(worker) >= young) continue;
    if (units.some(({ i, unit }) => unit.checked || gen.checking.has(unit) || kept.has(i))) continue;
    out.push(units[youngPick(v, c.run, gen.island, gen.generation, worker, units.length)]);
  }
  return out;
}

/**
 * The kept results (and the young-run rule's picks), re-simulated before the generation is
 * returned: it is held until every one of them is checked; a refusal meanwhile reopens what the
 * worker gave, and the check runs again on the new results once they are in. A unit that a
 * sample is checking already is not simulated twice: that check calls this again when it ends.
 */
export function checkKept(c: CheckContext, gen: FarmGeneration): void {
  if (!gen.waitsForKept || gen.keptRunning || !gen.complete_ || gen.collector.done) return;
  const kept = c.kept ? c.kept(gen.generation, gen.fitness()) : [];
  const wanted = [...gen.unchecked(kept), ...youngChecks(c, gen, new Set(kept))];
  const todo = wanted.filter(({ unit }) => !gen.checking.has(unit));
  if (todo.length === 0) {
    if (wanted.length === 0) gen.releaseKept();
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
  for (const { unit } of todo) gen.checking.add(unit);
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
    for (const { unit } of todo) gen.checking.delete(unit);
    release();
  }
}
