/** What a fitness term is (one registry entry, terms.ts) and the helpers the entries share. */
import { z } from 'zod';
import { finite } from '../validate.ts';
import type { Trace, TermTask } from './trace.ts';

/** What a term needs beyond the samples' positions; the task's checks and the simulator ask the entries. */
export interface TermNeeds {
  /** The target at least 0.1 m from the start (the term measures toward it). */
  readonly target?: boolean;
  /** Foot contacts in each sample (a narrow-phase query per sample, made only then). */
  readonly contacts?: boolean;
  /** The gait report's trace (trace.gait); a trace rebuilt from poses rebuilds it only then. */
  readonly gaitTrace?: boolean;
  /** The gait lab's frames in the gait trace (trace.gait.lab: every part's pose and the motor targets). */
  readonly gaitLab?: boolean;
}

/** A problem a term finds with the task it is in: the path from the task's root and one line. */
export interface TermIssue {
  readonly path: readonly (string | number)[];
  readonly message: string;
}

/**
 * A fitness term, one entry that owns everything about itself: its settings' schema (`term` its
 * name, `weight` its share), what it measures (for help texts), what it needs recorded, its
 * checks on the task around it and its value for a trace, in [0, 1].
 */
export interface TermSpec<T extends { term: string; weight: number }> {
  readonly description: string;
  needs?(term: T): TermNeeds;
  validate?(term: T, task: TermTask): readonly TermIssue[];
  value(term: T, trace: Trace, task: TermTask): number;
}

type TermShape = { term: z.ZodLiteral<string>; weight: z.ZodNumber };
type TermEntry<S extends z.ZodObject<TermShape>> = TermSpec<z.infer<S>> & { readonly schema: S };

/** An entry from its schema and the rest (the callbacks typed by the schema). */
export function defineTerm<S extends z.ZodObject<TermShape>>(schema: S, spec: TermSpec<z.infer<S>>): TermEntry<S> {
  return { schema, ...spec };
}

export const weight = () => finite().min(0);
/** The terms that measure toward the target: it must lie somewhere else than the start. */
export const towardTarget = (): TermNeeds => ({ target: true });
