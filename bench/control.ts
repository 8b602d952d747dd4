/**
 * `npm run bench control`: the balance controller's control step alone (no physics), on sensor
 * frames recorded from a real walking episode, so the figure is what one control step costs a
 * candidate 60 times a simulated second. Reported as ns per control step (median of rounds).
 */
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { createActionFrame } from '../src/core/control/controller.ts';
import { createSensors, type Sensors } from '../src/core/control/controller.ts';
import { getEncoding } from '../src/core/control/encodings.ts';
import { resolveTask } from '../src/core/task.ts';
import { PART_COUNT, PART } from '../src/core/body/model.ts';
import { POSE_STRIDE, FRAME_FLOATS } from '../src/core/body/pose.ts';
import { readFileSync } from 'node:fs';
import { decodeGenome, parseRunFile } from '../src/core/runfile/index.ts';

let engine: Engine;

/** Sensor frames from the recorded poses of examples/walker.json's best (velocities by differences). */
function sensorFrames(): { task: ReturnType<typeof resolveTask>; genome: Float32Array; frames: Sensors[] } {
  const run = parseRunFile(readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8'));
  const genome = decodeGenome(run.best[0].genome);
  const task = run.config.task;
  const rec = evaluate(genome, task, engine, { record: true });
  const n = Math.floor(rec.poses.length / FRAME_FLOATS) - 1;
  const frames: Sensors[] = [];
  for (let f = 1; f < n; f++) {
    const s = createSensors();
    s.step = f;
    for (let i = 0; i < PART_COUNT; i++) {
      const o = f * FRAME_FLOATS + i * POSE_STRIDE,
        p = o - FRAME_FLOATS;
      s.pos.set(rec.poses.subarray(o, o + 3), i * 3);
      s.rot.set(rec.poses.subarray(o + 3, o + 7), i * 4);
      s.angvel[i * 3 + 2] = (rec.poses[o + 5] - rec.poses[p + 5]) * task.stepHz;
    }
    const pel = PART.pelvis * 3;
    s.com.set(s.pos.subarray(pel, pel + 3));
    s.comVel[0] =
      (rec.poses[f * FRAME_FLOATS + PART.pelvis * POSE_STRIDE] -
        rec.poses[(f - 1) * FRAME_FLOATS + PART.pelvis * POSE_STRIDE]) *
      task.stepHz;
    s.contactL = (f >> 5) % 2 === 0;
    s.contactR = !s.contactL;
    frames.push(s);
  }
  return { task, genome, frames };
}

export async function benchControl(): Promise<void> {
  engine = await loadEngine();
  const { task, genome, frames } = sensorFrames();
  const out = createActionFrame();
  const rounds: number[] = [];
  for (let r = 0; r < 9; r++) {
    const c = getEncoding(task.encoding.name).controller(genome, task);
    // CPU time, not wall time: the figure holds on a shared, loaded machine.
    const t0 = process.cpuUsage();
    let calls = 0;
    for (let k = 0; k < 50; k++)
      for (const s of frames) {
        c.control(s, out);
        calls++;
      }
    const t = process.cpuUsage(t0);
    rounds.push(((t.user + t.system) * 1000) / calls);
  }
  rounds.sort((a, b) => a - b);
  console.log(
    `balance control step: ${rounds[4].toFixed(0)} ns CPU median (min ${rounds[0].toFixed(0)}, max ${rounds[8].toFixed(0)}) over 9 rounds of ${50 * frames.length} steps`,
  );
}
