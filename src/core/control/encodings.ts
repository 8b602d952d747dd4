/**
 * Genome encodings: how a flat Float32Array becomes a controller (core/control/controller.ts) that
 * writes actions on the 17 parts. Every gene value is normalised to [-1, 1]; decoding scales it
 * by the part's strength (see `partStrengths`), so operators never need to know the physical units.
 *
 * A genome is a sequence of genes; gene g drives physics steps [g*holdSteps, (g+1)*holdSteps)
 * (`geneAt`). With cycleGenes = n > 0 the genome has n genes that repeat every n*holdSteps steps.
 * Each gene holds data for all 17 parts (thesis 3.1.1), laid out as an optional per-gene header
 * followed by PART_COUNT blocks of `partSize` floats, so "mutate part of a gene" (thesis 3.1.2)
 * is "re-draw one block".
 */
import { PART_COUNT, PARTS, partMass } from '../body/model.ts';
import type { Rng } from '../util/rng.ts';
import { z } from 'zod';
import { finite } from '../validate.ts';
import { EncodingBaseSchema, GaitSchema, type EncodingBaseConfig, type SolverConfig } from './schema.ts';
import { gaitConfig, GAIT_PART_SIZE, GaitController, geneToAngle } from './gait.ts';
import { createActionFrame, type ActionFrame, type ControlTask, type Controller } from './controller.ts';

/** What the shared code below reads of a task: its encoding's shared settings (a TaskConfig is one). */
type TaskConfig = ControlTask<EncodingBaseConfig>;

export { createActionFrame, type ActionFrame };
import { BALANCE_PARAM_COUNT, BalanceController } from './balance.ts';
import { CAPTURE_PARAM_COUNT } from './capture-params.ts';
import { CaptureController } from './capture.ts';

const G = 9.81;

/**
 * Raw torques on the parts: at fewer iterations the joints open further and the angular limits
 * give way under sustained maximal torque (tests/model.test.ts: with 4-6 iterations, or 8-10
 * iterations of 1 PGS iteration, an elbow twists past its tolerance). Raw torques slam hands and
 * feet into the ground as motors do (MOTOR_SOLVER), and the same remedies but the motor damping
 * hold them: on hard episodes 12 iterations at engine defaults give a per-step gap of
 * p99 3.1 cm, worst 8.8 cm; 7 x 2 PGS iterations with 0.1 m prediction 1.4 / 2.6 cm.
 */
const TORQUE_SOLVER_ITERATIONS = 7;
const TORQUE_SOLVER: SolverConfig = { pgsIterations: 2, predictionDistance: 0.1, distalArmature: 0.02 };
/**
 * Joint motors are solved with the joints; more iterations barely change their gaps (they come
 * from ground impacts), but they do make the motors track their targets more stiffly: a
 * controller is tuned at its encoding's count.
 */
const MOTOR_SOLVER_ITERATIONS = 4;
/**
 * Adult-strength motors swing light hands and feet into the ground at several m/s, and the
 * body's weight then lands on a part 1/100 of its mass: at engine defaults a joint opens for a
 * step by 5 cm at the 99th percentile, at any iteration count. Two velocity iterations per solver
 * iteration, contacts solved from 10 cm before they touch, armature on the hands and feet and
 * 1.5x the motor damping (slower swings, softer impacts) hold it to 1.6 cm
 * (tests/joint-integrity.test.ts; docs/physics.md has each option's share).
 */
const MOTOR_SOLVER: SolverConfig = {
  pgsIterations: 2,
  predictionDistance: 0.1,
  distalArmature: 0.02,
  motorDamping: 0.12,
};
/** The gait encoding's reflex gains were tuned at 12; at 4 the ankle reflex loses most of its effect. */
const GAIT_SOLVER_ITERATIONS = 12;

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
function defineEncoding<N extends string, S extends z.ZodRawShape>(
  name: N,
  own: S,
  spec: Omit<Encoding<z.infer<Settings<N, S>>>, 'name' | 'schema'>,
): Encoding<z.infer<Settings<N, S>>> & { readonly name: N; readonly schema: Settings<N, S> } {
  return { name, schema: settings(name, own), ...spec };
}

/** An open-loop encoding's gene -> actions (the thesis's representations). */
type Decode = (genome: Float32Array, gene: number, strength: PartStrengths, out: ActionFrame) => void;

/**
 * An open-loop encoding as a controller: every physics step it looks up the gene that drives
 * it and decodes that gene when it differs from the last one; sensors are never read. After
 * the genome's last gene (the judging second after an episode) the last gene holds.
 */
export function keyframeController(decode: Decode, genome: Float32Array, task: TaskConfig): Controller {
  const strength = partStrengths(task.encoding);
  const last = geneCount(task) - 1;
  let gene = -1;
  return {
    period: 1,
    closedLoop: false,
    control(s, out) {
      const g = Math.min(geneAt(task, s.step), last);
      if (g === gene) return false;
      decode(genome, g, strength, out);
      gene = g;
      return true;
    },
  };
}

export function geneSize(e: Encoding): number {
  return e.headerSize + PART_COUNT * e.partSize;
}

/** Physics steps of an episode. */
export function episodeSteps(task: TaskConfig): number {
  return Math.round(task.episodeSeconds * task.stepHz);
}

export function geneCount(task: TaskConfig): number {
  const enc = getEncoding(task.encoding.name);
  if (enc.genes) return enc.genes(task);
  return task.encoding.cycleGenes > 0
    ? task.encoding.cycleGenes
    : Math.ceil(episodeSteps(task) / task.encoding.holdSteps);
}

/** The gene that drives physics step `step`. */
export function geneAt(task: TaskConfig, step: number): number {
  const g = Math.floor(step / task.encoding.holdSteps);
  // An encoding that sets its own gene count repeats them (a gait's second half-cycle replays them mirrored).
  if (getEncoding(task.encoding.name).genes) return g % geneCount(task);
  return task.encoding.cycleGenes > 0 ? g % task.encoding.cycleGenes : g;
}

export function genomeLength(task: TaskConfig): number {
  return geneCount(task) * geneSize(getEncoding(task.encoding.name));
}

/**
 * Maximum torque, force and push-off per part. A torque applied to a part (torque encodings) is
 * at most torqueScale * m * g * length: enough to lift the part about its end, so a hand cannot
 * spin at absurd rates. Torques that large on light distal parts already strain the impulse
 * solver; adult joint strengths (Part.maxTorque: ~180 N·m at hip and knee) are only safe through
 * joint motors, which the solver handles together with the limits (the motor encoding).
 * Forces: a multiple of the part's weight.
 */
export interface PartStrengths {
  /** Torque encodings: torque applied to the part itself (N·m). */
  torque: Float32Array;
  /** Motor encoding: peak torque of the joint between the part and its parent (N·m). */
  motor: Float32Array;
  force: Float32Array;
  pushOff: Float32Array;
}

export function partStrengths(enc: EncodingBaseConfig): PartStrengths {
  const torque = new Float32Array(PART_COUNT),
    force = new Float32Array(PART_COUNT),
    pushOff = new Float32Array(PART_COUNT);
  const motor = new Float32Array(PART_COUNT);
  for (let i = 0; i < PART_COUNT; i++) {
    const w = partMass(i) * G;
    torque[i] = enc.torqueScale * w * PARTS[i].length;
    motor[i] = enc.torqueScale * PARTS[i].maxTorque;
    force[i] = enc.forceScale * w;
    pushOff[i] = enc.pushOffScale * w;
  }
  return { torque, force, pushOff, motor };
}

function fillUniform(rng: Rng, a: Float32Array, from: number, count: number): void {
  for (let i = 0; i < count; i++) a[from + i] = rng.range(-1, 1);
}

/** randomGene / randomPart of an encoding whose gene is 17 blocks of 3 uniform values. */
const uniformVec3Parts: Pick<Encoding<unknown>, 'randomGene' | 'randomPart'> = {
  randomGene(rng, genome, gene) {
    fillUniform(rng, genome, gene * PART_COUNT * 3, PART_COUNT * 3);
  },
  randomPart(rng, genome, gene, part) {
    fillUniform(rng, genome, (gene * PART_COUNT + part) * 3, 3);
  },
};

/** Thesis representation 2: a torque vector per part per gene. */
const torque = defineEncoding(
  'torque',
  {},
  {
    description: 'one torque vector per part per gene (thesis representation 2)',
    headerSize: 0,
    partSize: 3,
    usesForces: false,
    usesMotors: false,
    solverIterations: TORQUE_SOLVER_ITERATIONS,
    solver: TORQUE_SOLVER,
    ...uniformVec3Parts,
    controller: (genome, task) => keyframeController(decodeTorque, genome, task),
  },
);

const decodeTorque: Decode = (genome, gene, strength, out) => {
  const base = gene * PART_COUNT * 3;
  const t = out.torque;
  for (let i = 0; i < PART_COUNT; i++) {
    const s = strength.torque[i];
    const o = i * 3;
    t[o] = genome[base + o] * s;
    t[o + 1] = genome[base + o + 1] * s;
    t[o + 2] = genome[base + o + 2] * s;
  }
};

/**
 * Thesis representation 1: per gene a torque axis shared by all parts (drawn per gene), and per
 * part a horizontal force (x, z), a vertical push-off that acts only while the part touches the
 * ground, and the torque magnitude about the gene's axis.
 * Gene: [ax, ay, az, then per part: fx, fz, push, torque].
 */
const forceTorque = defineEncoding(
  'force-torque',
  {},
  {
    description: 'horizontal force, ground push-off and a torque about a per-gene axis (thesis representation 1)',
    headerSize: 3,
    partSize: 4,
    usesForces: true,
    usesMotors: false,
    solverIterations: TORQUE_SOLVER_ITERATIONS,
    solver: TORQUE_SOLVER,
    randomGene(rng, genome, gene) {
      fillUniform(rng, genome, gene * (3 + PART_COUNT * 4), 3 + PART_COUNT * 4);
    },
    randomPart(rng, genome, gene, part) {
      fillUniform(rng, genome, gene * (3 + PART_COUNT * 4) + 3 + part * 4, 4);
    },
    controller: (genome, task) => keyframeController(decodeForceTorque, genome, task),
  },
);

const decodeForceTorque: Decode = (genome, gene, strength, out) => {
  const base = gene * (3 + PART_COUNT * 4);
  let ax = genome[base],
    ay = genome[base + 1],
    az = genome[base + 2];
  const n = Math.sqrt(ax * ax + ay * ay + az * az);
  // A near-zero axis means "no torque this gene" rather than a division blow-up.
  if (n < 1e-6) ax = ay = az = 0;
  else {
    ax /= n;
    ay /= n;
    az /= n;
  }
  for (let i = 0; i < PART_COUNT; i++) {
    const b = base + 3 + i * 4,
      o = i * 3;
    out.force[o] = genome[b] * strength.force[i];
    out.force[o + 1] = 0;
    out.force[o + 2] = genome[b + 1] * strength.force[i];
    // Push-off only upward: a negative gene value means "do not push".
    out.pushOff[i] = Math.max(0, genome[b + 2]) * strength.pushOff[i];
    const m = genome[b + 3] * strength.torque[i];
    out.torque[o] = ax * m;
    out.torque[o + 1] = ay * m;
    out.torque[o + 2] = az * m;
  }
};

/**
 * Joint motors: per gene and part, target angles of the joint to its parent (x, y, z; a hinge
 * uses z). The engine's position motors drive each joint toward its target with at most the
 * joint's strength (`Part.maxTorque` x torqueScale), solved together with the joint limits, so
 * strong muscles never pull the ragdoll apart. Gene value 0 is the standing pose, +1 the upper
 * limit, -1 the lower one. Hold a gene for several steps (holdSteps) for smooth motion.
 */
const motor = defineEncoding(
  'motor',
  {},
  {
    description: 'target angles for every joint motor, 0 = standing pose (PD muscles, smoothest motion)',
    headerSize: 0,
    partSize: 3,
    usesForces: false,
    usesMotors: true,
    solverIterations: MOTOR_SOLVER_ITERATIONS,
    solver: MOTOR_SOLVER,
    ...uniformVec3Parts,
    controller: (genome, task) => keyframeController(decodeMotor, genome, task),
  },
);

const decodeMotor: Decode = (genome, gene, _strength, out) => {
  const base = gene * PART_COUNT * 3;
  for (let k = 0; k < PART_COUNT * 3; k++) out.target[k] = geneToAngle(genome[base + k], k);
};

/** Keyframes start near the standing pose (a fraction of each joint's range): a random pose at
 * full range throws the ragdoll over before the reflexes can matter, and mutation still reaches
 * the whole range by recombining and re-drawing. */
const GAIT_INIT = 0.3;

function fillGaitPart(rng: Rng, genome: Float32Array, at: number): void {
  genome[at] = rng.range(-GAIT_INIT, GAIT_INIT);
  genome[at + 1] = rng.range(-GAIT_INIT, GAIT_INIT);
  genome[at + 2] = rng.range(-GAIT_INIT, GAIT_INIT);
  genome[at + 3] = rng.range(-1, 1);
}

/**
 * Closed-loop gait (core/control/gait.ts): per gene, a keyframe of joint targets (as 'motor') and a
 * reflex factor per part, for one half of a mirrored cycle; balance reflexes from the pelvis's
 * lean are added to the targets once per control step (feedbackSteps).
 * Gene: per part [tx, ty, tz, reflex]; the pelvis's tx is the lean the reflexes hold.
 */
const gait = defineEncoding(
  'gait',
  {
    /** The controller's reflexes (core/control/gait.ts); absent means DEFAULT_GAIT (open loop, 4 keyframes). */
    gait: GaitSchema.optional(),
  },
  {
    description: 'mirrored keyframe cycle of joint motor targets with evolved balance reflexes (closed loop)',
    headerSize: 0,
    partSize: GAIT_PART_SIZE,
    usesForces: false,
    usesMotors: true,
    solverIterations: GAIT_SOLVER_ITERATIONS,
    randomGene(rng, genome, gene) {
      for (let i = 0; i < PART_COUNT; i++) fillGaitPart(rng, genome, (gene * PART_COUNT + i) * GAIT_PART_SIZE);
    },
    randomPart(rng, genome, gene, part) {
      fillGaitPart(rng, genome, (gene * PART_COUNT + part) * GAIT_PART_SIZE);
    },
    // One half of the cycle; the other half replays it mirrored.
    genes: (task) => gaitConfig(task).genes,
    controller: (genome, task) => new GaitController(genome, task),
  },
);

/** The balance encoding's initial genomes lie within this of the nominal (all-zero) controller. */
const BALANCE_INIT = 0.25;

/**
 * SIMBICON-style balance controller (core/control/balance.ts): one gene of BALANCE_PARAM_COUNT
 * normalised parameters, read as PART_COUNT pairs so partial mutation re-draws one pair. The
 * all-zero genome is the hand-set controller; random genomes are drawn around it.
 */
const balance = defineEncoding(
  'balance',
  {
    /**
     * Metres from the target within which the controller stops stepping and stands in double
     * support (core/control/balance.ts), from the start or from the first touchdown there. Absent
     * or 0: it never stands (files made before it existed replay unchanged).
     */
    standRadius: finite().min(0).max(1000).optional(),
    /**
     * The walking speed (m/s) the controller regulates toward (core/control/balance.ts), slowing
     * near the target so it arrives with its feet under it. Absent: no speed regulation (files
     * made before it existed replay unchanged).
     */
    targetSpeed: finite().min(0).max(3).optional(),
    /** Push recovery (core/control/balance.ts Recovery). Absent: none (older files replay unchanged). */
    recovery: z
      .object({
        frame: finite().min(0).max(1).optional(),
        aim: finite().min(0).max(1).optional(),
        quickStep: finite().min(0).max(2).optional(),
        rollAssist: finite().min(0).max(2).optional(),
        holdStep: finite().min(0).max(2).optional(),
        smooth: finite().min(0).max(5).optional(),
      })
      .strict()
      .optional(),
  },
  {
    description:
      'SIMBICON-style walking controller: state machine, world-frame torso and swing hip, foot-placement feedback (closed loop)',
    headerSize: 0,
    partSize: BALANCE_PARAM_COUNT / PART_COUNT,
    usesForces: false,
    usesMotors: true,
    randomGene(rng, genome, gene) {
      for (let i = 0; i < BALANCE_PARAM_COUNT; i++)
        genome[gene * BALANCE_PARAM_COUNT + i] = rng.range(-BALANCE_INIT, BALANCE_INIT);
    },
    randomPart(rng, genome, gene, part) {
      const n = BALANCE_PARAM_COUNT / PART_COUNT;
      for (let i = 0; i < n; i++)
        genome[gene * BALANCE_PARAM_COUNT + part * n + i] = rng.range(-BALANCE_INIT, BALANCE_INIT);
    },
    solverIterations: MOTOR_SOLVER_ITERATIONS,
    solver: MOTOR_SOLVER,
    // The genome is one gene of a few dozen parameters: every child is perturbed a little
    // (gaussian, rate 1) rather than a gene re-drawn now and then (crossover, which cuts between
    // genes, cannot mix a one-gene genome).
    ga: { elitism: 4, mutation: { kind: 'gaussian', rate: 1, sigma: 0.08 } },
    steerable: true,
    genes: () => 1,
    controller: (genome, task) => new BalanceController(genome, task),
  },
);

/**
 * The capture controller's solver. At MOTOR_SOLVER's two PGS iterations the joint motors fall
 * far short of their strength under a standing body's sustained load: a stand sags (the head
 * 11-13 cm low), the ankles cannot hold the centre of mass over the feet, and the light feet rock
 * on their edges every few steps, which walks them backward (the balance encoding's hand-set
 * stand slid 3.6 cm/s and fell at 15 s). Eight PGS iterations hold the posture (head within 1 cm);
 * armature of 0.3 kg m^2 on the hands and feet stops the rocking: the nominal capture genome's
 * feet moved 2 cm in 120 s, against 17 cm in 60 s at 0.1 and 15 cm in 30 s at 0.02
 * (docs/walking.md, "Foot creep").
 */
const CAPTURE_SOLVER: SolverConfig = { ...MOTOR_SOLVER, pgsIterations: 8, distalArmature: 0.3 };

/** The capture encoding's initial genomes lie within this of the nominal (all-zero) controller. */
const CAPTURE_INIT = 0.25;
/** Its genome: one gene; the parameters beyond a whole number per part are the gene's header. */
const CAPTURE_PART_SIZE = Math.floor(CAPTURE_PARAM_COUNT / PART_COUNT);
const CAPTURE_HEADER = CAPTURE_PARAM_COUNT - CAPTURE_PART_SIZE * PART_COUNT;

/**
 * Capture-point standing and stepping (core/control/capture.ts): one gene of CAPTURE_PARAM_COUNT
 * normalised parameters (capture-params.ts). The all-zero genome is the hand-set controller, which
 * stands and recovers by construction; random genomes are drawn around it.
 */
const capture = defineEncoding(
  'capture',
  {
    /** Metres from the final flag within which it stands; absent or 0: it walks on while targetSpeed > 0. */
    standRadius: finite().min(0).max(1000).optional(),
    /** The walking speed (m/s) it steps toward the flag at; absent or 0: it stands and steps only to recover. */
    targetSpeed: finite().min(0).max(3).optional(),
  },
  {
    description:
      'capture-point controller: ankle and hip strategy standing, recovery and walking steps placed from the capture point (closed loop)',
    headerSize: CAPTURE_HEADER,
    partSize: CAPTURE_PART_SIZE,
    usesForces: false,
    usesMotors: true,
    randomGene(rng, genome, gene) {
      for (let i = 0; i < CAPTURE_PARAM_COUNT; i++)
        genome[gene * CAPTURE_PARAM_COUNT + i] = rng.range(-CAPTURE_INIT, CAPTURE_INIT);
    },
    randomPart(rng, genome, gene, part) {
      const at = gene * CAPTURE_PARAM_COUNT + CAPTURE_HEADER + part * CAPTURE_PART_SIZE;
      for (let i = 0; i < CAPTURE_PART_SIZE; i++) genome[at + i] = rng.range(-CAPTURE_INIT, CAPTURE_INIT);
    },
    solverIterations: MOTOR_SOLVER_ITERATIONS,
    solver: CAPTURE_SOLVER,
    ga: { elitism: 4, mutation: { kind: 'gaussian', rate: 1, sigma: 0.08 } },
    steerable: true,
    genes: () => 1,
    controller: (genome, task) => new CaptureController(genome, task),
  },
);

/** Every encoding by its config name (`task.encoding.name`): the task schema, CLI and page list these. */
export const ENCODINGS = { torque, 'force-torque': forceTorque, motor, gait, balance, capture } satisfies Record<
  string,
  { readonly name: string; readonly schema: z.ZodObject }
>;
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

/** A fresh random genome for a task (every gene drawn by randomGene). */
export function randomGenome(task: TaskConfig, rng: Rng): Float32Array {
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
