/**
 * "Watch a walker": a run file that ships with the page (examples/walker.json, made by
 * `npm run headless`), stored in the runs library once and replayed at its best candidate, so a
 * visitor sees what evolution found before running anything. Its replay is a real re-simulation
 * checked against the file's record, like any imported run.
 */
import type { RunStore } from '../store/run-store.ts';
import { fetchRunText, importRunText } from './import-run.ts';

export const WALKER_NAME = 'Watch a walker';

export interface WalkerReplay {
  id: string;
  generation: number;
  candidate: number;
}

/** Stores the walker run unless the library already has it, and names its best candidate. */
export async function storeWalker(store: RunStore, url: string, fetchFn?: typeof fetch): Promise<WalkerReplay> {
  const text = await fetchRunText(url, fetchFn);
  const outcome = await importRunText(store, text, { source: 'walker.json', name: WALKER_NAME, confirmDuplicate: () => false });
  const id = outcome.kind === 'imported' ? outcome.id : outcome.duplicateOf[0].id;
  const best = outcome.run.best[0];
  if (!best) throw new Error('the walker run has no best candidate');
  return { id, generation: best.generation, candidate: best.candidate };
}
