/** The terms the gait lab measures: closeness to human walking, and effort. */
import { z } from 'zod';
import { effortScore, humanGaitScore, labOfTrace } from '../../gait/natural.ts';
import { finite } from '../../validate.ts';
import { defineTerm, weight } from '../term-entry.ts';

export const humanGaitTerm = defineTerm(
  z
    .object({
      term: z.literal('humanGait'),
      weight: weight(),
      /** Also the swing knee's peak within 50-70 degrees (a share more); absent: not counted, as before. */
      swingKnee: z.boolean().optional(),
      /** Also the trunk lean's 95th percentile within 12 degrees (a share more); absent: not counted. */
      trunkP95: z.boolean().optional(),
    })
    .strict(),
  {
    description:
      'closeness to human walking (the gait lab): hip, knee and ankle curves against the human means, trunk lean, speed, cadence, step length, double support, arm swing against the legs (optionally the swing knee peak and the trunk lean 95th percentile)',
    needs: () => ({ target: true, gaitTrace: true, gaitLab: true }),
    value: (t, trace) => humanGaitScore(labOfTrace(trace.gait), t),
  },
);

export const effortTerm = defineTerm(
  z
    .object({
      term: z.literal('effort'),
      weight: weight(),
      /** Mechanical cost of transport (positive joint work / (m g distance)) that earns nothing; none earns 1. */
      cotZero: finite().min(0.01).max(100).default(2),
    })
    .strict(),
  {
    description:
      'little effort: 1 - mechanical cost of transport (positive joint work of the motors / (m g distance)) / cotZero, over the steady gait cycles',
    needs: () => ({ target: true, gaitTrace: true, gaitLab: true }),
    value: (t, trace) => effortScore(labOfTrace(trace.gait), t.cotZero),
  },
);
