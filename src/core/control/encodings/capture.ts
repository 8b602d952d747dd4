import { PART_COUNT } from '../../body/model.ts';
import { finite } from '../../validate.ts';
import { CAPTURE_PARAM_COUNT, captureGenome } from '../capture-params.ts';
import { CAPTURE_WALK_PARAM_COUNT } from '../capture-walk-params.ts';
import { CAPTURE_RECOVER_PARAM_COUNT } from '../capture-recover-params.ts';
import { CAPTURE_SHIFT_PARAM_COUNT } from '../capture-shift-params.ts';
import { CaptureController, type CaptureSettings } from '../capture.ts';
import type { ControlTask } from '../controller.ts';
import type { SolverConfig } from '../schema.ts';
import { defineEncoding } from './encoding.ts';
import type { Rng } from '../../util/rng.ts';
import { MOTOR_SOLVER, MOTOR_SOLVER_ITERATIONS } from './solvers.ts';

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

/** The capture encodings' initial genomes lie within this of their centre (capture: the nominal, all-zero controller). */
const CAPTURE_INIT = 0.25;

/** Both encodings' settings: where it stands and how fast it walks. */
const SETTINGS = {
  /** Metres from the final flag within which it stands; absent or 0: it walks on while targetSpeed > 0. */
  standRadius: finite().min(0).max(1000).optional(),
  /** The walking speed (m/s) it steps toward the flag at; absent or 0: it stands and steps only to recover. */
  targetSpeed: finite().min(0).max(3).optional(),
  /**
   * Metres from the final flag beyond which a stand walks back to it, once it has stood there
   * (at least standRadius); absent: it walks back whenever it lies beyond standRadius, mid-recovery
   * too (a push carries the pelvis out of the stand radius and the walk back starts before the
   * recovery steps have stood it again). With it the recovery finishes first, and a finished stand
   * within resumeRadius stays where it stands.
   */
  resumeRadius: finite().min(0).max(1000).optional(),
  /**
   * How far apart fore and aft (m) the feet may stand for a recovery to end in standing; absent:
   * 0.15. Smaller: a stand ends staggered less, with a closing step first (a stand on staggered
   * feet, its weight on the front one, cannot lift that foot for the next push's step).
   */
  standStagger: finite().min(0).max(1).optional(),
  /**
   * Fore-aft stagger (m) of the feet beyond which a recovery that leaves them ahead or behind
   * steps first with the foot farther from the centre of mass (pushed forward: the rear one, the
   * front one carrying the body); absent: the leg the body leans away from sideways, as before.
   */
  unloadedStep: finite().min(0).max(1).optional(),
  /**
   * Metres from the final flag within which, once it has stood there, the walk back keeps its
   * heading and steps toward the flag (sideways or backward, the wanted velocity pointing at it);
   * absent: the heading turns toward the flag at 1 rad/s while it walks forward, and a flag behind
   * it nearer than that turning circle (0.5 m at 0.5 m/s) is circled.
   */
  walkBack: finite().min(0).max(10).optional(),
};

/** The capture family's settings, for the encodings over the same controller (gait-style.ts). */
export const CAPTURE_SETTINGS = SETTINGS;

/**
 * What the two capture encodings share: one gene of `count` parameters (those beyond a whole
 * number per part are the gene's header), drawn within CAPTURE_INIT of `centre` (null: of 0),
 * the capture solver, the capture controller.
 */
function captureSpec(description: string, count: number, centre: Float32Array | null) {
  const partSize = Math.floor(count / PART_COUNT),
    header = count - partSize * PART_COUNT;
  const draw = (rng: Rng, i: number) =>
    centre ? centre[i] + rng.range(-CAPTURE_INIT, CAPTURE_INIT) : rng.range(-CAPTURE_INIT, CAPTURE_INIT);
  return {
    description,
    headerSize: header,
    partSize,
    usesForces: false,
    usesMotors: true,
    randomGene(rng: Rng, genome: Float32Array, gene: number) {
      for (let i = 0; i < count; i++) genome[gene * count + i] = draw(rng, i);
    },
    randomPart(rng: Rng, genome: Float32Array, gene: number, part: number) {
      const at = header + part * partSize;
      for (let i = 0; i < partSize; i++) genome[gene * count + at + i] = draw(rng, at + i);
    },
    solverIterations: MOTOR_SOLVER_ITERATIONS,
    solver: CAPTURE_SOLVER,
    ga: { elitism: 4, mutation: { kind: 'gaussian', rate: 1, sigma: 0.08 } },
    steerable: true,
    genes: () => 1,
    controller: (genome: Float32Array, task: ControlTask<CaptureSettings>) => new CaptureController(genome, task),
  };
}

/**
 * Capture-point standing and stepping (core/control/capture.ts): one gene of CAPTURE_PARAM_COUNT
 * normalised parameters (capture-params.ts). The all-zero genome is the hand-set controller, which
 * stands and recovers by construction; random genomes are drawn around it.
 */
export const capture = defineEncoding(
  'capture',
  SETTINGS,
  captureSpec(
    'capture-point controller: ankle and hip strategy standing, recovery and walking steps placed from the capture point (closed loop)',
    CAPTURE_PARAM_COUNT,
    null,
  ),
);

/** A longer layout's centre: the shorter one's, then its added genes at their nominal (0). */
function extended(centre: Float32Array, count: number): Float32Array {
  const c = new Float32Array(count);
  c.set(centre);
  return c;
}

/** The capture-walk genome: the capture genes, then the walking genes (capture-walk-params.ts). */
const WALK_COUNT = CAPTURE_PARAM_COUNT + CAPTURE_WALK_PARAM_COUNT;

/**
 * Where its random genomes are drawn around (within CAPTURE_INIT): the nominal controller with the
 * pelvis held upright while walking (torsoLean 0, walkLean 0.02 rad per m/s instead of 0.02 and
 * 0.08). Leaning into the walk spends the hip's 0.5 rad of extension: after a push from behind the
 * stance hip reached its limit and the trailing leg pulled the pelvis into a dive (pushed 250 N at
 * 6 s from 8 directions while walking: up in 2 of 8 leaning, 4 upright; docs/walking.md).
 */
const WALK_CENTRE = extended(captureGenome({ torsoLean: 0, walkLean: 0.02 }), WALK_COUNT);

/**
 * The capture controller with its walking genes (core/control/capture-walk-params.ts): the same
 * controller and settings as `capture`, one gene of its 25 parameters followed by the walking
 * ones (speed ramp, stance ankle speed regulation, push-off, heel strike, swing knee flexion,
 * step timing that hurries when the capture point runs away, a swing foot that lands at once
 * when pushed toward the stance side, touchdown gating). The `capture` encoding's files are not
 * this layout and keep their behaviour; all zero is again the hand-set controller.
 */
export const captureWalk = defineEncoding(
  'capture-walk',
  SETTINGS,
  captureSpec(
    'capture-point controller with walking genes: speed ramp, stance ankle on speed, push-off, heel strike, swing knee, step timing and landing from the capture point (closed loop)',
    WALK_COUNT,
    WALK_CENTRE,
  ),
);

/** The capture-recover genome: the capture-walk genes, then the recovery genes (capture-recover-params.ts). */
const RECOVER_COUNT = WALK_COUNT + CAPTURE_RECOVER_PARAM_COUNT;
const RECOVER_CENTRE = extended(WALK_CENTRE, RECOVER_COUNT);

/**
 * capture-walk with the recovery genes (core/control/capture-recover-params.ts): a crossing step
 * when a push carries the capture point past the stance foot's outer edge, and a stance knee
 * that yields while a late swing foot is still in the air. capture-walk's files are not this
 * layout and keep their behaviour.
 */
export const captureRecover = defineEncoding(
  'capture-recover',
  SETTINGS,
  captureSpec(
    'capture-walk with recovery genes: a crossing step when pushed toward the stance side, a stance knee that yields for a late swing foot (closed loop)',
    RECOVER_COUNT,
    RECOVER_CENTRE,
  ),
);

/** The capture-shift genome: the capture-recover genes, then the weight-shift genes (capture-shift-params.ts). */
const SHIFT_COUNT = RECOVER_COUNT + CAPTURE_SHIFT_PARAM_COUNT;
const SHIFT_CENTRE = extended(RECOVER_CENTRE, SHIFT_COUNT);

/**
 * capture-recover with the weight-shift genes (core/control/capture-shift-params.ts): a step's
 * leg lifts only once its load has moved off it (the capture point near the stance foot), the
 * other leg stepping instead if the stance foot unloads first, and the walking step placed on the
 * speed shortfall. capture-recover's files are not this layout and keep their behaviour.
 */
export const captureShift = defineEncoding(
  'capture-shift',
  SETTINGS,
  captureSpec(
    'capture-recover with weight shift: a loaded swing foot lifts only once the capture point moves off it, steps placed on the speed shortfall (closed loop)',
    SHIFT_COUNT,
    SHIFT_CENTRE,
  ),
);
