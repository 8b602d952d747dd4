/**
 * The task config's schema, its defaults and its parser: everything that shapes a candidate's
 * result besides its genome (scene, physics, episode, encoding, fitness). The presets
 * (presets.ts) and resolveTask (task.ts) build on it.
 */
import { z } from 'zod';
import { EncodingSchema, ENCODINGS, type EncodingConfig } from './control/encodings.ts';
import { SolverSchema } from './control/schema.ts';
import { BodySchema } from './body/ranges.ts';
import { ConfigError, finite, toIssues, type ConfigIssue } from './validate.ts';
import { GroundSchema } from './scenario/ground.ts';
import { PushesSchema } from './scenario/pushes.ts';
import { termIssues, TermSchema } from './fitness/terms.ts';

const xz = z.object({ x: finite(), z: finite() }).strict();
const TargetSchema = z.object({ x: finite(), z: finite(), radius: finite().min(0.05).max(100) }).strict();

/** One scenario of a task: a name and the fields it replaces (each validated as the task's own). */
export const ScenarioSchema = z
  .object({
    name: z.string().min(1).max(64),
    episodeSeconds: finite().min(0.25).max(120).optional(),
    pushes: PushesSchema.optional(),
    ground: GroundSchema.optional(),
    target: TargetSchema.optional(),
    waypoints: z.array(TargetSchema).min(1).max(16).optional(),
  })
  .strict();
export type ScenarioConfig = z.infer<typeof ScenarioSchema>;

export const TaskSchema = z
  .object({
    /** Preset this task came from (informational; the fields below are what counts). */
    preset: z.string().max(64),
    episodeSeconds: finite().min(0.25).max(120),
    stepHz: z.number().int().min(30).max(480),
    solverIterations: z.number().int().min(1).max(64),
    solver: SolverSchema.optional(),
    /** Joint ranges other than the model's (core/body/ranges.ts); absent: the model's own. */
    body: BodySchema.optional(),
    gravity: finite().min(-100).max(0),
    groundFriction: finite().min(0).max(10),
    /** Where the pelvis starts (the start zone's centre), on the ground plane. */
    start: xz,
    /** The target zone's centre and radius. */
    target: TargetSchema,
    /**
     * A course: zones to pass through in order before the target (the balance controller heads
     * for the first one not yet reached; the course term scores them). Absent: straight to the target.
     */
    waypoints: z.array(TargetSchema).min(1).max(16).optional(),
    /** A part farther than this from the start (or below -1 m) ends the episode as a failure. */
    arenaRadius: finite().min(2).max(10000),
    /** Seconds between fitness samples (thesis: 0.25 s for walking). */
    sampleSeconds: finite()
      .min(1 / 480)
      .max(10),
    encoding: EncodingSchema,
    /**
     * Early termination: the episode ends at the first gait frame (core/fitness/gait-report.ts) with the
     * head below 60 % of its standing height; the fitness is what the trace earned until then.
     */
    endOnFall: z.boolean().default(false),
    fitness: z.object({ terms: z.array(TermSchema).min(1).max(16) }).strict(),
    /** Forces on the parts during the episode (core/scenario/pushes.ts); absent or []: none. */
    pushes: PushesSchema.optional(),
    /** The ground (core/scenario/ground.ts); absent: flat, as every task before this field. */
    ground: GroundSchema.optional(),
    /**
     * Several episodes per candidate, each the task with these fields replaced
     * (core/scenario/scenarios.ts); the fitness aggregates theirs. Absent: one episode.
     */
    scenarios: z.array(ScenarioSchema).min(1).max(8).optional(),
    /** How the scenarios' fitnesses combine: the worst ('min', the default) or the mean. */
    aggregate: z.enum(['min', 'mean']).optional(),
    /**
     * The scenarios after the first are simulated only when the first scores at least this; below
     * it they score 0 without being simulated (a candidate that falls at once is not tried on the
     * slope). Absent: every scenario is simulated.
     */
    scenarioGate: finite().min(0).max(1).optional(),
  })
  .strict()
  .superRefine((t, ctx) => {
    /** A duration of the task that must be a whole number of physics steps. */
    const wholeSteps = (path: (string | number)[], seconds: number) => {
      const steps = seconds * t.stepHz;
      if (Math.abs(steps - Math.round(steps)) > 1e-9)
        ctx.addIssue({
          code: 'custom',
          path,
          message: `${path[path.length - 1]} * stepHz must be a whole number of steps (got ${steps})`,
        });
    };
    wholeSteps(['episodeSeconds'], t.episodeSeconds);
    wholeSteps(['sampleSeconds'], t.sampleSeconds);
    if (t.fitness.terms.every((x) => x.weight === 0))
      ctx.addIssue({ code: 'custom', path: ['fitness', 'terms'], message: 'at least one term needs a weight above 0' });
    // Each term checks the task around it (fitness/terms.ts: what it needs, its own rules).
    for (const issue of termIssues(t)) ctx.addIssue({ code: 'custom', path: [...issue.path], message: issue.message });
    const names = new Set<string>();
    t.scenarios?.forEach((sc, i) => {
      if (names.has(sc.name))
        ctx.addIssue({
          code: 'custom',
          path: ['scenarios', i, 'name'],
          message: `scenario "${sc.name}" appears twice; names must differ`,
        });
      names.add(sc.name);
      wholeSteps(['scenarios', i, 'episodeSeconds'], sc.episodeSeconds ?? t.episodeSeconds);
    });
    const seen = new Set<string>();
    t.fitness.terms.forEach((x, i) => {
      if (seen.has(x.term))
        ctx.addIssue({
          code: 'custom',
          path: ['fitness', 'terms', i, 'term'],
          message: `term "${x.term}" appears twice; give it one weight`,
        });
      seen.add(x.term);
    });
  });
/**
 * A run's one genome serves every scenario, so an open-loop genome sized by the episode (one
 * gene per holdSteps steps) cannot serve a scenario of another length: its episode would end in
 * a genome-length error at the first candidate that passes the gate. Checked for runs
 * (search/config.ts resolveRunConfig), not in the task schema, so that a stored task such as
 * the golden vectors' (every encoding under every preset, gated out before such a scenario)
 * still loads and replays.
 */
export function scenarioGenomeIssues(t: TaskConfig, where = 'task'): ConfigIssue[] {
  if (!t.scenarios || !genesFollowEpisode(t)) return [];
  const out: ConfigIssue[] = [];
  t.scenarios.forEach((sc, i) => {
    if (sc.episodeSeconds === undefined || geneSpan(t, sc.episodeSeconds) === geneSpan(t, t.episodeSeconds)) return;
    out.push({
      path: `${where}.scenarios[${i}].episodeSeconds`,
      message: `scenario "${sc.name}" lasts ${sc.episodeSeconds} s but the ${t.encoding.name} encoding's genome holds one gene per ${t.encoding.holdSteps} steps of the task's ${t.episodeSeconds} s: give the scenario the task's episodeSeconds, or set encoding.cycleGenes`,
    });
  });
  return out;
}

/** Whether the genome's length follows the episode's (an encoding without its own gene count, cycleGenes 0). */
function genesFollowEpisode(t: { encoding: { name: string; cycleGenes?: number } }): boolean {
  const enc = ENCODINGS[t.encoding.name as keyof typeof ENCODINGS] as { genes?: unknown } | undefined;
  return enc !== undefined && enc.genes === undefined && !(t.encoding.cycleGenes! > 0);
}

/** Genes an episode of this length needs (encodings.ts geneCount without cycleGenes). */
function geneSpan(t: { stepHz: number; encoding: { holdSteps?: number } }, seconds: number): number {
  return Math.ceil(Math.round(seconds * t.stepHz) / (t.encoding.holdSteps ?? 1));
}

/** A validated task; its encoding read through EncodingConfig (every entry's own settings optional). */
export type TaskConfig = Omit<z.infer<typeof TaskSchema>, 'encoding'> & { encoding: EncodingConfig };

export function defaultTask(): TaskConfig {
  const encoding: EncodingConfig = {
    name: 'torque',
    holdSteps: 1,
    cycleGenes: 0,
    torqueReaction: true,
    torqueScale: 1,
    forceScale: 0.5,
    pushOffScale: 1,
  };
  return {
    preset: 'reach',
    episodeSeconds: 10,
    stepHz: 60,
    // The encoding's; resolveTask gives each encoding its own unless a preset or the caller sets it.
    solverIterations: ENCODINGS[encoding.name].solverIterations,
    solver: { ...ENCODINGS[encoding.name].solver! },
    gravity: -9.81,
    groundFriction: 0.9,
    start: { x: 0, z: 0 },
    target: { x: 4, z: 0, radius: 0.5 },
    arenaRadius: 100,
    sampleSeconds: 0.25,
    encoding,
    endOnFall: false,
    fitness: { terms: [{ term: 'reach', weight: 1, mode: 'end' }] },
  };
}

/**
 * The task presets, each one entry that owns everything about itself: a line saying what it asks
 * for (the page's picker and the CLI's help; its numbers read from the resolved task), its task
 * overrides (applied on top of defaultTask()) and its search settings (applied on top of the GA's
 * and the encoding's defaults by resolveRunConfig, which validates them: a misspelt setting is a
 * ConfigError naming the field). Adding a preset is adding an entry here, plus its golden vectors
 * (DEVELOPERS.md).
 */

/** Validates a complete task config (as stored in a run file). */
export function parseTask(x: unknown, where = 'task'): TaskConfig {
  const r = TaskSchema.safeParse(x);
  if (!r.success) throw new ConfigError(toIssues(r.error.issues, where));
  return r.data;
}
