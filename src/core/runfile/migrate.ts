/**
 * Shapes that older run files stored and the current schema refuses, rewritten in memory before
 * the schema reads them. The input is never modified (a stored run stays as it was written);
 * each step says which files have the shape and why the rewrite replays them to the same bits.
 */
import { ENCODINGS } from '../control/encodings.ts';

const isRecord = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null && !Array.isArray(x);

/** Every encoding's own setting names (not the shared ones): what another encoding's entry may not carry. */
function ownSettings(): Map<string, ReadonlySet<string>> {
  const out = new Map<string, ReadonlySet<string>>();
  for (const [name, e] of Object.entries(ENCODINGS)) out.set(name, new Set(Object.keys(e.schema.shape)));
  return out;
}

/**
 * Versions 1-5 (every file written before each encoding had a schema of its own): a task's
 * encoding could carry another encoding's settings: the walk-thesis preset's `gait` block after
 * `--encoding balance`, robust-walk's `targetSpeed` after `--encoding gait`. Only the encoding
 * that owns a setting reads it (its controller), so those were never read; dropping them leaves
 * every simulated bit as it was. A setting that no encoding has (a misspelt name) stays, for the
 * schema to refuse by name.
 */
function dropOtherEncodingsSettings(encoding: Record<string, unknown>): Record<string, unknown> {
  const all = ownSettings();
  const mine = typeof encoding.name === 'string' ? all.get(encoding.name) : undefined;
  if (!mine) return encoding;
  const foreign = (k: string) => !mine.has(k) && [...all.values()].some((s) => s.has(k));
  if (!Object.keys(encoding).some(foreign)) return encoding;
  return Object.fromEntries(Object.entries(encoding).filter(([k]) => !foreign(k)));
}

/** The last version whose files may hold another encoding's settings, or refusals without a kind. */
const FOREIGN_SETTINGS_UNTIL = 5;

/**
 * Versions 1-5: every refused worker was refused for a result that differed from its
 * re-simulation (the only refusal the farm recorded), so the entry had no `kind`; version 6 names
 * the kind. Refusals never shaped a fitness, so the rewrite changes no simulated bit.
 */
function kindOfOlderRefusals(refused: unknown): unknown {
  if (!Array.isArray(refused) || !refused.some((r) => isRecord(r) && !('kind' in r))) return refused;
  return refused.map((r: unknown) => (isRecord(r) && !('kind' in r) ? { ...r, kind: 'differs' } : r));
}

/**
 * A run file's parsed JSON with the rewrites its version needs, as a new object where anything
 * changed (the input otherwise); anything not shaped like a run file passes through for the
 * schema to report.
 */
export function migrateRunFile(x: unknown): unknown {
  if (!isRecord(x) || typeof x.version !== 'number' || x.version > FOREIGN_SETTINGS_UNTIL) return x;
  let out = x;
  const refusedWorkers = kindOfOlderRefusals(x.refusedWorkers);
  if (refusedWorkers !== x.refusedWorkers) out = { ...out, refusedWorkers };
  const config = x.config,
    task = isRecord(config) ? config.task : undefined;
  if (!isRecord(config) || !isRecord(task) || !isRecord(task.encoding)) return out;
  const encoding = dropOtherEncodingsSettings(task.encoding);
  if (encoding === task.encoding) return out;
  return { ...out, config: { ...config, task: { ...task, encoding } } };
}
