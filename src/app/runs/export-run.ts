/**
 * Export: the download is exactly the run-file JSON `npm run headless` writes
 * (`serializeRunFile` of the reassembled run), so an exported file replays with `--replay`.
 */
import { serializeRunFile } from '../../core/runfile/index.ts';
import type { RunStore } from '../store/run-store.ts';

/** A file name from a run name: letters, digits, dot, dash and underscore only. */
export function exportFileName(name: string): string {
  const base = name
    .normalize('NFKD')
    .replace(/[^\w.-]+/g, '-')
    .replace(/-+/g, '-')
    .replace(/^-|-$/g, '')
    .slice(0, 80);
  return `${base || 'run'}.json`;
}

export async function exportRun(store: RunStore, id: string, name: string, doc: Document): Promise<string> {
  const text = serializeRunFile(await store.getRun(id));
  const url = URL.createObjectURL(new Blob([text], { type: 'application/json' }));
  const a = doc.createElement('a');
  a.href = url;
  a.download = exportFileName(name);
  a.hidden = true;
  doc.body.append(a);
  a.click();
  a.remove();
  // Revoking at once can cancel the download in some browsers; a minute is plenty.
  setTimeout(() => URL.revokeObjectURL(url), 60_000);
  return a.download;
}
