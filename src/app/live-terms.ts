/**
 * Fitness terms "so far" for the selected ragdoll, computed on the main thread from its recorded
 * poses with the very same term functions the simulator scores with (core/fitness.ts): the
 * value each term would have if the episode ended at the frame on screen.
 *
 * Display only. Foot contact is not in the recording, so it is estimated from the foot's height
 * here; the final values shown next to these come from the simulation itself.
 */
import { scoreTrace, type Sample, type TermValues } from '../core/fitness.ts';
import { PART, PARTS } from '../core/model.ts';
import type { TaskConfig } from '../core/task.ts';
import { FRAME_FLOATS, POSE_STRIDE, frameCount } from './pose-frames.ts';

const FOOT_CONTACT_Y = PARTS[PART.footL].center[1] + 0.03;

type MutableSample = { step: number; pelvis: number[]; head: number[]; footL: number[]; footR: number[]; contactL: boolean; contactR: boolean };

function blank(): MutableSample {
  return { step: 0, pelvis: [0, 0, 0], head: [0, 0, 0], footL: [0, 0, 0], footR: [0, 0, 0], contactL: false, contactR: false };
}

function fill(s: MutableSample, poses: Float32Array, frame: number): void {
  const at = (part: number, v: number[]) => {
    const o = frame * FRAME_FLOATS + part * POSE_STRIDE;
    v[0] = poses[o]; v[1] = poses[o + 1]; v[2] = poses[o + 2];
  };
  s.step = frame;
  at(PART.pelvis, s.pelvis); at(PART.head, s.head); at(PART.footL, s.footL); at(PART.footR, s.footR);
  s.contactL = s.footL[1] < FOOT_CONTACT_Y;
  s.contactR = s.footR[1] < FOOT_CONTACT_Y;
}

export class LiveTerms {
  private pool: MutableSample[] = [];
  private readonly initial = blank();
  private readonly view: Sample[] = [];

  /** Terms and weighted fitness as of recorded frame `frame`; writes the terms into `out`. */
  compute(poses: Float32Array, frame: number, task: TaskConfig, out: TermValues): number {
    const every = Math.max(1, Math.round(task.sampleSeconds * task.stepHz));
    const last = Math.max(0, Math.min(frame, frameCount(poses) - 1));
    fill(this.initial, poses, 0);
    let n = 0;
    for (let f = every; f <= last; f += every) this.sampleAt(n++, poses, f);
    // The frame on screen counts as the final sample, like the episode's last step does.
    if (last % every !== 0 || last === 0) this.sampleAt(n++, poses, last);
    this.view.length = n;
    const { fitness, terms } = scoreTrace({ initial: this.initial as unknown as Sample, samples: this.view }, task);
    Object.assign(out, terms);
    return fitness;
  }

  private sampleAt(i: number, poses: Float32Array, frame: number): void {
    if (i >= this.pool.length) this.pool.push(blank());
    fill(this.pool[i], poses, frame);
    this.view[i] = this.pool[i] as unknown as Sample;
  }
}
