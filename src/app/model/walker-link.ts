/**
 * A walker in a link: one candidate's genome, the whole resolved task (not differences from a
 * preset, which can change), the engine build it was simulated on and what that simulation gave
 * (fitness, trajectory hash, terms), compressed into a query parameter (`?walker=`). Opened, it
 * becomes a one-generation run file (walkerRunFile) that replays like any other: the genome is
 * generation 0's candidate 0 (ga.init with no spread), so the page re-simulates it from the link
 * alone and says "reproduced bit-for-bit" when the fitness and the hash are the recorded ones.
 *
 * Versioned (`version`) and validated like a run file: the payload's schema first, then the
 * run file it makes goes through the run file reader. Pure: compression is passed in
 * (share/deflate.ts: CompressionStream "deflate-raw"), so Node's tests run the same code.
 */
import { z } from 'zod';
import { bytesToBase64, base64ToBytes } from '../../core/runfile/codec.ts';
import {
  decodeGenome,
  newRunFile,
  parseRunFile,
  serializeRunFile,
  type GenerationRecord,
  type RunFile,
} from '../../core/runfile/index.ts';
import { gaDefaultsFor, parseRunConfig } from '../../core/search/config.ts';
import { hashGenomes } from '../../core/search/ga/breed.ts';
import { makeRecord, resultFromRecord } from '../../core/search/record.ts';
import type { CandidateResult } from '../../core/search/types.ts';
import { parseTask } from '../../core/task.ts';
import { APP_NAME, APP_VERSION } from '../../core/version.ts';
import { formatIssues } from '../../core/validate.ts';

export const WALKER_LINK_FORMAT = 'ragdoll-ga-walker';
/** Version 1: the fields of WalkerLink below. A new field needs a new version (older links still read). */
export const WALKER_LINK_VERSION = 1;
/**
 * The longest `?walker=` value made or read (characters). Browsers take far longer addresses,
 * but chat and mail programs, link shorteners and some servers cut or refuse ones over about
 * 8,000 characters; a walker of the shipped presets needs 1-3 thousand.
 */
export const MAX_WALKER_LINK = 8000;

export class WalkerLinkError extends Error {
  override name = 'WalkerLinkError';
}

/** What a walker link carries. */
export interface WalkerLink {
  format: typeof WALKER_LINK_FORMAT;
  version: typeof WALKER_LINK_VERSION;
  /** For the replay's title. */
  name: string;
  app: { name: string; version: string };
  /** The engine id the candidate was simulated with (a run file's `engine`). */
  engine: string;
  /** The resolved task (every setting), as a run file's config.task stores it. */
  task: unknown;
  /** base64 of the genome's float32 values, little-endian (as a run file's best[].genome). */
  genome: string;
  /** What its simulation gave: the expectation the replay checks (as resultFromRecord reads it from a run). */
  result: CandidateResult;
  /** Where it came from (shown, not used): the run's creation time, seed, generation and candidate. */
  from?: { createdAt: string; seed: number; generation: number; candidate: number };
}

const finite = () => z.number().refine(Number.isFinite, 'expected a finite number');
const LinkSchema = z
  .object({
    format: z.literal(WALKER_LINK_FORMAT),
    version: z.number().int(),
    name: z.string().max(200),
    app: z.object({ name: z.string().max(100), version: z.string().max(100) }).strict(),
    engine: z.string().min(1).max(200),
    task: z.unknown(),
    genome: z
      .string()
      .min(4)
      .regex(/^[A-Za-z0-9+/]+={0,2}$/, "expected base64 (a run file's best[].genome)"),
    result: z
      .object({
        fitness: finite().min(0),
        stateHash: z.string().regex(/^[0-9a-f]{1,128}$/, 'expected a hexadecimal trajectory hash'),
        terms: z.record(z.string(), finite()),
        steps: z.number().int().min(0),
        flags: z.object({ nonFinite: z.boolean(), outOfArena: z.boolean() }).strict(),
        gait: z.unknown().optional(),
        quality: z.unknown().optional(),
        scenarios: z.array(z.unknown()).optional(),
      })
      .strict(),
    from: z
      .object({
        createdAt: z.string().max(40),
        seed: z.number().int().min(0),
        generation: z.number().int().min(0),
        candidate: z.number().int().min(0),
      })
      .strict()
      .optional(),
  })
  .strict();

/** deflate-raw both ways (share/deflate.ts in the page). */
export interface Deflate {
  deflate(bytes: Uint8Array): Promise<Uint8Array>;
  inflate(bytes: Uint8Array): Promise<Uint8Array>;
}

/** The link's content for candidate (g, c) of a run. */
export function walkerLinkOf(run: RunFile, generation: number, candidate: number, name: string): WalkerLink {
  const record = run.generations[generation];
  if (!record) throw new WalkerLinkError(`generation ${generation} is not in this run`);
  if (candidate < 0 || candidate >= record.fitness.length)
    throw new WalkerLinkError(`generation ${generation} has no candidate ${candidate}`);
  const kept = run.best.find((b) => b.generation === generation && b.candidate === candidate);
  if (!kept)
    throw new WalkerLinkError(
      `only the run's best genomes are kept verbatim (generation ${run.best.map((b) => `${b.generation} candidate ${b.candidate}`).join(', ') || 'none'}); for this candidate, share the run's link`,
    );
  return linkFor(run, generation, candidate, name, kept.genome);
}

/** The same with the genome at hand (the replay rebuilt it from the run's log). */
export function walkerLinkWithGenome(
  run: RunFile,
  generation: number,
  candidate: number,
  name: string,
  genome: string,
): WalkerLink {
  if (!run.generations[generation]) throw new WalkerLinkError(`generation ${generation} is not in this run`);
  return linkFor(run, generation, candidate, name, genome);
}

function linkFor(run: RunFile, generation: number, candidate: number, name: string, genome: string): WalkerLink {
  return {
    format: WALKER_LINK_FORMAT,
    version: WALKER_LINK_VERSION,
    name,
    app: { name: run.app.name, version: run.app.version },
    engine: run.engine,
    task: run.config.task,
    genome,
    result: resultFromRecord(run.generations[generation], candidate),
    from: { createdAt: run.createdAt, seed: run.seed, generation, candidate },
  };
}

/** JSON with every non-ASCII character escaped: its bytes are its char codes (no text encoder needed). */
function asciiJson(x: unknown): Uint8Array {
  const s = JSON.stringify(x).replace(
    /[\u0080-\uffff]/g,
    (ch) => `\\u${ch.charCodeAt(0).toString(16).padStart(4, '0')}`,
  );
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

function base64url(bytes: Uint8Array): string {
  return bytesToBase64(bytes).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64url(s: string): Uint8Array {
  if (!/^[A-Za-z0-9_-]*$/.test(s))
    throw new WalkerLinkError('the walker link has characters a link of this page never has (cut or changed?)');
  const b64 = s.replace(/-/g, '+').replace(/_/g, '/');
  return base64ToBytes(b64 + '='.repeat((4 - (b64.length % 4)) % 4), 'walker link');
}

/** The `?walker=` value: "<version>.<base64url of deflate-raw of the JSON>"; refused when longer than MAX_WALKER_LINK. */
export async function encodeWalkerLink(link: WalkerLink, codec: Deflate): Promise<string> {
  const text = `${WALKER_LINK_VERSION}.${base64url(await codec.deflate(asciiJson(link)))}`;
  if (text.length > MAX_WALKER_LINK)
    throw new WalkerLinkError(
      `this walker's link would be ${text.length.toLocaleString('en')} characters, more than the ${MAX_WALKER_LINK.toLocaleString('en')} a link keeps whole in chat and mail programs: export the run file and share it with ?run=<its address> instead`,
    );
  return text;
}

/** Reads a `?walker=` value back: its version, the compressed JSON, the schema. Throws WalkerLinkError saying what is wrong. */
export async function decodeWalkerLink(value: string, codec: Deflate): Promise<WalkerLink> {
  if (value.length > MAX_WALKER_LINK)
    throw new WalkerLinkError(
      `the walker link is ${value.length} characters; this page makes none over ${MAX_WALKER_LINK}`,
    );
  const dot = value.indexOf('.');
  const version = dot > 0 ? value.slice(0, dot) : '';
  if (!/^\d+$/.test(version))
    throw new WalkerLinkError('this is not a walker link of this page (it starts with its version, as "1.")');
  if (Number(version) > WALKER_LINK_VERSION)
    throw new WalkerLinkError(
      `the walker link is of version ${version}, newer than this page reads (${WALKER_LINK_VERSION}): open it with a newer version of the page`,
    );
  if (Number(version) !== WALKER_LINK_VERSION)
    throw new WalkerLinkError(`the walker link's version ${version} is not one this page made`);
  let json: string;
  try {
    const bytes = await codec.inflate(fromBase64url(value.slice(dot + 1)));
    json = String.fromCharCode(...bytes);
  } catch (e) {
    if (e instanceof WalkerLinkError) throw e;
    throw new WalkerLinkError('the walker link does not decompress: it was cut or changed on the way (copy it whole)');
  }
  let raw: unknown;
  try {
    raw = JSON.parse(json);
  } catch {
    throw new WalkerLinkError('the walker link decompresses to something that is not JSON: it was changed on the way');
  }
  const r = LinkSchema.safeParse(raw);
  if (!r.success) throw new WalkerLinkError(`the walker link is not valid: ${formatIssues(r.error.issues, 'walker')}`);
  if (r.data.version !== WALKER_LINK_VERSION)
    throw new WalkerLinkError(`the walker link's inner version ${r.data.version} does not match its prefix ${version}`);
  return r.data as WalkerLink;
}

/**
 * The one-generation run file a walker link replays as: its genome is generation 0's candidate 0
 * (ga.init with spread 0 makes both candidates of the smallest population that genome; seed 0),
 * its result the link's. Validated by the run file reader, so a link never opens what a run file
 * could not be; the task's and genome's problems are reported under "walker".
 */
export function walkerRunFile(link: WalkerLink): RunFile {
  const task = parseTask(link.task, 'walker.task');
  const genome = decodeGenome(link.genome, 'walker.genome');
  const defaults = gaDefaultsFor(task);
  const ga = {
    ...defaults,
    selection: { ...defaults.selection, tournamentSize: 1 },
    population: 2,
    generations: 1,
    elitism: 0,
    islands: { count: 1, migrateEvery: 5, migrants: 1 },
    stop: { targetFitness: null, stagnation: null },
    init: { genome: link.genome, spread: 0 },
  };
  const config = parseRunConfig({ task, ga }, 'walker');
  const run = newRunFile(config, 0, {
    engine: link.engine,
    createdAt: link.from?.createdAt ?? '1970-01-01T00:00:00.000Z',
  });
  run.app = { ...link.app };
  const candidates = [0, 1].map(() => ({ genome, elite: false, known: null }));
  const record: GenerationRecord = makeRecord(
    0,
    task,
    candidates,
    [link.result, link.result],
    hashGenomes([genome, genome]),
  );
  run.generations.push(record);
  run.best.push({ generation: 0, candidate: 0, fitness: record.fitness[0], genome: link.genome });
  run.status = 'complete';
  run.stopReason = 'generations';
  // Through the reader: every check a run file gets (genome length for the task, values, the log).
  return parseRunFile(serializeRunFile(run), 'walker link');
}
