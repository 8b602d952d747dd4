/**
 * Genome encodings: how a flat Float32Array becomes a controller (core/control/controller.ts) that
 * writes actions on the 17 parts. Every gene value is normalised to [-1, 1]; decoding scales it
 * by the part's strength (see `partStrengths`), so operators never need to know the physical units.
 *
 * The registry: every entry by name, each in its family's file under encodings/ (keyframe.ts: the
 * open-loop torque, force-torque and motor encodings; gait.ts; balance.ts; capture.ts: capture and
 * capture-walk, capture-recover; gait-style.ts: capture-natural, capture-human), what an entry is
 * and the gene layout in encodings/encoding.ts.
 */
import { z } from 'zod';
import type { Rng } from '../util/rng.ts';
import type { EncodingBaseConfig } from './schema.ts';
import { balance } from './encodings/balance.ts';
import { capture, captureRecover, captureShift, captureWalk } from './encodings/capture.ts';
import { geneSize, openLoopGeneAt, openLoopGeneCount, type Encoding, type EncodingTask } from './encodings/encoding.ts';
import { gait } from './encodings/gait.ts';
import { captureHuman, captureNatural } from './encodings/gait-style.ts';
import { forceTorque, motor, torque } from './encodings/keyframe.ts';

export { createActionFrame, type ActionFrame } from './controller.ts';
export { episodeSteps, geneSize, type Encoding } from './encodings/encoding.ts';
export { keyframeController } from './encodings/keyframe.ts';
export { partStrengths, type PartStrengths } from './encodings/strengths.ts';

/** Every encoding by its config name (`task.encoding.name`): the task schema, CLI and page list these. */
export const ENCODINGS = {
  torque,
  'force-torque': forceTorque,
  motor,
  gait,
  balance,
  capture,
  'capture-walk': captureWalk,
  'capture-natural': captureNatural,
  'capture-human': captureHuman,
  'capture-recover': captureRecover,
  'capture-shift': captureShift,
} satisfies Record<string, { readonly name: string; readonly schema: z.ZodObject }>;
export type EncodingName = keyof typeof ENCODINGS;
export const ENCODING_NAMES = Object.keys(ENCODINGS) as [EncodingName, ...EncodingName[]];

export function getEncoding(name: string): Encoding {
  const e = Object.hasOwn(ENCODINGS, name) ? (ENCODINGS as unknown as Record<string, Encoding>)[name] : undefined;
  if (!e) throw new Error(`unknown encoding "${name}" (known: ${ENCODING_NAMES.join(', ')})`);
  return e;
}

/** The encodings play mode can drive (their controllers steer). */
export const STEERABLE_ENCODINGS: readonly EncodingName[] = ENCODING_NAMES.filter(
  (n) => getEncoding(n).steerable === true,
);

export function geneCount(task: EncodingTask): number {
  const enc = getEncoding(task.encoding.name);
  if (enc.genes) return enc.genes(task);
  return openLoopGeneCount(task);
}

/** The gene that drives physics step `step`. */
export function geneAt(task: EncodingTask, step: number): number {
  // An encoding that sets its own gene count repeats them (a gait's second half-cycle replays them mirrored).
  if (getEncoding(task.encoding.name).genes) return Math.floor(step / task.encoding.holdSteps) % geneCount(task);
  return openLoopGeneAt(task, step);
}

export function genomeLength(task: EncodingTask): number {
  return geneCount(task) * geneSize(getEncoding(task.encoding.name));
}

/** A fresh random genome for a task (every gene drawn by randomGene). */
export function randomGenome(task: EncodingTask, rng: Rng): Float32Array {
  const enc = getEncoding(task.encoding.name);
  const n = geneCount(task);
  const g = new Float32Array(n * geneSize(enc));
  for (let i = 0; i < n; i++) enc.randomGene(rng, g, i);
  return g;
}

type AnySettings = (typeof ENCODINGS)[EncodingName]['schema'];
/**
 * A task's encoding settings: one of the entries' schemas, by `name`. Another encoding's settings
 * do not parse (resolveTask leaves a preset's behind when the encoding changes; older run files
 * go through runfile/migrate.ts).
 */
export const EncodingSchema = z.discriminatedUnion(
  'name',
  Object.values(ENCODINGS).map((e) => e.schema) as [AnySettings, ...AnySettings[]],
);
type OneEncodingConfig = z.infer<typeof EncodingSchema>;
type OwnSettings<T> = T extends unknown ? Omit<T, keyof EncodingBaseConfig> : never;
type Intersection<U> = (U extends unknown ? (x: U) => void : never) extends (x: infer I) => void ? I : never;
/**
 * A task's encoding as the code reads it: the name, the shared settings and every entry's own as
 * optional. Reading another encoding's setting gives undefined (the schemas are strict: it is
 * never there), so readers need not know which entry owns a setting.
 */
export type EncodingConfig = EncodingBaseConfig & { name: EncodingName } & Partial<
    Intersection<OwnSettings<OneEncodingConfig>>
  >;
