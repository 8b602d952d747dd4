/**
 * The zod schema of a run file (shape and types only; cross-field checks live in
 * validate.ts). Strict objects: an unknown field is reported rather than silently dropped,
 * because a file re-saved after loading must not lose data.
 */
import { SeedSchema } from '../seed.ts';
import { z } from 'zod';
import { RunConfigSchema } from '../search/config.ts';
import type { GenerationRecord } from '../search/types.ts';
import { REFUSAL_KINDS, RUN_FORMAT, RUN_VERSION, type BestGenome, type RunFile } from './types.ts';

const int0 = () => z.number().int().min(0);

export const TermValuesSchema = z.record(z.string(), z.number());

export const GaitReportSchema = z
  .object({
    distance: z.number(),
    upright: z.boolean(),
    fallSeconds: z.number().min(0).nullable(),
    steps: int0(),
    flight: z.number().min(0).max(1),
    seconds: z.number().min(0),
  })
  .strict();

export const GaitQualitySchema = z
  .object({
    speed: z.number(),
    stepLength: z.number(),
    cadence: z.number().min(0),
    torsoPitchMean: z.number(),
    torsoPitchWorst: z.number(),
    stanceKnee: z.number(),
  })
  .strict();

export const ScenarioSummarySchema = z
  .object({
    name: z.string(),
    fitness: z.number().min(0),
    terms: TermValuesSchema,
    gait: GaitReportSchema,
    quality: GaitQualitySchema,
    skipped: z.boolean(),
  })
  .strict();

export const StatsSchema = z
  .object({
    best: z.number(),
    mean: z.number(),
    median: z.number(),
    min: z.number(),
    std: z.number(),
    bestIndex: int0(),
    bestTerms: TermValuesSchema,
  })
  .strict();

export const GenerationRecordSchema = z
  .object({
    index: int0(),
    fitness: z.array(z.number().min(0)),
    terms: z.record(z.string(), z.array(z.number())),
    stateHash: z.array(z.string()),
    elite: z.array(z.boolean()),
    stats: StatsSchema,
    genomeHash: z.string().regex(/^[0-9a-f]{16}$/, 'expected 16 hex digits'),
    evaluated: int0(),
    reused: int0(),
    steps: z.array(int0()).optional(),
    flags: z.array(z.number().int().min(0).max(3)).optional(),
    bestGait: GaitReportSchema.nullable().optional(),
    bestQuality: GaitQualitySchema.nullable().optional(),
    scenarioFitness: z.record(z.string(), z.array(z.number().min(0))).optional(),
    bestScenarios: z.array(ScenarioSummarySchema).nullable().optional(),
    // v6: per candidate, its parents' indices in the previous generation (ranges: validate.ts).
    parents: z.array(z.array(int0())).optional(),
  })
  .strict();

export const BestGenomeSchema = z
  .object({
    generation: int0(),
    candidate: int0(),
    fitness: z.number().min(0),
    genome: z.string(),
  })
  .strict();

export const RunFileSchema = z
  .object({
    format: z.literal(RUN_FORMAT),
    // Older versions are accepted: their configs get the defaults of the fields added since, so
    // what the schema returns is a current-version run.
    version: z
      .number()
      .int()
      .min(1)
      .max(RUN_VERSION)
      .transform((): typeof RUN_VERSION => RUN_VERSION),
    app: z.object({ name: z.string(), version: z.string() }).strict(),
    engine: z.string(),
    createdAt: z.string(),
    config: RunConfigSchema,
    seed: SeedSchema,
    status: z.enum(['running', 'complete', 'stopped']),
    stopReason: z.string().nullable(),
    generations: z.array(GenerationRecordSchema),
    best: z.array(BestGenomeSchema),
    refusedWorkers: z
      .array(
        z
          .object({
            worker: z.string(),
            kind: z.enum(REFUSAL_KINDS),
            generation: int0(),
            island: int0().optional(),
            index: int0().optional(),
            reason: z.string(),
          })
          .strict(),
      )
      .optional(),
    redone: z.array(z.object({ worker: z.string(), from: int0(), through: int0() }).strict()).optional(),
  })
  .strict();

// Whatever the schemas accept must be a valid value of the TypeScript types (a compile error otherwise).
type Fits<A, B> = [A] extends [B] ? true : false;
const recordMatches: Fits<z.infer<typeof GenerationRecordSchema>, GenerationRecord> = true;
const bestMatches: Fits<z.infer<typeof BestGenomeSchema>, BestGenome> = true;
const runMatches: Fits<z.infer<typeof RunFileSchema>, RunFile> = true;
void recordMatches;
void bestMatches;
void runMatches;
