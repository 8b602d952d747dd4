/**
 * A course run's best, judged by its flags (issue 18): when the pelvis entered each zone in order
 * (the course term's rule: a zone counts only after the one before it), whether it fell, and how
 * far from the last flag's centre it stood at the episode's end and at the end of the judging
 * second. Reads the run's own task; changes nothing.
 *
 *   npx tsx scripts/course-check.ts <run.json> [--generation g --candidate i]
 */
import { readFileSync } from 'node:fs';
import { decodeGenome, parseRunFile, rebuildGenome } from '../src/core/runfile/index.ts';
import { GAIT_EVERY, GAIT_FRAME, GF } from '../src/core/fitness/gait-report.ts';
import { formatGaitReport } from '../src/core/fitness/gait-report.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';

let engine: Engine;

const argv = process.argv.slice(2);
const file = argv.find((a, i) => !a.startsWith('--') && !(i > 0 && argv[i - 1].startsWith('--')));
if (!file) {
  console.error('usage: npx tsx scripts/course-check.ts <run.json> [--generation g --candidate i]');
  process.exit(2);
}
const opt = (n: string) => {
  const i = argv.indexOf(`--${n}`);
  return i >= 0 ? Number(argv[i + 1]) : null;
};

async function main(): Promise<void> {
  const run = parseRunFile(readFileSync(file!, 'utf8'), file!);
  const g = opt('generation'),
    c = opt('candidate');
  const genome = g !== null && c !== null ? rebuildGenome(run, g, c) : decodeGenome(run.best[0].genome);
  const task = run.config.task;
  engine = await loadEngine(run.engine);
  const r = evaluate(genome, task, engine, { record: true });
  const tr = r.gaitTrace,
    frames = tr.contacts.length;
  const zones = [...(task.waypoints ?? []), task.target];
  const dt = GAIT_EVERY / task.stepHz;
  let reached = 0;
  const at: string[] = [];
  for (let f = 0; f < frames && reached < zones.length; f++) {
    const z = zones[reached],
      o = f * GAIT_FRAME;
    if (Math.hypot(tr.frames[o + GF.pelvisX] - z.x, tr.frames[o + GF.pelvisZ] - z.z) < z.radius) {
      at.push(`(${z.x}, ${z.z}) at ${(f * dt).toFixed(1)} s`);
      reached++;
    }
  }
  const t = task.target;
  const dAt = (f: number) =>
    Math.hypot(tr.frames[f * GAIT_FRAME + GF.pelvisX] - t.x, tr.frames[f * GAIT_FRAME + GF.pelvisZ] - t.z);
  const endFrame = Math.round(task.episodeSeconds / dt);
  console.log(
    `${file}: fitness ${r.fitness.toFixed(4)} (recorded ${run.best[0].fitness.toFixed(4)}); ${formatGaitReport(r.gait)}`,
  );
  console.log(`zones entered in order: ${reached} of ${zones.length}: ${at.join(', ')}`);
  console.log(
    `pelvis from the last flag's centre: ${endFrame < frames ? dAt(endFrame).toFixed(2) : '-'} m at ${task.episodeSeconds} s, ${dAt(frames - 1).toFixed(2)} m at ${((frames - 1) * dt).toFixed(1)} s (radius ${t.radius})`,
  );
}
main().catch((e: unknown) => {
  console.error(`course-check: ${e instanceof Error ? e.message : String(e)}`);
  process.exit(1);
});
