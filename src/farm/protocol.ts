/**
 * What the coordinator and the farm workers say to each other through Redis, and how each side
 * checks what it receives. Both sides validate everything with zod before use: a job or a
 * result is data from the network, never trusted and never executed.
 *
 * - Job ids are deterministic, `<run>-<island>-<generation>-<start>-<count>` (and `-s<k>` for
 *   a job of scenario k of a scenario task): a resumed coordinator asks for exactly the jobs the
 *   old one did, so finished ones are reused and nothing is evaluated twice under two names.
 * - A scenario task's jobs each simulate one scenario's episode of their genomes (`scenario`),
 *   as units the coordinator combines (sim/result.ts combineScenarios): the first scenario of
 *   every candidate, then the later ones of those that pass the gate, one job per candidate.
 * - A generation's genomes live in ONE binary key (float32, little-endian, back to back); a job
 *   names only its slice. Job data stays a few hundred bytes whatever the genome size.
 * - Results are JSON, which cannot carry NaN, ±Infinity or -0: those travel as the strings
 *   "NaN", "Infinity", "-Infinity", "-0" and are turned back into the exact numbers.
 */
import { z } from 'zod';
import { hashFloats, hashString } from '../core/util/hash.ts';
import type { TaskConfig } from '../core/task.ts';
import { formatIssues } from '../core/validate.ts';
import type { EvalResult } from '../sim/evaluate.ts';
import { GaitQualitySchema, GaitReportSchema } from '../core/runfile/schema.ts';
import { safeText } from '../core/text.ts';

/** Bumped whenever job data or results change shape (3: a job may name one scenario of its task). */
export const PROTOCOL = 3;
/** The BullMQ queue every farm worker listens on. */
export const QUEUE = 'ragdoll-ga-eval';
/** Key prefix of everything else the farm stores (genomes, worker heartbeats). */
export const KEY_PREFIX = 'ragdoll-ga';

/** Key of the binary genomes of one generation of one island of one run. */
export function genomesKey(run: string, island: number, generation: number): string {
  return `${KEY_PREFIX}:genomes:${run}:${island}:${generation}`;
}

export function jobId(
  run: string,
  island: number,
  generation: number,
  start: number,
  count: number,
  scenario?: number,
): string {
  return `${run}-${island}-${generation}-${start}-${count}${scenario === undefined ? '' : `-s${scenario}`}`;
}

export const HEARTBEAT_MATCH = `${KEY_PREFIX}:worker:*`;
export function heartbeatKey(worker: string): string {
  return `${KEY_PREFIX}:worker:${worker}`;
}

/** JSON of `x` with object keys sorted: the same value gives the same text whatever built it. */
export function canonicalJson(x: unknown): string {
  return JSON.stringify(x, (_k, v) =>
    v && typeof v === 'object' && !Array.isArray(v)
      ? Object.fromEntries(
          Object.keys(v)
            .sort()
            .map((k) => [k, v[k]]),
        )
      : v,
  );
}

/** Hash of a validated task: two builds that read a task differently (defaults, schema) differ here. */
export function taskHash(task: TaskConfig): string {
  return hashString(canonicalJson(task));
}

/** Genomes back to back as little-endian float32, copied by bit pattern (NaN payloads and -0 survive). */
export function packGenomes(genomes: readonly Float32Array[], floats: number): Uint8Array {
  const bytes = new Uint8Array(genomes.length * floats * 4);
  const view = new DataView(bytes.buffer);
  genomes.forEach((g, i) => {
    if (g.length !== floats) throw new RangeError(`genome ${i} has ${g.length} floats; this task needs ${floats}`);
    const bits = new Uint32Array(g.buffer, g.byteOffset, g.length);
    for (let k = 0; k < floats; k++) view.setUint32((i * floats + k) * 4, bits[k], true);
  });
  return bytes;
}

/** The inverse of packGenomes: one Float32Array of every genome back to back. */
export function unpackGenomes(bytes: Uint8Array): Float32Array {
  if (bytes.length % 4 !== 0) throw new RangeError(`${bytes.length} bytes is not a whole number of float32 values`);
  const out = new Float32Array(bytes.length / 4);
  const bits = new Uint32Array(out.buffer);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.length);
  for (let i = 0; i < bits.length; i++) bits[i] = view.getUint32(i * 4, true);
  return out;
}

/** Hash of a chunk of genomes as packed float32 (what the worker reads is checked against it). */
export function chunkHash(packed: Float32Array): string {
  return hashFloats(packed);
}

const id = z.string().regex(/^[0-9a-zA-Z_.]{1,64}$/, 'expected 1-64 letters, digits, "_" or "."');
const count = z.number().int().min(0).max(1_000_000);
const hex16 = z.string().regex(/^[0-9a-f]{16}$/, 'expected 16 hex digits');

export const JobDataSchema = z
  .object({
    v: z.literal(PROTOCOL),
    run: id,
    island: count,
    generation: count,
    start: count,
    count: count.min(1),
    /** Floats per genome (genomeLength(task)). */
    floats: count.min(1),
    /**
     * A scenario task (protocol 3): the scenario whose episode each genome gets, as a task of its
     * own (scenarioTasks(task)[scenario]); absent: the whole task.
     */
    scenario: z.number().int().min(0).max(7).optional(),
    /** Genomes in the generation's key. */
    total: count.min(1),
    chunkHash: hex16,
    /** The task as the coordinator resolved it; the worker validates it with its own schema. */
    task: z.unknown(),
    taskHash: hex16,
    /** "name@version" of the coordinator's app, and its engine build: results must never mix. */
    app: z.string().max(200),
    engine: z.string().max(200),
  })
  .strict()
  .refine((d) => d.start + d.count <= d.total, { message: 'start + count exceeds total' });
export type JobData = z.infer<typeof JobDataSchema>;

const SPECIAL = ['NaN', 'Infinity', '-Infinity', '-0'] as const;
type Special = (typeof SPECIAL)[number];
export type WireNumber = number | Special;

/** A number as JSON can carry it exactly. */
export function toWire(x: number): WireNumber {
  if (Number.isNaN(x)) return 'NaN';
  if (x === Infinity) return 'Infinity';
  if (x === -Infinity) return '-Infinity';
  if (Object.is(x, -0)) return '-0';
  return x;
}

export function fromWire(x: WireNumber): number {
  switch (x) {
    case 'NaN':
      return NaN;
    case 'Infinity':
      return Infinity;
    case '-Infinity':
      return -Infinity;
    case '-0':
      return -0;
    default:
      return x;
  }
}

const wireNumber = z.union([z.number(), z.enum(SPECIAL)]).transform(fromWire);

const WireResultSchema = z
  .object({
    fitness: wireNumber,
    terms: z.record(z.string().max(64), wireNumber),
    steps: wireNumber,
    stateHash: z.string().max(64),
    flags: z.object({ nonFinite: z.boolean(), outOfArena: z.boolean() }).strict(),
    gait: GaitReportSchema,
    // Protocol 2: the gait quality figures and a scenario task's per-scenario outcomes, which the
    // run file records (bestQuality, scenarioFitness, bestScenarios): a farm run must hold them as a local one does.
    quality: GaitQualitySchema.optional(),
    scenarios: z
      .array(
        z
          .object({
            name: z.string().max(64),
            fitness: wireNumber,
            terms: z.record(z.string().max(64), wireNumber),
            gait: GaitReportSchema,
            quality: GaitQualitySchema,
            skipped: z.boolean(),
          })
          .strict(),
      )
      .max(8)
      .optional(),
  })
  .strict();

export const JobResultSchema = z
  .object({
    v: z.literal(PROTOCOL),
    chunkHash: hex16,
    /** Which farm worker computed it (host:pid), for messages. */
    worker: z.string().max(300),
    results: z.array(WireResultSchema),
  })
  .strict();

export interface JobResult {
  v: typeof PROTOCOL;
  chunkHash: string;
  worker: string;
  results: EvalResult[];
}

/** A result as the worker sends it (every number exact). */
export function encodeResult(r: EvalResult): z.input<typeof WireResultSchema> {
  const terms: Record<string, WireNumber> = {};
  for (const [k, v] of Object.entries(r.terms)) terms[k] = toWire(v as number);
  const wireTerms = (t: object) => Object.fromEntries(Object.entries(t).map(([k, v]) => [k, toWire(v as number)]));
  return {
    fitness: toWire(r.fitness),
    terms,
    steps: toWire(r.steps),
    stateHash: r.stateHash,
    flags: { nonFinite: !!r.flags.nonFinite, outOfArena: !!r.flags.outOfArena },
    gait: { ...r.gait },
    ...(r.quality ? { quality: { ...r.quality } } : {}),
    ...(r.scenarios
      ? {
          scenarios: r.scenarios.map((x) => ({
            name: x.name,
            fitness: toWire(x.fitness),
            terms: wireTerms(x.terms),
            gait: { ...x.gait },
            quality: { ...x.quality },
            skipped: x.skipped,
          })),
        }
      : {}),
  };
}

/** Validates job data; throws an Error whose message names every bad field. */
export function parseJobData(x: unknown): JobData {
  const r = JobDataSchema.safeParse(x);
  if (!r.success) throw new Error(formatIssues(r.error.issues, 'job'));
  return r.data;
}

/** What a job's results must look like, as the local evaluator would make them. */
export interface ResultBounds {
  count: number;
  chunkHash: string;
  /** The task's term names: every result has exactly these terms. */
  terms?: readonly string[];
  /** Physics steps of a full episode: no result simulates more. */
  maxSteps?: number;
}

/** The worker's self-reported name, escaped and bounded, when the value has one. */
function workerOf(x: unknown): string {
  const w = x && typeof x === 'object' ? (x as { worker?: unknown }).worker : undefined;
  return typeof w === 'string' ? safeText(w, 120) : 'an unknown worker';
}

/**
 * Validates a job's return value against the job it answers. Every number is bounded as the
 * local evaluator makes it: a fitness finite and >= 0, finite terms with exactly the task's
 * names, whole step counts within the episode, a 16-digit state hash. A worker cannot send a
 * value the driver would reject or that a local run could never hold.
 */
export function parseJobResult(x: unknown, job: ResultBounds, where: string): JobResult {
  const r = JobResultSchema.safeParse(x);
  if (!r.success)
    throw new Error(
      `${where}: malformed result from ${workerOf(x)}: ${formatIssues(r.error.issues, 'result').replace(/\n/g, '; ')}`,
    );
  const v = r.data;
  const from = `from ${safeText(v.worker, 120)}`;
  if (v.results.length !== job.count)
    throw new Error(`${where}: malformed result ${from}: ${v.results.length} results for ${job.count} genomes`);
  if (v.chunkHash !== job.chunkHash)
    throw new Error(
      `${where}: malformed result ${from}: it is for genomes hashing to ${v.chunkHash}, the job's hash to ${job.chunkHash}`,
    );
  v.results.forEach((res, i) => {
    const bad = (field: string, what: string) =>
      new Error(`${where}: malformed result ${from}: results[${i}].${field}: ${what}`);
    if (!Number.isFinite(res.fitness) || res.fitness < 0)
      throw bad('fitness', `${res.fitness} is not a finite number >= 0`);
    for (const [k, t] of Object.entries(res.terms))
      if (!Number.isFinite(t)) throw bad(`terms.${safeText(k, 64)}`, `${t} is not finite`);
    if (job.terms) {
      const names = Object.keys(res.terms);
      if (
        names.length !== job.terms.length ||
        job.terms.some((n) => !(n in res.terms) || !Object.prototype.hasOwnProperty.call(res.terms, n))
      ) {
        throw bad(
          'terms',
          `has ${names.map((n) => safeText(n, 64)).join(', ') || 'none'}, the task's terms are ${job.terms.join(', ')}`,
        );
      }
    }
    if (!Number.isInteger(res.steps) || res.steps < 0 || (job.maxSteps !== undefined && res.steps > job.maxSteps))
      throw bad(
        'steps',
        `${res.steps} is not a whole number of steps from 0 to ${job.maxSteps ?? 'the episode length'}`,
      );
    if (!/^[0-9a-f]{16}$/.test(res.stateHash)) throw bad('stateHash', 'expected 16 hex digits');
  });
  return v as JobResult;
}

/**
 * The fields where two results of the same genome differ (empty: identical bit for bit). The
 * farm's check of a worker against its own re-simulation: determinism makes any difference a
 * wrong result.
 */
export function resultDifferences(a: EvalResult | CandidateResultLike, b: EvalResult | CandidateResultLike): string[] {
  const out: string[] = [];
  if (!Object.is(a.fitness + 0, b.fitness + 0)) out.push(`fitness ${a.fitness} vs ${b.fitness}`);
  if (a.stateHash !== b.stateHash) out.push(`stateHash ${safeText(a.stateHash, 20)} vs ${b.stateHash}`);
  if (a.steps !== b.steps) out.push(`steps ${a.steps} vs ${b.steps}`);
  if (canonicalJson(a.terms) !== canonicalJson(b.terms)) out.push('terms');
  if (!!a.flags.nonFinite !== !!b.flags.nonFinite || !!a.flags.outOfArena !== !!b.flags.outOfArena) out.push('flags');
  if (canonicalJson(a.gait ?? null) !== canonicalJson(b.gait ?? null)) out.push('gait');
  if (canonicalJson(a.quality ?? null) !== canonicalJson(b.quality ?? null)) out.push('quality');
  if (canonicalJson((a.scenarios ?? []).map(scenarioKey)) !== canonicalJson((b.scenarios ?? []).map(scenarioKey)))
    out.push('scenarios');
  return out;
}

interface CandidateResultLike {
  fitness: number;
  terms: object;
  stateHash: string;
  steps: number;
  flags: { nonFinite: boolean; outOfArena: boolean };
  gait?: object;
  quality?: object;
  scenarios?: readonly ScenarioOutcomeLike[];
}

interface ScenarioOutcomeLike {
  name: string;
  fitness: number;
  terms: object;
  gait: object;
  quality: object;
  skipped: boolean;
}

/** What the wire carries of a scenario's outcome (the fields the run file records). */
function scenarioKey(x: ScenarioOutcomeLike) {
  return { name: x.name, fitness: x.fitness, terms: x.terms, gait: x.gait, quality: x.quality, skipped: x.skipped };
}

/** Why a worker failed a job for good: another build or version (refused), or a job it cannot read (malformed). */
export type JobFailureCode = 'refused' | 'malformed';
const JobFailureSchema = z.object({ code: z.enum(['refused', 'malformed']), message: z.string().max(4000) }).strict();

/**
 * A coded failure as a worker gives it to BullMQ, whose failedReason is a string: JSON, so the
 * coordinator reads the code instead of guessing it from the wording.
 */
export function jobFailureText(code: JobFailureCode, message: string): string {
  return JSON.stringify({ code, message });
}

/** A job's failedReason: the worker's code and message, or code null (a crash, a missing key: worth re-queueing). */
export function parseJobFailure(reason: string): { code: JobFailureCode | null; message: string } {
  try {
    const r = JobFailureSchema.safeParse(JSON.parse(reason));
    if (r.success) return r.data;
  } catch {
    /* not JSON: not a coded failure */
  }
  return { code: null, message: reason };
}
