/**
 * The judge's sections as lines for people, and the verdict: which judged figures miss their
 * targets (the balance targets of docs/judging.md). Pure text from the report's own fields, so
 * the printed table and the JSON document cannot disagree.
 */
import { directionName } from './push-sweep.ts';
import type { JudgePushSweep, JudgeReport, JudgeStand, JudgeStandPushes } from './report.ts';

/** Every cell survives this push (N)... */
export const SWEEP_TARGET_ALL = 250;
/** ...and at least SWEEP_TARGET_SHARE of the directions survive this one at every phase (SIMBICON's showcase push). */
export const SWEEP_TARGET_STRONG = 350;
export const SWEEP_TARGET_SHARE = 6 / 8;
/** Pushed stands passed at least this share of the directions. */
export const STAND_PUSH_TARGET_SHARE = 7 / 8;

function cellText(newtons: number, fellAt: number | null): string {
  return fellAt === null ? `>=${newtons.toFixed(0)}` : newtons.toFixed(0);
}

/** The sweep as a table: a row per direction, a column per phase, the largest survived push (N) in each cell. */
export function formatPushSweep(s: JudgePushSweep): string[] {
  const cols = s.phases.length;
  const standing = s.phases.length === 1 && s.phases[0].fraction === null;
  const head = standing
    ? [`${s.unpushed.fallSeconds !== null ? 'no cycle' : 'standing'} (push at ${s.phases[0].at.toFixed(2)} s)`]
    : s.phases.map((p) => `phase ${(p.fraction ?? 0).toFixed(2)}`);
  const width = Math.max(...head.map((h) => h.length), 7);
  const lines = [
    `push sweep: largest survived ${s.seconds} s ${s.part} push (N), bisection ${s.bracket.from}-${s.bracket.to} N to ${s.toleranceNewtons} N; survived = upright ${s.surviveSeconds} s after the push and the judging second`,
    standing
      ? s.unpushed.fallSeconds !== null
        ? `phases: none (no step cycle: the unpushed episode falls at ${s.unpushed.fallSeconds.toFixed(1)} s), one push time`
        : 'phases: none (no step cycle: a standing candidate), one push time'
      : `phases: fraction of the step cycle (left touchdown to left touchdown, ${s.cycleSeconds!.toFixed(2)} s) at the push's start, cycle starting ${s.phases[0].at.toFixed(2)} s`,
    `${'direction'.padEnd(16)}${head.map((h) => h.padStart(width + 2)).join('')}`,
  ];
  s.directions.forEach((d, di) => {
    const row = s.cells.slice(di * cols, di * cols + cols).map((c) => cellText(c.newtons, c.fellAt));
    lines.push(
      `${`${directionName(d.degrees)} ${d.degrees}°`.padEnd(16)}${row.map((r) => r.padStart(width + 2)).join('')}`,
    );
  });
  const w = s.weakest;
  lines.push(
    `weakest cell ${w.newtons.toFixed(0)} N (${directionName(s.directions[w.direction].degrees)}, ${standing ? 'standing' : `phase ${(s.phases[w.phase].fraction ?? 0).toFixed(2)}`}); ${s.cellsAt250} of ${s.cells.length} cells survive 250 N, ${s.cellsAt350} survive 350 N; ${s.directionsAt350} of ${s.directions.length} directions survive 350 N at every phase`,
  );
  return lines;
}

export function formatHeldStand(h: JudgeStand): string {
  const up = h.upright ? 'upright' : `fell at ${(h.fallSeconds ?? 0).toFixed(1)} s`;
  return `${h.held ? 'pass' : 'FAIL'}  stand ${h.seconds} s: ${up}, ${h.distance.toFixed(2)} m from the ${h.anchor === 'start' ? 'start' : 'final flag'} (at most ${h.radius} m)`;
}

export function formatStandPushes(p: JudgeStandPushes): string[] {
  if (!p.stood)
    return [`FAIL  pushed stands: the unpushed episode never stands (both feet down for 1 s near its anchor)`];
  return [
    `pushed stands: ${p.newtons} N x ${p.seconds} s to the pelvis at ${p.at.toFixed(2)} s, judged ${p.afterSeconds} s after: ${p.passed} of ${p.of} stay up and stand again`,
    ...p.pushes.map(
      (x) =>
        `  ${x.pass ? 'pass' : 'FAIL'}  ${`${directionName(x.degrees)} ${x.degrees}°`.padEnd(16)} ${x.upright ? 'upright' : `fell at ${(x.fallSeconds ?? 0).toFixed(1)} s`}, ${x.steps} step${x.steps === 1 ? '' : 's'}${x.stoodAgain ? ', stood again' : x.upright ? ', still moving at the end' : ''}`,
    ),
  ];
}

/** What the judged figures miss of their targets (empty: every one met). */
export function verdictProblems(r: Omit<JudgeReport, 'verdict'>): string[] {
  const out: string[] = [];
  for (const e of r.episodes) if (!e.pass) out.push(`${e.name}: ${e.problems.join(', ')}`);
  const s = r.pushSweep;
  // The sweep's targets are walking's (a standing candidate's are the pushed stands'): a sweep
  // that found no step cycle is reported, not judged.
  if (s && s.cycleSeconds !== null) {
    if (s.weakest.newtons < SWEEP_TARGET_ALL)
      out.push(
        `push sweep: ${s.cells.length - s.cellsAt250} of ${s.cells.length} cells below ${SWEEP_TARGET_ALL} N (weakest ${s.weakest.newtons.toFixed(0)} N)`,
      );
    const need = Math.ceil(SWEEP_TARGET_SHARE * s.directions.length - 1e-9);
    if (s.directionsAt350 < need)
      out.push(
        `push sweep: ${s.directionsAt350} of ${s.directions.length} directions survive ${SWEEP_TARGET_STRONG} N at every phase (target ${need})`,
      );
  }
  const h = r.stands?.held;
  if (h && !h.held)
    out.push(
      `stand ${h.seconds} s: ${h.upright ? `ended ${h.distance.toFixed(2)} m from the ${h.anchor === 'start' ? 'start' : 'final flag'}` : `fell at ${(h.fallSeconds ?? 0).toFixed(1)} s`}`,
    );
  const p = r.stands?.pushed;
  if (p) {
    const need = Math.ceil(STAND_PUSH_TARGET_SHARE * p.of - 1e-9);
    if (p.passed < need) out.push(`pushed stands: ${p.passed} of ${p.of} passed (target ${need})`);
  }
  return out;
}
