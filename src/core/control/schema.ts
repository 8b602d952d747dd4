/**
 * Settings schemas the controllers and the simulator read, below the task (task.ts composes
 * them): the settings every encoding shares, the gait encoding's reflexes and the solver's settings. Kept apart from task.ts so that
 * control/ never imports the task module that imports it.
 */
import { z } from 'zod';
import { finite } from '../validate.ts';

/**
 * The settings every encoding has (a task's `encoding` is these, its `name` and the entry's own,
 * encodings.ts). Every run file stores all of them.
 */
export const EncodingBaseSchema = z.object({
  /** Physics steps each gene is held for (thesis: 1, one gene per frame). */
  holdSteps: z.number().int().min(1).max(600),
  /**
   * 0: one gene per holdSteps for the whole episode (thesis). n > 0: the genome holds n genes that
   * repeat as a cycle of n * holdSteps steps (a gait), a far smaller search space.
   */
  cycleGenes: z.number().int().min(0).max(1000),
  /**
   * true: a part's torque acts across its joint (the parent receives the opposite torque), like a
   * muscle; the ragdoll cannot spin itself in the air. false: torques act on each part alone, as
   * in the thesis (Unity AddTorque).
   */
  torqueReaction: z.boolean(),
  /**
   * Strength multiplier. Torque encodings: torque limit per part = torqueScale * mass * g * length.
   * Motor encoding: joint motor limit = torqueScale * the joint's strength (model.ts maxTorque).
   */
  torqueScale: finite().min(0).max(100),
  /** force-torque only (stored with every encoding): horizontal force limit per part = forceScale * mass * g. */
  forceScale: finite().min(0).max(100),
  /** force-torque only (stored with every encoding): push-off limit per part = pushOffScale * mass * g. */
  pushOffScale: finite().min(0).max(100),
});
/** The shared settings of any encoding, with its name. */
export type EncodingBaseConfig = z.infer<typeof EncodingBaseSchema> & { name: string };

/** The 'gait' encoding's controller (see core/control/gait.ts); only that encoding has it. */
export const GaitSchema = z
  .object({
    /** Keyframes per half cycle (the genome's genes); the full cycle is 2 * genes * holdSteps steps. */
    genes: z.number().int().min(1).max(64),
    /** Physics steps between sensor reads and motor target updates. */
    feedbackSteps: z.number().int().min(1).max(60),
    /** Ankle reflex: target offset (rad) per unit of lean (pelvis offset from the feet / pelvis height). 0 = off. */
    ankleGain: finite().min(0).max(20),
    /** Hip reflex: target offset (rad) per unit of pelvis tilt (up vector x/z), both hips. */
    hipGain: finite().min(0).max(20),
    /** Swing-hip reflex: target offset (rad) per unit of lean, swing leg only. 0 = no stepping reflex. */
    stepGain: finite().min(0).max(20),
    /** Seconds of lean rate added to the lean (the reflexes' derivative term). */
    damping: finite().min(0).max(1),
  })
  .strict();
export type GaitConfig = z.infer<typeof GaitSchema>;

/**
 * Solver settings beyond the iteration count, for bodies whose light hands and feet take hard
 * impacts (tests/joint-integrity.test.ts). Absent: the engine's defaults and no armature, which
 * is what tasks made before this field simulated.
 */
export const SolverSchema = z
  .object({
    /** Rapier's numInternalPgsIterations: velocity iterations within each solver iteration. */
    pgsIterations: z.number().int().min(1).max(16),
    /** Rapier's normalizedPredictionDistance (m): contacts are solved this far before they touch. */
    predictionDistance: finite().min(0).max(1),
    /** Extra rotational inertia (kg·m², each axis) on each hand and foot, as a muscle's armature. */
    distalArmature: finite().min(0).max(1),
    /** Joint motor damping as seconds times the motor's stiffness (absent: sim/world.ts MOTOR_DAMPING). */
    motorDamping: finite().min(0).max(1).optional(),
    /**
     * Which of the ragdoll's own part pairs may collide (sim/world.ts selfContactGroups): 'all'
     * (absent: what tasks made before this field simulated) is every pair but jointed neighbours;
     * 'lowerLegs' only a shin or foot against the other leg's shin or foot (everything still meets
     * the ground), which skips the contacts a walk never makes (arms vs torso, thigh vs thigh).
     */
    selfContacts: z.enum(['all', 'lowerLegs']).optional(),
  })
  .strict();
export type SolverConfig = z.infer<typeof SolverSchema>;
