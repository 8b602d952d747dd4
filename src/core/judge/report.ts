/**
 * The one JSON document `npm run judge -- FILE --json` prints: every figure the judge measured on
 * one candidate of one run file. Versioned on its own (`format` and `version`), so a reader can
 * refuse a document it does not know instead of misreading it. The always-present sections are
 * the candidate, the consistency checks it passed and the judged episodes; the others are
 * present only when their flag asked for them (`--push-sweep`, `--stand`, `--stand-pushes`,
 * `--gait-lab`). A new figure is a new optional section here (version unchanged: readers of
 * version 1 ignore nothing they rely on); a change of an existing field's meaning is a version
 * step.
 *
 * Pure: no Node, no engine. scripts/judge.ts builds the document and checks it against this
 * schema before printing it, so what is printed always parses.
 */
import { z } from 'zod';
import { GaitLabSchema } from '../gait/lab-schema.ts';

export const JUDGE_FORMAT = 'ragdoll-ga-judge' as const;
export const JUDGE_VERSION = 1 as const;

const num = z.number();
const nonNeg = z.number().min(0);

const NameVersionSchema = z.object({ name: z.string(), version: z.string() }).strict();

/** The strict gait report of an episode (core/fitness/gait-report.ts). */
export const JudgeGaitSchema = z
  .object({
    distance: num,
    upright: z.boolean(),
    fallSeconds: num.nullable(),
    steps: z.number().int().min(0),
    flight: nonNeg,
    seconds: nonNeg,
  })
  .strict();

/** The gait quality figures of an episode (core/fitness/gait-quality.ts). */
export const JudgeQualitySchema = z
  .object({
    speed: num,
    stepLength: num,
    cadence: num,
    torsoPitchMean: num,
    torsoPitchWorst: num,
    stanceKnee: num,
  })
  .strict();

const Vec3Schema = z.object({ x: num, y: num, z: num }).strict();

/** A push as the episode applied it (core/scenario/pushes.ts). */
export const JudgePushSchema = z.object({ at: nonNeg, part: z.string(), force: Vec3Schema, seconds: nonNeg }).strict();

/** One judged episode: flat, pushed (one per push seed), uphill, bumps (core/scenario/judging.ts). */
export const JudgeEpisodeSchema = z
  .object({
    name: z.string(),
    kind: z.enum(['flat', 'pushed', 'uphill', 'bumps']),
    episodeSeconds: nonNeg,
    /** The push seed of a pushed episode (null for the others). */
    pushSeed: z.number().int().min(0).nullable(),
    pass: z.boolean(),
    /** What it misses of its targets ("fell at 12.3 s", "speed 0.81 < 0.9 m/s"); empty when it passes. */
    problems: z.array(z.string()),
    gait: JudgeGaitSchema,
    quality: JudgeQualitySchema,
    pushes: z.array(JudgePushSchema),
  })
  .strict();

/**
 * The run file's checks, the same as `npm run headless -- --replay`: the log's arithmetic and
 * rebuild (core/runfile/consistency.ts) and the judged candidate re-simulated on its own task
 * against its recorded fitness and trajectory hash. A document exists only for a candidate that
 * passed them (the judge refuses the others, exit 2), so `problems` is always empty here.
 */
export const JudgeConsistencySchema = z
  .object({
    problems: z.array(z.string()).max(0),
    /** Where the judged genome came from: rebuilt from the log, or the run's verbatim best genomes. */
    genomeSource: z.enum(['rebuilt', 'verbatim']),
    recorded: z.object({ fitness: num, stateHash: z.string() }).strict(),
    recomputed: z.object({ fitness: num, stateHash: z.string() }).strict(),
    reproduced: z.literal(true),
  })
  .strict();

/** The judged candidate. */
export const JudgeRunSchema = z
  .object({
    file: z.string(),
    /** The run's own app and engine build (the judge re-simulates on that build). */
    app: NameVersionSchema,
    engine: z.string(),
    seed: z.number().int(),
    task: z.string().nullable(),
    generation: z.number().int().min(0),
    candidate: z.number().int().min(0),
    /** The recorded fitness of the candidate on its run's task. */
    fitness: num,
    /** 64-bit hash (hex) of the genome's float32 bits (core/util/hash.ts), to name it across documents. */
    genomeHash: z.string(),
    genomeLength: z.number().int().min(0),
  })
  .strict();

/** The pushed episodes of the push seeds: how many were survived (upright to the end). */
export const JudgePushSetsSchema = z
  .object({
    seeds: z.array(z.number().int().min(0)),
    newtons: nonNeg,
    seconds: nonNeg,
    count: z.number().int().min(0),
    survived: z.number().int().min(0),
    of: z.number().int().min(0),
  })
  .strict();

/**
 * `--push-sweep`: the largest survivable pelvis push per direction x gait phase, by bisection
 * (docs/judging.md "Push sweep"). A push of `newtons` for `seconds` is survived when the ragdoll
 * is upright (head above the upright line) from the push to `surviveSeconds` after it. A cell's
 * `newtons` is the largest force found survived to within `toleranceNewtons` in the bracket
 * (the bracket's top survived: the cell is at least that); 0 when even the smallest tried push
 * fell (or the unpushed episode fell before the push time).
 */
export const JudgePushCellSchema = z
  .object({
    direction: z.number().int().min(0),
    phase: z.number().int().min(0),
    /** Episode time of the push (s). */
    at: nonNeg,
    /** Largest survived force found (N). */
    newtons: nonNeg,
    /** Smallest force found to fall (N); null when the top of the bracket was survived. */
    fellAt: nonNeg.nullable(),
    /** Episodes simulated for this cell. */
    episodes: z.number().int().min(0),
  })
  .strict();

export const JudgePushSweepSchema = z
  .object({
    part: z.string(),
    seconds: nonNeg,
    /** The bisection's bracket (N): `to` survived means the cell is at least `to`. */
    bracket: z.object({ from: nonNeg, to: nonNeg }).strict(),
    toleranceNewtons: z.number().positive(),
    /** Seconds after the push the ragdoll must still be upright. */
    surviveSeconds: nonNeg,
    /** Push directions in the ground plane: degrees counter-clockwise from the walking direction (0 = from behind, pushing forward; 90 = toward its left). */
    directions: z.array(z.object({ degrees: num, x: num, z: num }).strict()),
    /**
     * Gait phases: the fraction of the step cycle (touchdown of one foot to its next touchdown,
     * from the unpushed episode's own trace) at which the push starts. A standing candidate (no
     * steps) has one phase, `fraction` null.
     */
    phases: z.array(z.object({ fraction: num.min(0).max(1).nullable(), at: nonNeg }).strict()),
    /** The unpushed episode the phases were read from: its length (s) and when it fell (null: upright through its end). */
    unpushed: z.object({ seconds: nonNeg, fallSeconds: num.nullable() }).strict(),
    /** The step cycle the phases were taken from (s; null when standing). */
    cycleSeconds: nonNeg.nullable(),
    /** cells[direction * phases.length + phase]. */
    cells: z.array(JudgePushCellSchema),
    /** The weakest cell (its force, N), and how many cells survive 250 N and 350 N. */
    weakest: z.object({ newtons: nonNeg, direction: z.number().int().min(0), phase: z.number().int().min(0) }).strict(),
    cellsAt250: z.number().int().min(0),
    cellsAt350: z.number().int().min(0),
    /** Directions whose every phase survives 350 N. */
    directionsAt350: z.number().int().min(0),
  })
  .strict();

/** `--stand SECONDS`: the candidate's run task held longer, judged at its end. */
export const JudgeStandSchema = z
  .object({
    seconds: nonNeg,
    /** Where it must stay: the start (standing tasks) or the final flag (reach, course). */
    anchor: z.enum(['start', 'flag']),
    anchorAt: z.object({ x: num, z: num }).strict(),
    radius: nonNeg,
    upright: z.boolean(),
    fallSeconds: num.nullable(),
    /** Pelvis distance from the anchor on the ground plane at the end (m). */
    distance: nonNeg,
    held: z.boolean(),
  })
  .strict();

/** `--stand-pushes`: one push while standing from each direction; stays up, steps and stands again. */
export const JudgeStandPushSchema = z
  .object({
    degrees: num,
    /** Upright through the episode's end. */
    upright: z.boolean(),
    fallSeconds: num.nullable(),
    /** Foot touchdowns after the push (a recovery step). */
    steps: z.number().int().min(0),
    /** Both feet down and the pelvis still over the last second of the episode (stood again). */
    stoodAgain: z.boolean(),
    pass: z.boolean(),
  })
  .strict();

export const JudgeStandPushesSchema = z
  .object({
    newtons: nonNeg,
    seconds: nonNeg,
    /** Whether the unpushed episode stood at all (else no push is simulated: `pushes` empty, `passed` 0, `at` 0). */
    stood: z.boolean(),
    /** Episode time of the push (s): the first moment the unpushed episode stands; and the episode's length after it. */
    at: nonNeg,
    afterSeconds: nonNeg,
    pushes: z.array(JudgeStandPushSchema),
    passed: z.number().int().min(0),
    of: z.number().int().min(0),
  })
  .strict();

export const JudgeStandsSchema = z
  .object({
    held: JudgeStandSchema.optional(),
    pushed: JudgeStandPushesSchema.optional(),
  })
  .strict();

/** `--gait-lab`: the gait lab's figures, in the gait lab's own schema (core/gait/lab-schema.ts). */
export const JudgeGaitLabSchema = GaitLabSchema;

export const JudgeReportSchema = z
  .object({
    format: z.literal(JUDGE_FORMAT),
    version: z.literal(JUDGE_VERSION),
    /** The judge's own app and the engine build it ran on. */
    app: NameVersionSchema,
    engine: z.string(),
    run: JudgeRunSchema,
    consistency: JudgeConsistencySchema,
    episodes: z.array(JudgeEpisodeSchema),
    pushSets: JudgePushSetsSchema,
    /** Every judged episode passes (the exit code is 0 exactly then). */
    verdict: z.object({ pass: z.boolean(), problems: z.array(z.string()) }).strict(),
    pushSweep: JudgePushSweepSchema.optional(),
    stands: JudgeStandsSchema.optional(),
    gaitLab: JudgeGaitLabSchema.optional(),
  })
  .strict();

export type JudgeReport = z.infer<typeof JudgeReportSchema>;
export type JudgeEpisodeReport = z.infer<typeof JudgeEpisodeSchema>;
export type JudgePushSweep = z.infer<typeof JudgePushSweepSchema>;
export type JudgePushCell = z.infer<typeof JudgePushCellSchema>;
export type JudgeStand = z.infer<typeof JudgeStandSchema>;
export type JudgeStandPushes = z.infer<typeof JudgeStandPushesSchema>;
export type JudgeConsistency = z.infer<typeof JudgeConsistencySchema>;
export type JudgeRun = z.infer<typeof JudgeRunSchema>;
