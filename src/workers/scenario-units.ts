/**
 * A scenario task's candidates as (candidate, scenario) units. Evaluated whole, one candidate is
 * one long call (its scenarios one after the other in one worker), so a generation of a few
 * candidates leaves workers idle while one of them runs 70 simulated seconds. Here every
 * candidate's first scenario is queued first; each one whose plan asks for more (core/scenario/plan.ts:
 * it passes the gate) then queues its later scenarios as calls of their own, taken by whichever
 * worker is free; and the
 * episodes are combined by the one function evaluate() uses (combineScenarios), so a candidate's
 * result is bit for bit the whole-candidate one.
 *
 * Environment-neutral, like the pool that uses it.
 */
import { scenarioPlan } from '../core/scenario/plan.ts';
import type { TaskConfig } from '../core/task.ts';
import { combineScenarios, type EvalResult } from '../sim/result.ts';
import { Collector, failureMessage, SimPoolError, type EvaluateOptions } from './evaluator.ts';

/** Simulates genomes of a task without scenarios (the pool's own queue). */
export type RunEpisodes = (task: TaskConfig, genomes: Float32Array[], opts: EvaluateOptions) => Promise<EvalResult[]>;

/**
 * `task`'s candidates through `run`, one call per scenario stage: results in genome order,
 * onResult once per candidate as soon as its last episode is in. Aborting (opts.signal) or a
 * failed episode rejects the call and stops the calls still running (run's own cancellation).
 */
export function evaluateInUnits(
  task: TaskConfig,
  genomes: Float32Array[],
  opts: EvaluateOptions,
  run: RunEpisodes,
): Promise<EvalResult[]> {
  const plan = scenarioPlan(task);
  const { tasks, names } = plan;
  const n = genomes.length;
  // The calls below share this signal: it fires when the candidate call settles with an error.
  const inner = new AbortController();
  const collector = new Collector<EvalResult>(n, {
    onResult: opts.onResult,
    signal: opts.signal,
    onSettle: (err) => {
      if (err !== null) inner.abort(err);
    },
  });
  const episodes: (EvalResult | undefined)[][] = genomes.map(() =>
    new Array<EvalResult | undefined>(tasks.length).fill(undefined),
  );
  const left = new Array<number>(n).fill(tasks.length);
  // Each call gets a signal of its own, aborted from one listener on `inner`: many calls at once on
  // one signal would each add a listener to it (Node warns past 10, though each is removed when
  // its call settles).
  const live = new Set<AbortController>();
  inner.signal.addEventListener(
    'abort',
    () => {
      for (const c of live) c.abort(inner.signal.reason);
    },
    { once: true },
  );
  const sub = { engine: opts.engine, priority: opts.priority };
  const finish = (i: number) => collector.take(i, [combineScenarios(task, episodes[i])]);

  /** One stage's call: `ids` are the candidates (genome indices) it simulates scenario `s` of. */
  const stage = (s: number, ids: readonly number[], onEpisode: (i: number, r: EvalResult) => void) => {
    // Settled (aborted, failed) while a batch of units went out: the rest are not queued.
    if (collector.done) return;
    const own = new AbortController();
    live.add(own);
    run(
      tasks[s],
      ids.map((i) => genomes[i]),
      { ...sub, signal: own.signal, onResult: (k, r) => onEpisode(ids[k], r) },
    ).then(
      () => {
        live.delete(own);
      },
      (e: unknown) => {
        live.delete(own);
        // A failure names the candidates of this call, not its positions in it.
        collector.fail(
          e instanceof SimPoolError
            ? new SimPoolError(
                failureMessage(
                  e.candidates.map((k) => ids[k]),
                  e.causes,
                  `scenario ${s} (${names[s]}) of `,
                ),
                e.candidates.map((k) => ids[k]),
                e.causes,
              )
            : e,
        );
      },
    );
  };

  const later = (i: number, r: EvalResult, s: number) => {
    episodes[i][s] = r;
    if (--left[i] === 0) finish(i);
  };
  // Candidates of one first-stage batch arrive in one turn: their later scenarios go out together,
  // one call per scenario (the plan asks every passing candidate for the same ones).
  const passed = new Map<number, number[]>();
  const flush = () => {
    const waiting = [...passed];
    passed.clear();
    if (collector.done) return;
    for (const [s, ids] of waiting) stage(s, ids, (i, r) => later(i, r, s));
  };
  stage(
    plan.first,
    Array.from({ length: n }, (_, i) => i),
    (i, r) => {
      episodes[i][plan.first] = r;
      const more = plan.later(r.fitness);
      if (more.length === 0) {
        left[i] = 0;
        finish(i);
        return;
      }
      left[i] = more.length;
      if (passed.size === 0) queueMicrotask(flush);
      for (const s of more) {
        const ids = passed.get(s);
        if (ids) ids.push(i);
        else passed.set(s, [i]);
      }
    },
  );
  return collector.promise;
}
