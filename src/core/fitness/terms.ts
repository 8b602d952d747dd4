/**
 * Fitness terms: pure functions from an episode trace to [0, 1]. The simulator records the
 * trace (samples every `task.sampleSeconds`); the terms never touch the physics engine, so each
 * can be tested on hand-made situations. A task's fitness is the weighted mean of its terms.
 *
 * Only + - * / sqrt min max abs on this path: they are exact in every JS engine.
 */
import { z } from 'zod';
import type { TermIssue, TermNeeds, TermSpec } from './term-entry.ts';
import type { Trace, TermTask } from './trace.ts';
import { effortTerm, humanGaitTerm } from './terms/gait-lab.ts';
import { gaitWalkTerm, robustWalkTerm } from './terms/gait.ts';
import { courseTerm, reachTerm } from './terms/reach.ts';
import { headHeightTerm, thesisWalkTerm, walkTerm } from './terms/upright.ts';

// What the terms read, each family's functions and what an entry is, for the rest of the code.
export { clamp01, episodeSamples, type Sample, type Trace, type TermTask, type V3 } from './trace.ts';
export type { TermIssue, TermNeeds, TermSpec } from './term-entry.ts';
export { course, reach } from './terms/reach.ts';
export { headHeight, thesisWalk, thesisWalkSample, walk } from './terms/upright.ts';
export { gaitWalk, robustWalk } from './terms/gait.ts';

/**
 * Every fitness term by name (`{ term: name, weight, ... }` in a task), each in its family's file
 * under terms/. Adding one: an entry there and its line here (and its golden vectors if a preset
 * uses it); the task schema, the CLI and the page read the rest from it.
 */
export const TERMS = {
  reach: reachTerm,
  headHeight: headHeightTerm,
  thesisWalk: thesisWalkTerm,
  walk: walkTerm,
  gaitWalk: gaitWalkTerm,
  robustWalk: robustWalkTerm,
  humanGait: humanGaitTerm,
  effort: effortTerm,
  course: courseTerm,
};

type TermSchemaOf<K extends keyof typeof TERMS> = (typeof TERMS)[K]['schema'];
type AnyTermSchema = TermSchemaOf<keyof typeof TERMS>;
/** One schema per fitness term, from the entries above. */
export const TermSchema = z.discriminatedUnion(
  'term',
  Object.values(TERMS).map((e) => e.schema) as [AnyTermSchema, ...AnyTermSchema[]],
);
export type TermConfig = z.infer<typeof TermSchema>;
export type TermName = TermConfig['term'];
export type TermValues = Partial<Record<TermName, number>>;

export const TERM_NAMES = Object.keys(TERMS) as readonly TermName[];
export const TERM_DESCRIPTIONS = Object.fromEntries(TERM_NAMES.map((n) => [n, TERMS[n].description])) as Readonly<
  Record<TermName, string>
>;

function spec(term: TermConfig): TermSpec<TermConfig> {
  return TERMS[term.term] as unknown as TermSpec<TermConfig>;
}

/** Which of the task's terms need `what` (in order). */
export function termsNeeding(task: { fitness: { terms: readonly TermConfig[] } }, what: keyof TermNeeds): TermName[] {
  return task.fitness.terms.filter((t) => spec(t).needs?.(t)[what] === true).map((t) => t.term);
}

/** Whether any term of the task needs `what` (the simulator records contacts and the gait trace only then). */
export function termsNeed(task: { fitness: { terms: readonly TermConfig[] } }, what: keyof TermNeeds): boolean {
  return termsNeeding(task, what).length > 0;
}

/** Whether any term of the task reads the gait report's trace. */
export function usesGaitTrace(task: { fitness: { terms: readonly TermConfig[] } }): boolean {
  return termsNeed(task, 'gaitTrace');
}

/** Every term's own problems with the task and the needs its terms share, paths from the task's root. */
export function termIssues(task: TermTask & { fitness: { terms: readonly TermConfig[] } }): TermIssue[] {
  const out: TermIssue[] = [];
  const dx = task.target.x - task.start.x,
    dz = task.target.z - task.start.z;
  const toward = termsNeeding(task, 'target');
  if (toward.length > 0 && dx * dx + dz * dz < 0.01)
    out.push({
      path: ['target'],
      message: `the ${toward.join(', ')} term needs the target at least 0.1 m from the start`,
    });
  for (const t of task.fitness.terms) out.push(...(spec(t).validate?.(t, task) ?? []));
  return out;
}

/** The task's term of this name, typed as its entry's settings (undefined: the task has none). */
export function findTerm<K extends TermName>(
  terms: readonly TermConfig[],
  name: K,
): Extract<TermConfig, { term: K }> | undefined {
  return terms.find((t): t is Extract<TermConfig, { term: K }> => t.term === name);
}

export function termValue(term: TermConfig, trace: Trace, task: TermTask): number {
  return spec(term).value(term, trace, task);
}

/** Every term of the task and their weighted mean. */
export function scoreTrace(
  trace: Trace,
  task: TermTask & { fitness: { terms: readonly TermConfig[] } },
): { fitness: number; terms: TermValues } {
  const terms: TermValues = {};
  let sum = 0,
    wsum = 0;
  for (const t of task.fitness.terms) {
    const v = termValue(t, trace, task);
    terms[t.term] = v;
    sum += t.weight * v;
    wsum += t.weight;
  }
  return { fitness: wsum > 0 ? sum / wsum : 0, terms };
}
