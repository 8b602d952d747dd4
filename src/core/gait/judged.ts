/**
 * The gait lab of a judged candidate: its run's task as the judge's flat episode (30 s on flat
 * ground, the target far ahead, ending at a fall: core/scenario/judging.ts), recorded once,
 * analysed by gaitLab. For `npm run judge -- --gait-lab` (the judge document's gaitLab section)
 * and the bench rows. Engine-free: the simulator is passed in.
 */
import { partStrengths } from '../control/encodings.ts';
import { targetDirection } from '../fitness/gait-report.ts';
import { judgeTask } from '../scenario/judging.ts';
import type { TaskConfig } from '../task.ts';
import { gaitLab } from './lab.ts';
import type { GaitLab } from './lab-schema.ts';

/** Seconds of the judged flat episode. */
export const LAB_SECONDS = 30;

/** A recording as evaluate(task, genome, { record: true }) makes it (the motor fields when it records them). */
export interface LabRecording {
  poses: Float32Array;
  /** PART_COUNT x 3 per physics step: the motor targets in force over the step after that frame. */
  motorTargets?: Float32Array | null;
  /** Stiffness and damping per joint (JOINTS order) of the episode's motors. */
  motorGains?: Float64Array | null;
}

export interface LabSimulator {
  recorded(task: TaskConfig, genome: Float32Array): Promise<LabRecording>;
}

/** The judged flat episode of a run's task. */
export function labTask(task: TaskConfig, seconds = LAB_SECONDS): TaskConfig {
  return judgeTask(task, { episodeSeconds: seconds });
}

/** The gait lab of a recording made on `task`: effort figures when it holds the motor targets and gains. */
export function labOfRecording(task: TaskConfig, rec: LabRecording): GaitLab {
  const d = targetDirection(task);
  const motors =
    rec.motorTargets && rec.motorGains
      ? { targets: rec.motorTargets, gains: rec.motorGains, limits: partStrengths(task.encoding).motor }
      : null;
  return gaitLab({ stepHz: task.stepHz, every: 1, poses: rec.poses, dirX: d.x, dirZ: d.z, motors });
}

/** Records the candidate on the judged flat episode and analyses it. */
export async function judgedGaitLab(sim: LabSimulator, genome: Float32Array, task: TaskConfig): Promise<GaitLab> {
  const t = labTask(task);
  return labOfRecording(t, await sim.recorded(t, genome));
}
