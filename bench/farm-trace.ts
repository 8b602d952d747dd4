/**
 * Per-generation timing of a farm run on the farm's own clock: BullMQ's event stream ids are
 * the Redis server's milliseconds, which on one machine is the clock Date.now() reads, so a
 * job's added / active / completed moments are known without the listener's own delay.
 *
 * Per generation: submit = genomes ready (the driver calls evaluate) -> first job added;
 * pickup = genomes ready -> first job active on a worker; compute = first job active -> last
 * job completed; collect = last job completed -> evaluate resolved in the coordinator;
 * breed = evaluate resolved -> next generation's genomes ready (the search's own time, spent
 * on a local pool as well). Dispatch latency = pickup + collect: what the farm adds to each
 * generation whatever its compute. Bench code only, never on a simulation path.
 */
import { QueueEvents } from 'bullmq';
import type { EvaluateFn } from '../src/core/search/driver.ts';
import { QUEUE } from '../src/farm/protocol.ts';
import { median } from './stats.ts';

export interface GenerationTiming {
  jobs: number;
  submit: number;
  pickup: number;
  compute: number;
  collect: number;
  /** NaN for the last generation. */
  breed: number;
}

type Kind = 'added' | 'active' | 'completed';

export class FarmTrace {
  private readonly stamps = new Map<string, Partial<Record<Kind, number>>>();
  private gens: { ready: number; resolved: number }[] = [];

  private constructor(private readonly events: QueueEvents) {
    const stamp = (kind: Kind) => (args: { jobId: string }, id: string) => {
      const s = this.stamps.get(args.jobId) ?? {};
      s[kind] ??= Number(id.split('-')[0]);
      this.stamps.set(args.jobId, s);
    };
    for (const k of ['added', 'active', 'completed'] as const) events.on(k, stamp(k));
  }

  static async start(port: number, host = '127.0.0.1'): Promise<FarmTrace> {
    const events = new QueueEvents(QUEUE, { connection: { host, port } });
    await events.waitUntilReady();
    return new FarmTrace(events);
  }

  /** The driver's evaluate, timed; forget() before the run to be measured. */
  wrap(inner: EvaluateFn): EvaluateFn {
    return async (task, genomes, onResult, at) => {
      const g = { ready: Date.now(), resolved: 0 };
      this.gens.push(g);
      const r = await inner(task, genomes, onResult, at);
      g.resolved = Date.now();
      return r;
    };
  }

  forget(): void {
    this.stamps.clear();
    this.gens = [];
  }

  /** One row per generation evaluated since forget() (job ids end in -<island>-<generation>-<start>-<count>). */
  timings(): GenerationTiming[] {
    const byGen = new Map<number, Record<Kind, number[]>>();
    for (const [id, s] of this.stamps) {
      const g = Number(id.split('-').at(-3));
      const e = byGen.get(g) ?? { added: [], active: [], completed: [] };
      for (const k of ['added', 'active', 'completed'] as const) if (s[k] !== undefined) e[k].push(s[k]!);
      byGen.set(g, e);
    }
    return this.gens.map((g, i) => {
      const e = byGen.get(i) ?? { added: [], active: [], completed: [] };
      const first = Math.min(...e.active),
        last = Math.max(...e.completed);
      const next = this.gens[i + 1]?.ready;
      return {
        jobs: e.active.length,
        submit: Math.min(...e.added) - g.ready,
        pickup: first - g.ready,
        compute: last - first,
        collect: g.resolved - last,
        breed: next === undefined ? NaN : next - g.resolved,
      };
    });
  }

  close(): Promise<void> {
    return this.events.close();
  }
}

/** "median 12 ms, max 30 ms (pickup median 9, collect median 3); breed median 2 ms" */
export function latencySummary(rows: readonly GenerationTiming[]): { median: number; max: number; text: string } {
  const lat = rows.map((r) => r.pickup + r.collect);
  const m = median(lat),
    max = Math.max(...lat);
  const breed = rows.map((r) => r.breed).filter((x) => !Number.isNaN(x));
  return {
    median: m,
    max,
    text: `median ${m} ms, max ${max} ms over ${rows.length} generations (pickup median ${median(rows.map((r) => r.pickup))}, collect median ${median(rows.map((r) => r.collect))}); breed median ${breed.length ? median(breed) : '-'} ms`,
  };
}

export function timingTable(rows: readonly GenerationTiming[]): string[] {
  const cell = (x: number) => (Number.isNaN(x) ? '-' : String(x)).padStart(7);
  return [
    '  gen  jobs   submit   pickup  compute  collect    breed   (ms)',
    ...rows.map(
      (r, i) =>
        `  ${String(i).padStart(3)}  ${String(r.jobs).padStart(4)}  ${[r.submit, r.pickup, r.compute, r.collect, r.breed].map(cell).join('  ')}`,
    ),
  ];
}
