/**
 * Validation problems as data: a ConfigError carries one { path, message } per problem, so the
 * CLI can name the flag that set a field and the page can put each message next to its input,
 * without parsing text back. The message is the same issues, one "path: message" per line.
 */
import { z } from 'zod';

/** A number schema that refuses NaN and ±Infinity (JSON cannot carry them, configs must not). */
export const finite = () => z.number().refine(Number.isFinite, 'must be a finite number');

export interface IssueLike {
  path: readonly PropertyKey[];
  message: string;
}

/** One problem: the field's path ("ga.population", "task.fitness.terms[1].term"; '' for the whole input). */
export interface ConfigIssue {
  path: string;
  message: string;
}

export function formatPath(root: string, path: readonly PropertyKey[]): string {
  let s = root;
  for (const p of path) s += typeof p === 'number' ? `[${p}]` : s ? `.${String(p)}` : String(p);
  return s;
}

/** Schema issues as ConfigIssues, their paths under `root`. */
export function toIssues(issues: readonly IssueLike[], root: string): ConfigIssue[] {
  return issues.map((i) => ({ path: formatPath(root, i.path), message: i.message }));
}

function issueLines(issues: readonly ConfigIssue[]): string {
  return issues.map((i) => `${i.path || '(root)'}: ${i.message}`).join('\n');
}

/** Schema issues as text, one "path: message" line each, their paths under `root`. */
export function formatIssues(issues: readonly IssueLike[], root: string): string {
  return issueLines(toIssues(issues, root));
}

export class ConfigError extends Error {
  override name = 'ConfigError';
  readonly issues: readonly ConfigIssue[];
  constructor(issues: readonly ConfigIssue[]) {
    super(issueLines(issues));
    this.issues = issues;
  }
}

/** The path segments of a formatted path: "task.fitness.terms[1].term" -> task, fitness, terms, 1, term. */
export function pathSegments(path: string): string[] {
  return path ? path.replace(/\[(\d+)\]/g, '.$1').split('.') : [];
}
