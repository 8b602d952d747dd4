/**
 * Records the gait trace (core/fitness/gait-report.ts) of an episode: head, pelvis, feet and
 * foot contacts per frame, a frame every GAIT_EVERY steps through the episode and the judging
 * second, and the posture the gait quality reads (core/body/posture.ts).
 */
import { PART, STANDING_HEAD_Y } from '../core/body/model.ts';
import { POSTURE_FRAME, writePosture } from '../core/body/posture.ts';
import {
  CONTACT_L,
  CONTACT_R,
  GAIT_EVERY,
  GAIT_FRAME,
  GF,
  targetDirection,
  UPRIGHT_FRACTION,
  type GaitTrace,
} from '../core/fitness/gait-report.ts';
import { groundHeight, type GroundModel } from '../core/scenario/ground.ts';
import type { TaskConfig } from '../core/task.ts';
import type { RagdollSim } from './engine.ts';

/** The parts writePosture reads (core/body/posture.ts), in its order. */
const POSTURE_PARTS = [PART.chest, PART.thighL, PART.shinL, PART.thighR, PART.shinR];

export class GaitRecorder {
  private readonly frames: Float64Array;
  private readonly contacts: Uint8Array;
  private readonly posture: Float64Array;
  private readonly quats = new Float64Array(20);
  private n = 0;
  private readonly low = UPRIGHT_FRACTION * STANDING_HEAD_Y;
  private readonly episodeFrames: number;
  private readonly dirX: number;
  private readonly dirZ: number;

  /** Room for an episode of `steps` steps and a judging second of `judgeSteps`. */
  constructor(
    private readonly task: TaskConfig,
    steps: number,
    judgeSteps: number,
    private readonly ground: GroundModel = { kind: 'flat' },
  ) {
    this.episodeFrames = Math.floor(steps / GAIT_EVERY) + 1;
    const total = Math.floor((steps + judgeSteps) / GAIT_EVERY) + 1;
    this.frames = new Float64Array(total * GAIT_FRAME);
    this.contacts = new Uint8Array(total);
    this.posture = new Float64Array(total * POSTURE_FRAME);
    const dir = targetDirection(task);
    this.dirX = dir.x;
    this.dirZ = dir.z;
  }

  /** Adds a frame; true when the head is below the upright line (a fall). */
  record(sim: RagdollSim): boolean {
    const b = sim.bodies,
      o = this.n * GAIT_FRAME,
      a = this.frames;
    const h = b[PART.head].translation(),
      p = b[PART.pelvis].translation(),
      l = b[PART.footL].translation(),
      r = b[PART.footR].translation();
    // The head's height above the ground under it (flat ground: its y exactly).
    a[o + GF.headY] = this.ground.kind === 'flat' ? h.y : h.y - groundHeight(this.ground, h.x, h.z);
    a[o + GF.pelvisX] = p.x;
    a[o + GF.pelvisZ] = p.z;
    a[o + GF.footLX] = l.x;
    a[o + GF.footLZ] = l.z;
    a[o + GF.footRX] = r.x;
    a[o + GF.footRZ] = r.z;
    this.contacts[this.n] =
      (sim.touchesGround(PART.footL) ? CONTACT_L : 0) | (sim.touchesGround(PART.footR) ? CONTACT_R : 0);
    const q = this.quats;
    for (let k = 0; k < POSTURE_PARTS.length; k++) {
      const r = b[POSTURE_PARTS[k]].rotation();
      q[k * 4] = r.x;
      q[k * 4 + 1] = r.y;
      q[k * 4 + 2] = r.z;
      q[k * 4 + 3] = r.w;
    }
    writePosture(q, this.dirX, this.dirZ, this.posture, this.n * POSTURE_FRAME);
    this.n++;
    return a[o + GF.headY] < this.low;
  }

  trace(): GaitTrace {
    return {
      stepHz: this.task.stepHz,
      every: GAIT_EVERY,
      episodeFrames: this.episodeFrames,
      frames: this.frames.subarray(0, this.n * GAIT_FRAME),
      contacts: this.contacts.subarray(0, this.n),
      dirX: this.dirX,
      dirZ: this.dirZ,
      posture: this.posture.subarray(0, this.n * POSTURE_FRAME),
    };
  }
}
