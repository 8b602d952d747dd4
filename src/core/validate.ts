import { z } from 'zod';

/** A number schema that refuses NaN and ±Infinity (JSON cannot carry them, configs must not). */
export const finite = () => z.number().refine(Number.isFinite, 'must be a finite number');

/** Turns schema issues into one message per line, each naming the field path. */
export interface IssueLike {
  path: readonly PropertyKey[];
  message: string;
}

export function formatPath(root: string, path: readonly PropertyKey[]): string {
  let s = root;
  for (const p of path) s += typeof p === 'number' ? `[${p}]` : s ? `.${String(p)}` : String(p);
  return s || '(root)';
}

export function formatIssues(issues: readonly IssueLike[], root: string): string {
  return issues.map((i) => `${formatPath(root, i.path)}: ${i.message}`).join('\n');
}
