/**
 * Fitness terms "so far" for the selected ragdoll, computed on the main thread from its recorded
 * poses with the very same term functions and sampling schedule the simulator scores with
 * (core/fitness/terms.ts, core/body/pose.ts): the value each term would have if the episode ended at the
 * frame on screen.
 *
 * Display only. Foot contact is not in the recording, so it is estimated from the foot's height
 * here; the final values shown next to these come from the simulation itself.
 */
import { scoreTrace, type TermValues } from '../../core/fitness/terms.ts';
import { PART, PARTS } from '../../core/body/model.ts';
import { sampleBuffer, traceFromPoses, type SampleBuffer } from '../../core/body/pose.ts';
import type { TaskConfig } from '../../core/task.ts';

/**
 * A foot counts as touching below this height of its centre: 5 cm above flat rest, since a foot
 * landing on its heel or rolling onto its toes lifts its centre. On the shipped walker this
 * counts exactly the engine's 13 steps; 3 cm counted 9 and a quarter of the time in flight.
 */
export const FOOT_CONTACT_Y = PARTS[PART.footL].center[1] + 0.05;

export class LiveTerms {
  private readonly pool: SampleBuffer[] = [];
  private readonly initial = sampleBuffer();

  /** Terms and weighted fitness as of recorded frame `frame`; writes the terms into `out`. */
  compute(poses: Float32Array, frame: number, task: TaskConfig, out: TermValues): number {
    const { fitness, terms } = scoreTrace(
      traceFromPoses(poses, task, frame, FOOT_CONTACT_Y, this.pool, this.initial),
      task,
    );
    Object.assign(out, terms);
    return fitness;
  }
}
