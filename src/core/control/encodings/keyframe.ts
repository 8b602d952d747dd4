/** The thesis's open-loop encodings (torque, force-torque) and joint motor keyframes: a gene per holdSteps, decoded to actions. */
import { PART_COUNT } from '../../body/model.ts';
import type { Rng } from '../../util/rng.ts';
import type { ActionFrame, Controller } from '../controller.ts';
import { geneToAngle } from '../gait.ts';
import { defineEncoding, openLoopGeneAt, openLoopGeneCount, type Encoding, type EncodingTask } from './encoding.ts';
import { MOTOR_SOLVER, MOTOR_SOLVER_ITERATIONS, TORQUE_SOLVER, TORQUE_SOLVER_ITERATIONS } from './solvers.ts';
import { partStrengths, type PartStrengths } from './strengths.ts';

/** An open-loop encoding's gene -> actions (the thesis's representations). */
type Decode = (genome: Float32Array, gene: number, strength: PartStrengths, out: ActionFrame) => void;

/**
 * An open-loop encoding as a controller: every physics step it looks up the gene that drives
 * it and decodes that gene when it differs from the last one; sensors are never read. After
 * the genome's last gene (the judging second after an episode) the last gene holds.
 */
export function keyframeController(decode: Decode, genome: Float32Array, task: EncodingTask): Controller {
  const strength = partStrengths(task.encoding);
  const last = openLoopGeneCount(task) - 1;
  let gene = -1;
  return {
    period: 1,
    closedLoop: false,
    control(s, out) {
      const g = Math.min(openLoopGeneAt(task, s.step), last);
      if (g === gene) return false;
      decode(genome, g, strength, out);
      gene = g;
      return true;
    },
  };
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
export const torque = defineEncoding(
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
export const forceTorque = defineEncoding(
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
export const motor = defineEncoding(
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
