/**
 * The replay's numbers: the recorded fitness, hash and terms of a candidate (at once), then its
 * re-simulated ones beside them, mismatches marked, the gait report, and the notes that say how
 * the genome was had and what may differ. DOM writes only, into the panel (replay-panel.ts).
 */
import { APP_VERSION } from '../../core/version.ts';
import type { RunFile } from '../../core/runfile/index.ts';
import { candidateCount, formatExact, recordedCandidate, type ReplayOutcome } from '../../core/runfile/replay.ts';
import type { EvalRecording } from '../../sim/evaluate.ts';
import { gaitRows } from '../model/format.ts';
import { h } from '../ui/dom.ts';
import type { ReplayPanel } from './replay-panel.ts';

/** Candidate (g, c) as the run recorded it; the re-simulated cells wait ("…"). */
export function showRecorded(p: ReplayPanel, run: RunFile, g: number, c: number): void {
  const doc = p.el.ownerDocument;
  const rec = recordedCandidate(run, g, c);
  p.recordedOut.textContent = formatExact(rec.fitness);
  p.recordedHash.textContent = rec.stateHash;
  p.replayedOut.textContent = '…';
  p.replayedHash.textContent = '…';
  p.gaitBody.replaceChildren();
  p.gaitHead.hidden = p.gaitTable.hidden = true;
  p.termsBody.replaceChildren(
    ...Object.entries(rec.terms).map(([name, v]) =>
      h(
        doc,
        'tr',
        { 'data-term': name },
        h(doc, 'th', { text: name }),
        h(doc, 'td', { text: formatExact(v as number) }),
        h(doc, 'td', { text: '…' }),
      ),
    ),
  );
  p.prevBtn.disabled = c <= 0;
  p.nextBtn.disabled = c >= candidateCount(run, g) - 1;
}

/** The re-simulated values beside the recorded ones, the verdict and the gait report; the notes' lines. */
export function showResimulated(
  p: ReplayPanel,
  run: RunFile,
  o: ReplayOutcome<EvalRecording>,
  where: string,
  judgedSteps: number,
): string[] {
  const doc = p.el.ownerDocument;
  p.replayedOut.textContent = formatExact(o.result.fitness);
  p.replayedHash.textContent = o.result.stateHash;
  for (const tr of Array.from(p.termsBody.rows)) {
    const name = tr.dataset.term!;
    const v = (o.result.terms as Record<string, number | undefined>)[name];
    const cell = tr.cells[2];
    cell.textContent = v === undefined ? '–' : formatExact(v);
    cell.classList.toggle('replay-mismatch', v !== (o.recorded.terms as Record<string, number>)[name]);
  }
  p.replayedOut.classList.toggle('replay-mismatch', !o.verdict.fitnessEqual);
  p.replayedHash.classList.toggle('replay-mismatch', !o.verdict.hashEqual);
  p.setBadge(
    o.verdict.reproduced ? 'reproduced' : 'diverged',
    o.verdict.reproduced ? '✔ reproduced bit-for-bit' : `✘ ${o.verdict.label}`,
  );
  const g = o.result.gait;
  p.gaitHead.hidden = p.gaitTable.hidden = !g;
  if (g)
    p.gaitBody.replaceChildren(
      ...gaitRows(g).map(([label, value, title]) =>
        h(doc, 'tr', { title }, h(doc, 'th', { text: label }), h(doc, 'td', { text: value })),
      ),
    );

  const lines = [
    o.genomeSource === 'rebuilt'
      ? `Genome rebuilt from the run's log (GA operators re-run over generations 0–${o.recorded.generation}, no physics); simulated ${where}.`
      : `Genome taken verbatim from the run's best genomes (the log could not be rebuilt); simulated ${where}.`,
  ];
  if (o.verbatimMatch !== null)
    lines.push(
      o.verbatimMatch
        ? 'It equals the genome the run kept verbatim, bit for bit.'
        : 'Warning: it differs from the genome the run kept verbatim.',
    );
  if (o.result.flags.nonFinite || o.result.flags.outOfArena)
    lines.push(
      `The episode ended early (${o.result.flags.nonFinite ? 'non-finite state' : 'left the arena'}) after ${o.result.steps} steps.`,
    );
  if (run.app.version !== APP_VERSION)
    lines.push(
      `Recorded with ${run.app.name} ${run.app.version}; this page is ${APP_VERSION}: a different version may simulate differently.`,
    );
  // The playback runs on through the judging second after the episode: what the report saw.
  if (judgedSteps > 0)
    lines.push(
      `The playback goes on for ${(judgedSteps / run.config.task.stepHz).toFixed(1)} s after the episode (${run.config.task.episodeSeconds} s): the judging second of the gait report.`,
    );
  return lines;
}
