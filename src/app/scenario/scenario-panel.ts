/**
 * The replay's per-scenario panel: for a task with scenarios (or with pushes, a ground or a
 * course of its own), each scenario's episode, ground and pushes, its recorded fitness (run file
 * v5 scenarioFitness) next to the re-simulated one, and a picker that re-simulates the chosen
 * scenario's episode (the scenario's own task, exactly what evaluate(task, { scenario: i })
 * records) and plays it; Play then plays that scenario. The pushes of the chosen scenario are
 * listed; the stage draws them as arrows while they act (decor.ts).
 */
import type { RunFile } from '../../core/runfile/index.ts';
import { formatExact } from '../../core/runfile/replay.ts';
import { FRAME_FLOATS } from '../../core/body/pose.ts';
import { resolvePushes } from '../../core/scenario/pushes.ts';
import { scenarioNames, scenarioTasks } from '../../core/scenario/scenarios.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { EvalRecording } from '../../sim/evaluate.ts';
import { recordOne, type Evaluator } from '../../workers/evaluator.ts';
import { errorText } from '../../core/util/error-text.ts';
import { unreachable } from '../../core/util/unreachable.ts';
import { LatestOnly } from '../latest-only.ts';
import type { PlayEntry } from '../play/play-entry.ts';
import { h } from '../ui/dom.ts';

export interface ScenarioPanelDeps {
  pool: Evaluator;
  /** Play live for the scenario shown (null: the page has no play mode here). */
  play: PlayEntry | null;
  /** Plays a recording on the replay's stage (poses then the judging second; its last frame). */
  load(task: TaskConfig, poses: Float32Array, lastFrame: number): void;
}

/** A task's ground in words. */
export function groundText(t: TaskConfig): string {
  const g = t.ground ?? ({ kind: 'flat' } as const);
  switch (g.kind) {
    case 'flat':
      return 'flat';
    case 'slope':
      return `slope ${g.degrees}° ${g.degrees >= 0 ? 'uphill' : 'downhill'}`;
    case 'bumps':
      return `bumps ${(g.amplitude * 100).toFixed(1)} cm, ${g.wavelength} m apart`;
    default:
      return unreachable(g, 'ground kind');
  }
}

/** The episode's poses followed by its judging second, one recording (as the replay plays it). */
export function withJudging(r: EvalRecording): { poses: Float32Array; lastFrame: number } {
  const judged = Math.max(0, r.extraPoses.length / FRAME_FLOATS - 1);
  if (judged === 0) return { poses: r.poses, lastFrame: r.steps };
  const poses = new Float32Array(r.poses.length + judged * FRAME_FLOATS);
  poses.set(r.poses);
  poses.set(r.extraPoses.subarray(FRAME_FLOATS), r.poses.length);
  return { poses, lastFrame: r.steps + judged };
}

export class ScenarioPanel {
  readonly el: HTMLElement;
  private readonly picker: HTMLSelectElement;
  private readonly body: HTMLTableSectionElement;
  private readonly pushList: HTMLElement;
  private readonly note: HTMLElement;
  private ctx: {
    run: RunFile;
    g: number;
    c: number;
    genome: Float32Array;
    result: EvalRecording;
    label: string;
  } | null = null;
  /** The scenario picked last: picking another cancels its episode. */
  private readonly latest = new LatestOnly();

  constructor(
    private readonly doc: Document,
    private readonly deps: ScenarioPanelDeps,
  ) {
    this.picker = h(doc, 'select', { 'data-testid': 'replay-scenario', 'aria-label': 'Scenario' });
    this.picker.addEventListener('change', () => void this.pick(Number(this.picker.value)));
    this.body = h(doc, 'tbody');
    this.pushList = h(doc, 'ul', { class: 'scenario-pushes', 'data-testid': 'replay-pushes' });
    this.note = h(doc, 'p', { class: 'replay-notes', 'data-testid': 'replay-scenario-note' });
    this.el = h(
      doc,
      'section',
      { class: 'scenario-panel', 'data-testid': 'replay-scenarios' },
      h(doc, 'h3', { text: 'Scenarios' }),
      h(doc, 'label', {}, 'Show ', this.picker),
      h(
        doc,
        'table',
        { class: 'replay-terms' },
        h(
          doc,
          'thead',
          {},
          h(
            doc,
            'tr',
            {},
            ...['scenario', 'episode', 'ground', 'pushes', 'recorded', 're-simulated'].map((t) =>
              h(doc, 'th', { text: t }),
            ),
          ),
        ),
        this.body,
      ),
      h(doc, 'h3', { text: 'Pushes of the scenario shown' }),
      this.pushList,
      this.note,
    );
    this.el.hidden = true;
  }

  /** While the candidate is re-simulated. */
  clear(): void {
    this.latest.cancel();
    this.ctx = null;
    this.el.hidden = true;
  }

  /** The candidate's outcome is in: rows for its scenarios, scenario 0 shown (what the replay plays). */
  show(run: RunFile, g: number, c: number, genome: Float32Array, result: EvalRecording, label: string): void {
    this.latest.cancel();
    const task = run.config.task;
    const tasks = scenarioTasks(task),
      names = scenarioNames(task);
    const worth =
      !!task.scenarios ||
      tasks.some((t) => resolvePushes(t.pushes).length > 0 || (t.ground && t.ground.kind !== 'flat') || !!t.waypoints);
    this.ctx = { run, g, c, genome, result, label };
    this.el.hidden = !worth;
    if (!worth) return;
    const rec = run.generations[g]?.scenarioFitness;
    this.picker.replaceChildren(
      ...names.map((n, i) => h(this.doc, 'option', { value: String(i), text: n || 'the episode' })),
    );
    this.picker.value = '0';
    this.picker.disabled = tasks.length < 2;
    this.body.replaceChildren(
      ...tasks.map((t, i) => {
        const s = result.scenarios?.[i];
        const recorded = rec?.[names[i]]?.[c];
        const againValue = s ? (s.skipped ? null : s.fitness) : result.fitness;
        const tr = h(
          this.doc,
          'tr',
          { 'data-scenario': String(i) },
          h(this.doc, 'th', { text: names[i] || '—' }),
          h(this.doc, 'td', { text: `${t.episodeSeconds} s` }),
          h(this.doc, 'td', { text: groundText(t) }),
          h(this.doc, 'td', { text: String(resolvePushes(t.pushes).length) }),
          // Four digits here; every digit in the tooltip (and in the note once a scenario is picked).
          h(
            this.doc,
            'td',
            recorded === undefined ? { text: '–' } : { text: recorded.toFixed(4), title: formatExact(recorded) },
          ),
          h(
            this.doc,
            'td',
            againValue === null
              ? { text: 'skipped (gate)' }
              : { text: againValue.toFixed(4), title: formatExact(againValue) },
          ),
        );
        if (recorded !== undefined && s && !s.skipped && recorded !== s.fitness)
          tr.cells[5].classList.add('replay-mismatch');
        return tr;
      }),
    );
    this.listPushes(tasks[0]);
    this.note.textContent =
      tasks.length > 1 ? 'The replay plays the first scenario; pick another to re-simulate and play it.' : '';
    this.deps.play?.set({ task, genome, engine: run.engine, label, scenario: 0 });
  }

  private listPushes(t: TaskConfig): void {
    const pushes = resolvePushes(t.pushes);
    this.pushList.replaceChildren(
      ...(pushes.length
        ? pushes.map((p) => {
            const n = Math.hypot(p.force.x, p.force.y, p.force.z);
            return h(this.doc, 'li', {
              text: `${p.at.toFixed(2)} s · ${p.part} · ${n.toFixed(0)} N (x ${p.force.x.toFixed(1)}, y ${p.force.y.toFixed(1)}, z ${p.force.z.toFixed(1)}) for ${p.seconds} s`,
            });
          })
        : [h(this.doc, 'li', { text: 'none' })]),
    );
  }

  /** Re-simulates scenario i alone and plays it. */
  private async pick(i: number): Promise<void> {
    const ctx = this.ctx;
    if (!ctx) return;
    const signal = this.latest.next();
    const task = ctx.run.config.task,
      t = scenarioTasks(task)[i],
      name = scenarioNames(task)[i];
    this.listPushes(t);
    this.note.textContent = `re-simulating scenario "${name}" …`;
    try {
      const r = await recordOne(this.deps.pool, t, ctx.genome, { engine: ctx.run.engine, signal });
      if (signal.aborted) return;
      const played = withJudging(r);
      this.deps.load(t, played.poses, played.lastFrame);
      const inResult = ctx.result.scenarios?.[i];
      const recorded = ctx.run.generations[ctx.g]?.scenarioFitness?.[name]?.[ctx.c];
      const same =
        inResult && !inResult.skipped
          ? inResult.fitness === r.fitness && inResult.stateHash === r.stateHash
            ? "the same fitness and trajectory hash as in the candidate's evaluation"
            : "differs from the candidate's evaluation"
          : "not simulated in the candidate's evaluation (below the gate)";
      this.note.textContent = `Playing scenario "${name}": fitness ${formatExact(r.fitness)} (${same}${recorded !== undefined ? `; recorded ${formatExact(recorded)}${recorded === r.fitness ? ', equal' : ''}` : ''}), ${r.steps} steps.`;
      this.note.dataset.state = inResult && !inResult.skipped && inResult.stateHash !== r.stateHash ? 'diverged' : 'ok';
      this.deps.play?.set({
        task,
        genome: ctx.genome,
        engine: ctx.run.engine,
        label: `${ctx.label} · ${name}`,
        scenario: i,
      });
    } catch (e) {
      if (signal.aborted) return;
      this.note.textContent = `could not re-simulate scenario "${name}": ${errorText(e)}`;
    }
  }
}
