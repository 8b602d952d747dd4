/**
 * The gait lab's figures as data: what `npm run judge -- --gait-lab` prints as the judge
 * document's `gaitLab` section (core/judge/report.ts) and what the page's Gait panel draws.
 * Pure zod, no engine. Angles in degrees, lengths in metres, times in seconds, shares in [0, 1].
 *
 * Curves are over the gait cycle: one foot's heel strike (0 %) to its next heel strike (100 %),
 * sampled at CYCLE_POINTS evenly spaced points (0, 2, ..., 100 %). Both sides' cycles are
 * pooled (each normalised from its own foot's heel strike), and only the steady cycles count
 * (docs/gait-lab.md says which). Sign conventions (core/gait/angles.ts, as the normative data):
 * hip flexion +, knee flexion +, ankle dorsiflexion +, pelvis tilt anterior +, pelvis obliquity
 * up on the cycle's side +, trunk lean forward +, shoulder flexion (arm forward) +.
 */
import { z } from 'zod';

/** Points per cycle curve: every 2 % from 0 to 100 %. */
export const CYCLE_POINTS = 51;

/** The curves the lab measures, in the order it lists them. */
export const GAIT_CURVES = ['hip', 'knee', 'ankle', 'pelvisTilt', 'pelvisObliquity', 'trunkLean', 'shoulder'] as const;
export type GaitCurveName = (typeof GAIT_CURVES)[number];

const num = z.number();
const nonNeg = z.number().min(0);
const share = z.number().min(0).max(1);
const curve = z.array(num).length(CYCLE_POINTS);

/** One angle over the cycle: its mean and spread over the steady cycles, and against the human norm. */
export const GaitLabCurveSchema = z
  .object({
    name: z.enum(GAIT_CURVES),
    /** Mean over the steady cycles at each point (degrees). */
    mean: curve,
    /** Standard deviation over the steady cycles at each point (degrees). */
    sd: curve,
    /** Smallest and largest of the mean curve, and their difference (degrees). */
    min: num,
    max: num,
    range: nonNeg,
    /** RMS over the cycle of (mean - the human normative mean) (degrees); null without a norm. */
    rmsFromNorm: nonNeg.nullable(),
    /** Share of the cycle's points where the mean lies within the human band (mean ± 1 SD); null without a norm. */
    withinBand: share.nullable(),
  })
  .strict();

/** A foot event: heel strike (touchdown) or toe-off (lift-off), when and which foot. */
export const GaitLabEventSchema = z
  .object({
    kind: z.enum(['heelStrike', 'toeOff']),
    foot: z.enum(['left', 'right']),
    seconds: nonNeg,
  })
  .strict();

/** Mechanical cost of transport: positive joint work / (m g distance). */
export const GaitLabEffortSchema = z
  .object({
    /**
     * Where the joint torques came from: 'pd' derived per frame from the PD law of the joint
     * motors with their gains and the recorded motor targets; null when the recording has no
     * targets (a torque encoding, or a recording without them): no effort figures then.
     */
    torques: z.enum(['pd']).nullable(),
    /** Sum over joints and frames of the positive part of torque x joint angular velocity x dt (J). */
    positiveWork: nonNeg.nullable(),
    /** Body mass (kg) and distance along the walking direction over the analysed window (m). */
    mass: nonNeg,
    distance: num,
    /** positiveWork / (mass * g * distance); null without torques or without progress. */
    costOfTransport: nonNeg.nullable(),
    /** Mean positive mechanical power over the window (W); null without torques. */
    meanPower: nonNeg.nullable(),
  })
  .strict();

export const GaitLabSchema = z
  .object({
    /** The analysed window: from its first steady heel strike to its last (s), and whether it ended at a fall. */
    window: z.object({ from: nonNeg, to: nonNeg, fell: z.boolean() }).strict(),
    /** Cycles found (heel strike to heel strike of one foot, both feet) and the steady ones averaged. */
    cycles: z.number().int().min(0),
    steadyCycles: z.number().int().min(0),
    /** Speed along the walking direction over the window (m/s). */
    speed: num,
    /** Steps (heel strikes of either foot) per minute. */
    cadence: nonNeg,
    /** Mean step length along the walking direction (m), and over leg length (hip height standing). */
    stepLength: num,
    stepLengthOverLeg: num,
    legLength: nonNeg,
    /** Mean stride (one foot's cycle) duration (s). */
    strideSeconds: nonNeg,
    /** Shares of the cycle: the foot on the ground (stance), off it (swing), both feet on it (double support). */
    stanceShare: share,
    swingShare: share,
    doubleSupportShare: share,
    /** Mean over swings of the foot's highest lift above the ground (m, its sole). */
    footClearance: nonNeg,
    /** Swing knee's peak flexion on the mean curve (degrees). */
    swingKneePeak: num,
    /** Chest from vertical over the window (degrees, unsigned): median and 95th percentile. */
    trunkLeanMedian: nonNeg,
    trunkLeanP95: nonNeg,
    /** Shoulder swing peak to peak on the mean curve (degrees) and its correlation with the same-side hip over the cycle. */
    shoulderSwing: nonNeg,
    shoulderHipCorrelation: num.nullable(),
    effort: GaitLabEffortSchema,
    curves: z.array(GaitLabCurveSchema),
    events: z.array(GaitLabEventSchema),
    /** The normative data the curves are compared against (core/gait/norms.ts): its name and source. */
    norms: z.object({ name: z.string(), source: z.string() }).strict(),
  })
  .strict();

export type GaitLab = z.infer<typeof GaitLabSchema>;
export type GaitLabCurve = z.infer<typeof GaitLabCurveSchema>;
export type GaitLabEvent = z.infer<typeof GaitLabEventSchema>;
export type GaitLabEffort = z.infer<typeof GaitLabEffortSchema>;
