/**
 * The replay check, one for the page's replay view and the CLI's --replay:
 * (run, generation, candidate) -> genome -> re-simulation -> verdict.
 *
 * A generation's genomes are rebuilt from the run's event log (`rebuildGeneration`: GA operators
 * only, no physics), then only the chosen candidate is simulated. The verdict compares the
 * re-simulated fitness and trajectory hash with the recorded ones using ===: "reproduced
 * bit-for-bit" means exactly equal, nothing less.
 */
import { resultFromRecord } from '../search/record.ts';
import type { CandidateResult } from '../search/types.ts';
import { decodeGenome, rebuildGeneration, type RunFile } from './index.ts';
import type { TaskConfig } from '../task.ts';
import type { TermValues } from '../fitness/terms.ts';
import { AbortError, type AbortSignalLike } from '../search/driver.ts';
import { errorText } from '../util/error-text.ts';

/** A re-simulation's result: at least what the verdict compares (the page's also has the poses). */
export type Replayed = Pick<CandidateResult, 'fitness' | 'stateHash'>;

/**
 * What re-simulates one genome (the page: a worker of a pool, with poses; the CLI: evaluate() in
 * process). `engine`: the run file's engine id; the simulator loads that build (it refuses one it
 * lacks). `signal`: when it fires, the simulator stops the episode (a pool terminates the worker
 * running it, or drops it from its queue) and rejects with an AbortError.
 */
export interface ReplaySimulator<R extends Replayed = Replayed> {
  evaluateRecorded(
    task: TaskConfig,
    genome: Float32Array,
    engine: string,
    opts?: { signal?: AbortSignalLike },
  ): Promise<R>;
}

/** How replayCandidate works: a genome cache to rebuild generations once (both key and cache), a signal to cancel. */
export interface ReplayOptions {
  /** The run's key in the cache (a run store id). */
  key?: string;
  cache?: GenomeCache;
  /** Cancels the replay: a new selection aborts the old one's episode instead of waiting for it. */
  signal?: AbortSignalLike;
}

/** The generation or candidate asked for does not exist (`field` says which), or its genome cannot be had. */
export class ReplayError extends Error {
  override name = 'ReplayError';
  constructor(
    message: string,
    readonly field: 'generation' | 'candidate' | null = null,
    options?: { cause?: unknown },
  ) {
    super(message, options);
  }
}

export interface RecordedCandidate {
  generation: number;
  candidate: number;
  fitness: number;
  stateHash: string;
  terms: TermValues;
  elite: boolean;
}

export interface ReplayVerdict {
  reproduced: boolean;
  fitnessEqual: boolean;
  hashEqual: boolean;
  /** What differs: "fitness differs", "trajectory hash differs" (empty when reproduced). */
  differences: string[];
  /** "reproduced bit-for-bit" or "diverged (...)" */
  label: string;
}

export interface ReplayOutcome<R extends Replayed = Replayed> {
  recorded: RecordedCandidate;
  genome: Float32Array;
  /** Where the genome came from: rebuilt from the log, or the run's verbatim best genomes. */
  genomeSource: 'rebuilt' | 'verbatim';
  /** When the run keeps this candidate verbatim: whether the rebuilt genome equals it bit for bit (null: not kept). */
  verbatimMatch: boolean | null;
  result: R;
  verdict: ReplayVerdict;
}

export function candidateCount(run: RunFile, generation: number): number {
  return checkGeneration(run, generation).fitness.length;
}

function checkGeneration(run: RunFile, generation: number) {
  const n = run.generations.length;
  if (!Number.isInteger(generation) || generation < 0 || generation >= n) {
    throw new ReplayError(
      n === 0
        ? 'This run has no completed generation to replay yet.'
        : `generation ${generation} does not exist: this run has generations 0 to ${n - 1}`,
      'generation',
    );
  }
  return run.generations[generation];
}

/** What the run file says about one candidate. */
export function recordedCandidate(run: RunFile, generation: number, candidate: number): RecordedCandidate {
  const g = checkGeneration(run, generation);
  const n = g.fitness.length;
  if (!Number.isInteger(candidate) || candidate < 0 || candidate >= n) {
    throw new ReplayError(
      `candidate ${candidate} does not exist: generation ${generation} has candidates 0 to ${n - 1}`,
      'candidate',
    );
  }
  const r = resultFromRecord(g, candidate);
  return {
    generation,
    candidate,
    fitness: r.fitness,
    stateHash: r.stateHash,
    terms: r.terms,
    elite: g.elite[candidate],
  };
}

/**
 * Exact comparison: the same float64 and the same trajectory hash, or it diverged. A stored -0
 * reads back as 0 (JSON), so fitness is compared as x + 0.
 */
export function compareResult(recorded: Replayed, replayed: Replayed): ReplayVerdict {
  const fitnessEqual = Object.is(replayed.fitness + 0, recorded.fitness + 0);
  const hashEqual = replayed.stateHash === recorded.stateHash;
  const reproduced = fitnessEqual && hashEqual;
  const differences = [!fitnessEqual && 'fitness differs', !hashEqual && 'trajectory hash differs'].filter(
    (x): x is string => !!x,
  );
  return {
    reproduced,
    fitnessEqual,
    hashEqual,
    differences,
    label: reproduced ? 'reproduced bit-for-bit' : `diverged (${differences.join(', ')})`,
  };
}

/** All 17 significant digits: two numbers that print the same here are the same float64. */
export function formatExact(x: number): string {
  return Number.isFinite(x) ? x.toPrecision(17) : String(x);
}

function sameBits(a: Float32Array, b: Float32Array): boolean {
  if (a.length !== b.length) return false;
  const ua = new Uint32Array(a.buffer, a.byteOffset, a.length),
    ub = new Uint32Array(b.buffer, b.byteOffset, b.length);
  for (let i = 0; i < ua.length; i++) if (ua[i] !== ub[i]) return false;
  return true;
}

/**
 * Genomes of whole generations, rebuilt on demand and kept for the most recent few, so stepping
 * through the candidates of one generation rebuilds it once.
 */
export class GenomeCache {
  private readonly entries = new Map<string, Float32Array[]>();
  constructor(private readonly capacity = 2) {}

  generation(run: RunFile, runKey: string, generation: number): Float32Array[] {
    checkGeneration(run, generation);
    const key = `${runKey}#${generation}`;
    let genomes = this.entries.get(key);
    if (!genomes) {
      genomes = rebuildGeneration(run, generation).map((c) => c.genome);
      this.entries.set(key, genomes);
      while (this.entries.size > this.capacity) this.entries.delete(this.entries.keys().next().value as string);
    } else {
      // Refresh recency.
      this.entries.delete(key);
      this.entries.set(key, genomes);
    }
    return genomes;
  }
}

/**
 * The genome of one candidate: rebuilt from the log; if the rebuild fails (e.g. the GA's
 * operators changed since the run was recorded) a verbatim best genome is used when the run
 * kept one for this candidate.
 */
export function candidateGenome(
  run: RunFile,
  generation: number,
  candidate: number,
  cache?: { key: string; cache: GenomeCache },
): Pick<ReplayOutcome, 'genome' | 'genomeSource' | 'verbatimMatch'> {
  recordedCandidate(run, generation, candidate);
  const kept = run.best.find((b) => b.generation === generation && b.candidate === candidate);
  const verbatim = kept ? decodeGenome(kept.genome) : null;
  let genomes: Float32Array[];
  try {
    genomes = cache
      ? cache.cache.generation(run, cache.key, generation)
      : rebuildGeneration(run, generation).map((c) => c.genome);
  } catch (e) {
    if (verbatim) return { genome: verbatim, genomeSource: 'verbatim', verbatimMatch: null };
    throw new ReplayError(`generation ${generation} could not be rebuilt from the run's log: ${errorText(e)}`, null, {
      cause: e,
    });
  }
  const genome = genomes[candidate];
  return { genome, genomeSource: 'rebuilt', verbatimMatch: verbatim ? sameBits(genome, verbatim) : null };
}

/**
 * Rebuilds the candidate's genome, simulates it once (with poses) and compares with the record.
 * Rejects with an AbortError when `opts.signal` fires first (the simulator stops the episode).
 */
export async function replayCandidate<R extends Replayed>(
  run: RunFile,
  generation: number,
  candidate: number,
  sim: ReplaySimulator<R>,
  opts: ReplayOptions = {},
): Promise<ReplayOutcome<R>> {
  const { signal } = opts;
  if (signal?.aborted) throw new AbortError('replay cancelled');
  const recorded = recordedCandidate(run, generation, candidate);
  const cache = opts.cache && opts.key !== undefined ? { key: opts.key, cache: opts.cache } : undefined;
  const g = candidateGenome(run, generation, candidate, cache);
  // A copy: the simulator may transfer (detach) the buffer it is given, and the cache keeps ours.
  const result = await sim.evaluateRecorded(run.config.task, g.genome.slice(), run.engine, { signal });
  return { recorded, ...g, result, verdict: compareResult(recorded, result) };
}
