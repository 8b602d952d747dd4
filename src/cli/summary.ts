/**
 * The lines a finished run prints on stdout: what was found, where it is, and the commands that
 * replay or resume it (file names quoted and escaped, so they paste as they are and a name cannot
 * split a line). A farm run adds its workers, refusals, generations redone and what checking
 * cost: the re-simulated steps against the steps the run simulated.
 */
import type { RunFile } from '../core/runfile/index.ts';
import { formatGaitReport } from '../core/fitness/gait-report.ts';
import { formatGaitQuality } from '../core/fitness/gait-quality.ts';
import { safeText } from '../core/text.ts';
import { quotePath } from './files.ts';
import type { RunEvaluator } from './run-evaluator.ts';

/** Simulated physics steps of generations first.. (elites are reused, not simulated). */
export function simulatedSteps(run: RunFile, first: number): number {
  let n = 0;
  for (const g of run.generations.slice(first)) g.steps?.forEach((s, i) => (n += g.elite[i] ? 0 : s));
  return n;
}

export function summary(run: RunFile, file: string, first: number, pool: RunEvaluator, seconds: number): string {
  const gens = run.generations;
  const simulated = gens.slice(first).reduce((n, g) => n + g.evaluated, 0);
  const reused = gens.slice(first).reduce((n, g) => n + g.reused, 0);
  const best = run.best[0];
  const workers = pool.describe ? pool.describe() : `${pool.size} worker${pool.size === 1 ? '' : 's'}`;
  const lines = [
    `run ${run.status}: ${gens.length} generation${gens.length === 1 ? '' : 's'} (stop: ${run.stopReason === null ? 'none' : safeText(run.stopReason, 60)}), seed ${run.seed}`,
    best
      ? `best fitness ${best.fitness} (generation ${best.generation}, candidate ${best.candidate})`
      : 'no generations recorded',
    ...(best && gens[best.generation]?.bestGait
      ? [`best gait: ${formatGaitReport(gens[best.generation].bestGait!)}`]
      : []),
    ...(best && gens[best.generation]?.bestQuality
      ? [`best gait quality: ${formatGaitQuality(gens[best.generation].bestQuality!)}`]
      : []),
    ...(best
      ? (gens[best.generation]?.bestScenarios ?? []).map(
          (x) =>
            `  scenario ${safeText(x.name, 64)}: fitness ${x.fitness.toFixed(4)}${x.skipped ? ' (not simulated: below the gate)' : `, ${formatGaitReport(x.gait)}; ${formatGaitQuality(x.quality)}`}`,
        )
      : []),
    `episodes: ${simulated} simulated, ${reused} reused; ${seconds.toFixed(1)} s, ${(simulated / Math.max(seconds, 1e-9)).toFixed(1)} episodes/s on ${workers}`,
  ];
  if (pool.verified !== undefined) {
    const steps = simulatedSteps(run, first);
    const share = steps > 0 ? ((100 * (pool.verifiedSteps ?? 0)) / steps).toFixed(1) : '0.0';
    lines.push(`checks: ${pool.verified} results re-simulated here (${share} % of the run's simulated steps)`);
  }
  for (const r of run.refusedWorkers ?? [])
    lines.push(
      `refused: ${safeText(r.worker, 120)} (${r.kind}, generation ${r.generation}): ${safeText(r.reason, 300)}`,
    );
  for (const r of run.redone ?? [])
    lines.push(`redone: generations ${r.from}-${r.through} (results of ${safeText(r.worker, 120)})`);
  lines.push(`file: ${quotePath(file)}`);
  if (best)
    lines.push(
      `replay: npm run headless -- --replay ${quotePath(file)} --generation ${best.generation} --candidate ${best.candidate}`,
    );
  return lines.join('\n') + '\n';
}
