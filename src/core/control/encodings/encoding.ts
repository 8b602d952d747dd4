/**
 * What an encoding is (one registry entry, encodings.ts) and the gene layout every entry shares.
 *
 * A genome is a sequence of genes; gene g drives physics steps [g*holdSteps, (g+1)*holdSteps)
 * (`geneAt`). With cycleGenes = n > 0 the genome has n genes that repeat every n*holdSteps steps.
 * Each gene holds data for all 17 parts (thesis 3.1.1), laid out as an optional per-gene header
 * followed by PART_COUNT blocks of `partSize` floats, so "mutate part of a gene" (thesis 3.1.2)
 * is "re-draw one block".
 */
import { z } from 'zod';
import { PART_COUNT } from '../../body/model.ts';
import type { Rng } from '../../util/rng.ts';
import type { ControlTask, Controller } from '../controller.ts';
import { EncodingBaseSchema, type EncodingBaseConfig, type SolverConfig } from '../schema.ts';

/** What the encodings read of a task: its encoding's shared settings (a TaskConfig is one). */
export type EncodingTask = ControlTask<EncodingBaseConfig>;

/**
 * An encoding, one entry that owns everything about itself. C: its settings in a task
 * (`task.encoding`), which its controller and gene count read.
 */
export interface Encoding<C = EncodingBaseConfig> {
  readonly name: string;
  readonly description: string;
  /**
   * Its settings' schema: `name`, the shared settings (schema.ts EncodingBaseSchema) and its own,
   * strict, so another encoding's settings (a gait block on the balance controller) never parse.
   */
  readonly schema: z.ZodType<C>;
  /** Floats before the per-part blocks of a gene. */
  readonly headerSize: number;
  /** Floats per part in a gene. */
  readonly partSize: number;
  /** Whether the controller writes forces or push-off (lets the simulator skip those calls). */
  readonly usesForces: boolean;
  /** Whether the controller writes joint motor targets instead of torques. */
  readonly usesMotors: boolean;
  /**
   * Solver iterations a task with this encoding gets unless it sets its own: the fewest at which
   * its joints stay together on hard episodes (tests/joint-integrity.test.ts). Joint motors are
   * solved with the joints, so motor encodings need far fewer than raw torques.
   */
  readonly solverIterations: number;
  /** Further solver settings a task with this encoding gets unless it sets its own; none: engine defaults. */
  readonly solver?: SolverConfig;
  /**
   * GA settings that suit it, over the GA's defaults and under a preset's (search/config.ts
   * gaDefaultsFor, which validates them as every GA setting).
   */
  readonly ga?: Readonly<Record<string, unknown>>;
  /** Whether its controller steers (steer(target, speed), as BalanceController): play mode drives only those. */
  readonly steerable?: boolean;
  /** Fills one whole gene (header and every part) with fresh random values. */
  randomGene(rng: Rng, genome: Float32Array, gene: number): void;
  /** Re-draws the block of one part in one gene (the thesis's partial mutation). */
  randomPart(rng: Rng, genome: Float32Array, gene: number, part: number): void;
  /** Genes in a genome for this task, when the encoding decides it (otherwise from cycleGenes and the episode). */
  genes?(task: ControlTask<C>): number;
  /** The genome as a controller (src/core/control/controller.ts): what the simulator runs. */
  controller(genome: Float32Array, task: ControlTask<C>): Controller;
}

/** An encoding's settings schema: its name, the shared settings, then its own (the order run files store them in). */
function settings<N extends string, S extends z.ZodRawShape>(name: N, own: S) {
  return z.object({ name: z.literal(name), ...EncodingBaseSchema.shape, ...own }).strict();
}
type Settings<N extends string, S extends z.ZodRawShape> = ReturnType<typeof settings<N, S>>;

/** An entry from its name, its own settings and the rest (typed by its settings). */
export function defineEncoding<N extends string, S extends z.ZodRawShape>(
  name: N,
  own: S,
  spec: Omit<Encoding<z.infer<Settings<N, S>>>, 'name' | 'schema'>,
): Encoding<z.infer<Settings<N, S>>> & { readonly name: N; readonly schema: Settings<N, S> } {
  return { name, schema: settings(name, own), ...spec };
}

export function geneSize(e: Encoding): number {
  return e.headerSize + PART_COUNT * e.partSize;
}

/** Physics steps of an episode. */
export function episodeSteps(task: EncodingTask): number {
  return Math.round(task.episodeSeconds * task.stepHz);
}

/** Genes in the genome of an encoding without its own gene count: from cycleGenes, or one per holdSteps of the episode. */
export function openLoopGeneCount(task: EncodingTask): number {
  return task.encoding.cycleGenes > 0
    ? task.encoding.cycleGenes
    : Math.ceil(episodeSteps(task) / task.encoding.holdSteps);
}

/** The gene that drives physics step `step`, for an encoding without its own gene count. */
export function openLoopGeneAt(task: EncodingTask, step: number): number {
  const g = Math.floor(step / task.encoding.holdSteps);
  return task.encoding.cycleGenes > 0 ? g % task.encoding.cycleGenes : g;
}
