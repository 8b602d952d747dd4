/**
 * Run names and identities. A run's identity (createdAt + seed + a hash of its config) is what
 * makes two stored runs "the same run": the same file imported twice, or an export re-imported.
 * Names are only labels: a clash gets a " (2)", " (3)" ... suffix rather than an error.
 */
import { hashString } from '../../core/util/hash.ts';
import type { RunFile } from '../../core/runfile/index.ts';

export function runIdentity(run: Pick<RunFile, 'createdAt' | 'seed' | 'config'>): string {
  return `${run.createdAt}|${run.seed}|${hashString(stableJson(run.config))}`;
}

/** e.g. "walk-thesis · torque · seed 42". */
export function defaultRunName(run: Pick<RunFile, 'seed' | 'config'>): string {
  return `${run.config.task.preset} · ${run.config.task.encoding.name} · seed ${run.seed}`;
}

/** `name`, or `name (2)`, `name (3)` ... whichever is not in `taken`. A trailing " (n)" is replaced, not stacked. */
export function uniqueName(name: string, taken: ReadonlySet<string>): string {
  if (!taken.has(name)) return name;
  const base = name.replace(/ \(\d+\)$/, '');
  for (let n = 2; ; n++) {
    const candidate = `${base} (${n})`;
    if (!taken.has(candidate)) return candidate;
  }
}

/** JSON with object keys sorted, so the identity does not depend on key order. */
export function stableJson(x: unknown): string {
  return JSON.stringify(x, (_k, v) => {
    if (v && typeof v === 'object' && !Array.isArray(v)) {
      const out: Record<string, unknown> = {};
      for (const k of Object.keys(v).sort()) out[k] = (v as Record<string, unknown>)[k];
      return out;
    }
    return v;
  });
}
