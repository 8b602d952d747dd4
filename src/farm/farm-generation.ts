/**
 * One generation on the farm, as the coordinator keeps it: its jobs (job-layout.ts), the
 * episodes taken per candidate (a whole candidate's, or one per scenario), the candidates'
 * results once every episode they need is in (combineScenarios, as evaluate() combines them),
 * and the hold that keeps the call from returning before its kept results are checked. No
 * Redis here: the coordinator feeds it what the queue delivers.
 */
import { genomeLength } from '../core/control/encodings.ts';
import type { CandidateResult } from '../core/search/types.ts';
import { combineScenarios } from '../sim/result.ts';
import type { EvalResult } from '../sim/evaluate.ts';
import { Collector, type EvaluateOptions } from '../workers/evaluator.ts';
import { genomesKey, packGenomes } from './protocol.ts';
import { episodePlan, firstChunks, laterChunks, type Chunk, type GenerationLayout } from './job-layout.ts';
import { hashFloats } from '../core/util/hash.ts';
import type { TaskConfig } from '../core/task.ts';
import type { TrustedResult, Unit } from './trust.ts';

export class FarmGeneration {
  readonly key: string;
  readonly chunks: Chunk[] = [];
  /** units[i][slot]: candidate i's episode of that slot, once taken. */
  private readonly units: (Unit | undefined)[][];
  /** Candidate results, once every episode of theirs is in. */
  private readonly final: (CandidateResult | undefined)[];
  private have = 0;
  /** The call's results; it waits for checks under way (holds), the kept check included. */
  readonly collector: Collector<CandidateResult>;
  private keptHold: (() => void) | null = null;
  keptRunning = false;
  /** Units being re-simulated here now (a sample's check under way): the kept check waits for it instead of doing it again. */
  readonly checking = new Set<Unit>();
  /** Submitted as a session's first generation of its island: jobs added later are reconciled too (they may exist already). */
  resumable = false;

  constructor(
    readonly layout: GenerationLayout,
    /** Genome hashes: trusted results of earlier generations are found by them. */
    readonly hashes: readonly string[],
    opts: Pick<EvaluateOptions<CandidateResult>, 'onResult' | 'signal'>,
    holdForKept: boolean,
  ) {
    const n = hashes.length;
    this.key = genomesKey(layout.run, layout.island, layout.generation);
    this.units = hashes.map(() => new Array<Unit | undefined>(layout.plan.tasks.length).fill(undefined));
    this.final = new Array<CandidateResult | undefined>(n).fill(undefined);
    this.collector = new Collector<CandidateResult>(n, opts);
    if (holdForKept) this.keptHold = this.collector.hold();
  }

  /** A generation's genomes laid out for the farm (packed once; each job names its slice). */
  static of(
    task: TaskConfig,
    genomes: readonly Float32Array[],
    at: Pick<GenerationLayout, 'run' | 'island' | 'generation' | 'app' | 'engine'>,
    opts: Pick<EvaluateOptions<CandidateResult>, 'onResult' | 'signal'>,
    holdForKept: boolean,
  ): FarmGeneration {
    const layout: GenerationLayout = {
      ...at,
      task,
      plan: episodePlan(task),
      bytes: Buffer.from(packGenomes(genomes, genomeLength(task)).buffer),
    };
    return new FarmGeneration(
      layout,
      genomes.map((g) => hashFloats(g)),
      opts,
      holdForKept,
    );
  }

  get generation(): number {
    return this.layout.generation;
  }

  get island(): number {
    return this.layout.island;
  }

  /** The first jobs: every genome without a trusted result (`known`), by the chunking rule. */
  layOut(known: (hash: string) => boolean, slots: number, minChunk: number): void {
    const needed = this.hashes.flatMap((h, i) => (known(h) ? [] : [i]));
    this.chunks.push(...firstChunks(this.layout, needed, slots, minChunk));
  }

  /** Results of earlier generations for the same genomes (a redo): taken as they are. */
  takeTrusted(lookup: (hash: string) => TrustedResult | undefined): void {
    this.hashes.forEach((h, i) => {
      const t = lookup(h);
      if (!t) return;
      for (const u of t.units) this.units[i][u.slot] = u;
      this.complete(i);
    });
  }

  /**
   * A chunk's results from `worker`: stored as units; returns them, and the later-scenario jobs
   * that candidates passing the gate now need (not made before).
   */
  take(chunk: Chunk, worker: string, results: readonly EvalResult[]): { units: Unit[]; later: Chunk[] } {
    chunk.state = { kind: 'done', worker };
    const units = results.map((result): Unit => ({ slot: chunk.slot, worker, result, checked: false }));
    const later: Chunk[] = [];
    units.forEach((u, k) => {
      const i = chunk.data.start + k;
      this.units[i][chunk.slot] = u;
      if (this.layout.plan.scenarios && chunk.slot === 0)
        for (const c of laterChunks(this.layout, i, u.result.fitness))
          if (!this.chunks.some((x) => x.id === c.id)) later.push(c);
    });
    return { units, later };
  }

  /** After take() (and the later jobs are known): the candidates that are complete now are handed on. */
  completeChunk(chunk: Chunk): void {
    for (let k = 0; k < chunk.data.count; k++) this.complete(chunk.data.start + k);
  }

  /** Candidate i's result, once every episode it needs is in. */
  private complete(i: number): void {
    if (this.final[i]) return;
    const eps = this.units[i];
    const first = eps[0];
    if (!first || this.layout.plan.later(first.result.fitness).some((s) => !eps[s])) return;
    const r = this.layout.plan.scenarios
      ? combineScenarios(
          this.layout.task,
          eps.map((u) => u?.result),
        )
      : first.result;
    this.final[i] = r;
    this.have++;
    this.collector.take(i, [r]);
  }

  /** A chunk's results are taken back (its worker was refused): the candidates it served are needed again. */
  reopen(c: Chunk): void {
    for (let i = c.data.start; i < c.data.start + c.data.count; i++) {
      this.units[i][c.slot] = undefined;
      if (!this.final[i]) continue;
      this.final[i] = undefined;
      this.have--;
      this.collector.reopen(i, 1);
    }
  }

  /** Every candidate has its result (the kept check can run). */
  get complete_(): boolean {
    return this.have === this.final.length;
  }

  /** The fitness of every candidate (only once complete_). */
  fitness(): number[] {
    return this.final.map((r) => r!.fitness);
  }

  /** The episodes this generation's chunks took from each worker (results reused from memory in a redo are not among them). */
  unitsByWorker(): Map<string, { i: number; unit: Unit }[]> {
    const out = new Map<string, { i: number; unit: Unit }[]>();
    for (const c of this.chunks) {
      if (c.state.kind !== 'done') continue;
      const { worker } = c.state;
      for (let i = c.data.start; i < c.data.start + c.data.count; i++) {
        const unit = this.units[i][c.slot];
        if (!unit || unit.worker !== worker) continue;
        let list = out.get(worker);
        if (!list) out.set(worker, (list = []));
        list.push({ i, unit });
      }
    }
    return out;
  }

  /** The episodes of candidates `kept` not checked yet. */
  unchecked(kept: readonly number[]): { i: number; unit: Unit }[] {
    return kept.flatMap((i) => this.units[i].flatMap((u) => (u && !u.checked ? [{ i, unit: u }] : [])));
  }

  /** The kept check found nothing left to check: the call may return. */
  releaseKept(): void {
    const release = this.keptHold;
    this.keptHold = null;
    release?.();
  }

  get waitsForKept(): boolean {
    return this.keptHold !== null;
  }

  /** Candidate i's genome (a copy). */
  genome(i: number): Float32Array {
    const floats = genomeLength(this.layout.task);
    const b = this.layout.bytes;
    return new Float32Array(b.buffer, b.byteOffset + i * floats * 4, floats).slice();
  }

  /** Each candidate's result and the episodes it was made of, by genome hash (a redo reuses them). */
  trusted(): Map<string, TrustedResult> {
    const out = new Map<string, TrustedResult>();
    this.final.forEach((r, i) => out.set(this.hashes[i], { result: r!, units: this.units[i].filter((u) => !!u) }));
    return out;
  }

  /** Workers whose results this generation holds. */
  workers(): Set<string> {
    const out = new Set<string>();
    for (const c of this.chunks) if (c.state.kind === 'done') out.add(c.state.worker);
    return out;
  }
}
