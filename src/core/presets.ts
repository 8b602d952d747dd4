import type { TaskConfig } from './task-schema.ts';
import type { DeepPartial } from './util/deep-merge.ts';
import { resolvePushes } from './scenario/pushes.ts';

/**
 * The task presets, each one entry that owns everything about itself: a line saying what it asks
 * for (the page's picker and the CLI's help; its numbers read from the resolved task), its task
 * overrides (applied on top of defaultTask()) and its search settings (applied on top of the GA's
 * and the encoding's defaults by resolveRunConfig, which validates them: a misspelt setting is a
 * ConfigError naming the field). Adding a preset is adding an entry here, plus its golden vectors
 * (DEVELOPERS.md).
 */
export interface TaskPreset {
  readonly description: (task: TaskConfig) => string;
  readonly task: DeepPartial<TaskConfig>;
  /** Overrides of the run's GA settings (search/config.ts GaConfig), where the run sets none. */
  readonly ga?: Readonly<Record<string, unknown>>;
}

const ahead = (t: TaskConfig) => `${Math.hypot(t.target.x - t.start.x, t.target.z - t.start.z)} m ahead`;

/**
 * Where walk-natural starts, on the capture-human encoding: the capture-natural version's seed-3
 * best (docs/gait-lab-runs/walk-natural-style-seed3.json, examples/walk-natural-style.json) with the
 * second style block's push-off through toe-off (toeOff 0.4 toward -0.3 rad relative to the shin,
 * released over 0.2 of the step) and extra swing knee bend (0.15 rad peaking at phase 0.3): 0.861
 * on this preset against 0.859 unstyled; judged 30 s flat, swing knee peak 54 degrees against 49,
 * double support 32 % against 26 (docs/gait-lab.md).
 */
const HUMAN_START_GENOME =
  '8FVbP6youT5YJ5m+U/Q8PWwphj6Ju/O+aepYvpsUo71vbKM9uAG5vl5Hx77M9Ve+32AeP6cXv75dVG0+VUhXPiNbLj6TRqk+lRzcPu8SfD2ZF2O/ZGY7vdsFtT68+lQ9Zf+1vMmDWj7QtH4+/ZlZPjBapT7aR+O7FDx8PpLVvz4GK8o+K3kcPis66r49O9W+gaXTPlST6b0y/rw8jBGjPT8phz5LWnQ9OMS8PtSptj7NzMw+JUkSvgAAAAAAAIC+mpkZPs3MTL4=';

/** How many of a task's pushes start within its episode (the preset lines' count). */
const pushesWithin = (t: TaskConfig) => resolvePushes(t.pushes).filter((p) => p.at < t.episodeSeconds).length;

/** The capture controller's nominal genome (its 25 parameters all 0: the hand-set controller). */
const NOMINAL_CAPTURE_GENOME = 'A'.repeat(134) + '==';

export const PRESETS: Readonly<Record<string, TaskPreset>> = {
  // Walk to the target zone and stay there, pushed, on the capture controller
  // (core/control/capture.ts), which stands by construction and steps when the capture point
  // leaves its feet: it walks at 0.5 m/s, stands once within 0.2 m of the flag (the distance the
  // reach term's 0.95 allows, 4 m ahead), and the reach term counts only what is still there, on
  // its feet, a second after the episode; episodes end at a fall. 40 s, pushed while it stands: it
  // arrives at about 8-10 s, then eight 150 N x 0.2 s pelvis pushes from directions 45 degrees
  // apart, 2.3-4.1 s apart from 14.5 s to 36.5 s (push seed 9841, picked for that spacing and
  // for directions 20-25 degrees from the judge's eight). Scored unpushed over 20 s, the bests
  // stood 60 s on 6 of 7 seeds but took 7 of 8 pushes while standing on 3 (docs/walking.md). The
  // pushes are the task's own, not scenarios of another length, so every encoding's reach stays
  // a valid run: the thesis's version is --encoding torque with a plain reach term (docs/tasks.md).
  // The stand settings (resumeRadius, unloadedStep) are not set: retrained with them, 2 of 10
  // seeds took 7 of 8 pushes while standing, against 5 of 9 without (docs/walking.md).
  reach: {
    description: (t) =>
      `the capture controller walks to the target zone ${ahead(t)} at ${t.encoding.targetSpeed} m/s and stands there to the end of the ${t.episodeSeconds} s episode, pushed ${pushesWithin(t)} times, judged a second after it; an episode ends at a fall`,
    task: {
      preset: 'reach',
      episodeSeconds: 40,
      encoding: { name: 'capture', standRadius: 0.2, targetSpeed: 0.5 },
      endOnFall: true,
      fitness: { terms: [{ term: 'reach', weight: 1, mode: 'end', upright: true }] },
      pushes: { seed: 9841, count: 8, newtons: 150, seconds: 0.2, parts: ['pelvis'], from: 12, to: 38, even: true },
    },
    // Around the controller's nominal genome, which already walks there and stands: 16 x 15 (a
    // candidate's 40 s is twice the unpushed version's 20 s; about as many simulated seconds as
    // its 32 x 20). examples/reach-capture.json keeps the unpushed 20 s task.
    ga: { population: 16, generations: 15, init: { genome: NOMINAL_CAPTURE_GENOME, spread: 0.25 } },
  },
  stand: {
    description: () => 'keep the head high (thesis walking v1)',
    task: { preset: 'stand', fitness: { terms: [{ term: 'headHeight', weight: 1 }] } },
  },
  // The thesis's refined walking function on a controller that balances: the closed-loop gait
  // encoding with the ankle reflex (as stand-balance). The balance encoding, evolved on this
  // term alone, stayed near 0.35 (it has to learn to walk before it can stand).
  'walk-thesis': {
    description: () => "the thesis's refined walking function",
    task: {
      preset: 'walk-thesis',
      encoding: {
        name: 'gait',
        gait: { genes: 4, feedbackSteps: 2, ankleGain: 4, hipGain: 0, stepGain: 0, damping: 0.1 },
      },
      fitness: { terms: [{ term: 'thesisWalk', weight: 1 }] },
    },
  },
  // Walking, judged strictly (core/fitness/gait-report.ts): the balance controller, scored by the
  // gaitWalk term (progress before any fall, credited per alternating step), and episodes end at
  // a fall. The target lies far ahead so the heading control never turns back within 11 s.
  walk: {
    description: (t) =>
      `the balance controller walks toward a target ${ahead(t)}, judged strictly: alternating steps, upright through an extra second; an episode ends at a fall`,
    task: {
      preset: 'walk',
      target: { x: 10, z: 0, radius: 0.5 },
      encoding: { name: 'balance' },
      endOnFall: true,
      fitness: { terms: [{ term: 'gaitWalk', weight: 1, distance: 5, steps: 10 }] },
    },
    // Sized to finish within 30 minutes on 2 cores, and to stop as soon as a walker meets every
    // target (gaitWalk = 1 only then).
    ga: { population: 32, generations: 200, stop: { targetFitness: 1 } },
  },
  // Walking that goes on (Wang, Fleet, Hertzmann 2009: one controller scored over perturbed
  // episodes): the capture controller with its walking and recovery genes (capture-recover: foot
  // placement and step timing from the capture point, push-off, heel strike, swing knee, a crossing
  // step, a stance knee that yields for a late swing foot) asked for 1.3 m/s, scored by robustWalk
  // (full progress at 1.2 m/s) over four scenarios, the mean of their values: 30 s on flat ground
  // with eight 250 N pushes to the pelvis from directions 45 degrees apart (a random draw of eight
  // left whole sides untrained: the bests fell to the diagonals), the same with other times and
  // directions (with one pushed episode a best took all eight of its pushes and 3 of 10 unseen
  // sets: it learnt the episode, not the pushes), 20 s up a 5 degree slope, 20 s over
  // 3 cm bumps. A candidate that scores below 0.25 on the first is not tried on the others. The
  // target lies 100 m ahead: never reached. (Before: the balance controller at 1.0 m/s from
  // examples/walker.json's best, examples/robust-walker.json.)
  'robust-walk': {
    description: (t) =>
      `the capture controller walks on, ${t.episodeSeconds} s at ${t.encoding.targetSpeed} m/s, pushed, uphill and over bumps (${t.scenarios?.length ?? 1} scenarios), torso upright`,
    task: {
      preset: 'robust-walk',
      episodeSeconds: 30,
      target: { x: 100, z: 0, radius: 0.5 },
      encoding: { name: 'capture-recover', targetSpeed: 1.3 },
      endOnFall: true,
      fitness: { terms: [{ term: 'robustWalk', weight: 1, speed: 1.2, torsoDegrees: 10 }] },
      scenarios: [
        {
          name: 'pushed',
          pushes: { seed: 1, count: 8, newtons: 250, seconds: 0.2, parts: ['pelvis'], from: 2, to: 28, even: true },
        },
        {
          name: 'pushed again',
          pushes: { seed: 2, count: 8, newtons: 250, seconds: 0.2, parts: ['pelvis'], from: 2, to: 28, even: true },
        },
        { name: 'uphill', episodeSeconds: 20, ground: { kind: 'slope', degrees: 5 } },
        { name: 'bumps', episodeSeconds: 20, ground: { kind: 'bumps', amplitude: 0.03, wavelength: 0.8, seed: 1 } },
      ],
      aggregate: 'mean',
      scenarioGate: 0.25,
    },
    // Up to 100 simulated seconds per candidate, 16 a generation, from random genomes: the
    // encoding draws them within 0.25 of its nominal controller, which walks by construction
    // (no shipped genome). Sized for 45 minutes on 2 shared cores.
    ga: { population: 16, generations: 24, stop: { targetFitness: 0.97 } },
  },
  // A course of flags: 3 m ahead, then 45 degrees left, 45 degrees left again, then 135 degrees
  // right to the last flag, where it stands (standRadius) until the episode's end and a second
  // after. The capture controller's nominal genome walks it at 0.8 m/s in about 24 s; 58 s, pushed
  // while it stands there: eight 150 N x 0.2 s pelvis pushes from directions 45 degrees apart,
  // 2.1-4.5 s apart from 31.2 s to 54.3 s (push seed 422, picked for that spacing and for
  // directions 21-24 degrees from the judge's eight). Unpushed (40 s, 32 x 30) its bests took 7 of
  // 8 pushes while standing at the last flag on 1 seed of 3 (docs/walking.md).
  course: {
    description: (t) =>
      `the capture controller walks through ${t.waypoints?.length ?? 0} flags with turns of 45-135 degrees, to the last, and stands there, pushed ${pushesWithin(t)} times`,
    task: {
      preset: 'course',
      episodeSeconds: 58,
      target: { x: 7.5, z: 2.5, radius: 0.5 },
      waypoints: [
        { x: 3, z: 0, radius: 0.6 },
        { x: 5, z: 2, radius: 0.6 },
        { x: 5, z: 5, radius: 0.6 },
      ],
      encoding: { name: 'capture', standRadius: 0.3, targetSpeed: 0.8 },
      endOnFall: true,
      fitness: { terms: [{ term: 'course', weight: 1 }] },
      pushes: { seed: 422, count: 8, newtons: 150, seconds: 0.2, parts: ['pelvis'], from: 30, to: 56, even: true },
    },
    // 16 x 10 (the capture controller's random genomes lie within 0.25 of its nominal, which walks
    // the course): about 7,000 simulated seconds a run, a fifth of the unpushed 32 x 30's.
    ga: { population: 16, generations: 10 },
  },
  // Standing that lasts, on the capture controller (core/control/capture.ts), which stands by
  // construction and steps when the capture point leaves the feet: scored by head height over
  // 30 s unpushed and 30 s with four 150 N pushes from evenly spread directions, the mean of the
  // two; episodes end at a fall. A stand that lasts a second past the episode earns no more than
  // one that falls then: the score is the whole episode's mean. examples/stand-still.json is the
  // balance encoding's version of the same (it falls within 11-15 s).
  // Walking that looks human (the gait lab, core/gait): the strict rules of robustWalk (progress
  // before any fall credited per alternating step, steps, upright through the judging second,
  // torso within 8 degrees) at 1.1 m/s, plus closeness to human walking (humanGait: hip, knee and
  // ankle curves against the human means, trunk, speed, cadence, step length, double support, arm
  // swing, swing knee peak, the trunk's 95th percentile) and little effort (effort: the motors'
  // mechanical cost of transport), as Wang, Fleet and Hertzmann (2009) made optimised SIMBICON
  // gaits natural. 10 s on flat ground; episodes end at a fall. From a walker that already walks
  // 30 s (the capture-natural version's best, below).
  'walk-natural': {
    description: (t) =>
      `the capture controller walks ${t.episodeSeconds} s at ${t.encoding.targetSpeed} m/s like a person: strict gait rules, joint curves near human ones, little effort`,
    task: {
      preset: 'walk-natural',
      episodeSeconds: 10,
      target: { x: 100, z: 0, radius: 0.5 },
      // The controller overshoots its wanted speed: on capture-walk at 1.3 its bests walked 1.47-1.51 m/s,
      // at 1.1 1.41-1.45; on capture-natural at 1.1 1.49-1.62, at 1.0 1.51-1.59 (longer steps).
      encoding: { name: 'capture-human', targetSpeed: 1.0 },
      endOnFall: true,
      fitness: {
        terms: [
          // 1.1 m/s over the 10 s from standing, not 1.3: 13 m in 10 s took a steady 1.5-1.6 m/s,
          // past the human 1.2-1.5 that humanGait asks for.
          { term: 'robustWalk', weight: 2, speed: 1.1, torsoDegrees: 8 },
          // x 4, not 2: at 2 the bests kept the start's cadence (133-135 /min) and crouch. The swing
          // knee peak and the trunk's 95th percentile count too: nothing else asked for them.
          { term: 'humanGait', weight: 4, swingKnee: true, trunkP95: true },
          // cotZero 1, not 2: the capture walker starts near 0.5, where 2 left the term little slope.
          { term: 'effort', weight: 1, cotZero: 1 },
        ],
      },
    },
    // On the capture-human encoding: capture-walk (push-off, heel strike, swing knee) with the
    // gait-style layer over it (arm swing, elbow, swing knee extension, ankles relative to the
    // shin, trunk servo; then a push-off relative to the shin through toe-off and a shaped swing
    // knee bend; core/control/gait-style.ts). 16 x 24 around the capture-natural version's seed-3
    // best with the second block set by hand, in small steps (spread and mutation sigma 0.04):
    // about 380 episodes of up to 11 s, 2-13 minutes on 2 shared cores.
    ga: {
      population: 16,
      generations: 24,
      mutation: { kind: 'gaussian', rate: 1, sigma: 0.04 },
      init: { genome: HUMAN_START_GENOME, spread: 0.04 },
    },
  },
  'stand-still': {
    description: (t) =>
      `the capture controller stands in place ${t.episodeSeconds} s, unpushed and pushed (${t.scenarios?.length ?? 1} scenarios), head high`,
    task: {
      preset: 'stand-still',
      episodeSeconds: 30,
      encoding: { name: 'capture', standRadius: 1000 },
      endOnFall: true,
      fitness: { terms: [{ term: 'headHeight', weight: 1 }] },
      scenarios: [
        { name: 'still' },
        {
          name: 'pushed',
          pushes: { seed: 1, count: 4, newtons: 150, seconds: 0.2, parts: ['pelvis'], from: 3, to: 27, even: true },
        },
      ],
      aggregate: 'mean',
    },
    ga: { population: 16, generations: 10 },
  },
  // The thesis's walking v1 (head height) with the closed-loop gait encoding: ankle reflexes
  // against the lean over the feet, 4 mirrored keyframes. Reaches ~0.99 within a few
  // generations where open-loop encodings fall.
  'stand-balance': {
    description: () => "the thesis's walking v1 (head height) with the closed-loop gait encoding: ankle reflexes",
    task: {
      preset: 'stand-balance',
      encoding: {
        name: 'gait',
        gait: { genes: 4, feedbackSteps: 2, ankleGain: 4, hipGain: 0, stepGain: 0, damping: 0.1 },
      },
      fitness: { terms: [{ term: 'headHeight', weight: 1 }] },
    },
  },
};
export const PRESET_NAMES = Object.keys(PRESETS);
