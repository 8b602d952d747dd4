/**
 * Two ways in: the file input (`data-testid="import-run"`) and a file dropped anywhere on
 * the page (`?run=<url>` is share/links.ts's). Both end in `importRunText`, whose
 * refusals (and store errors) are shown in the message area; nothing is stored on failure.
 */
import type { RunStore, RunSummary } from '../store/run-store.ts';
import { importRunText, readRunFile, type ImportOutcome } from './import-run.ts';
import { errorText, type MessageArea } from './messages.ts';

/** Links (`?run=<url>`) are opened by share/links.ts, which imports through importRunText too. */
export type ImportUi = Record<string, never>;

export function wireImports(opts: {
  input: HTMLInputElement;
  dropTarget: HTMLElement;
  store: RunStore;
  messages: MessageArea;
  onImported(outcome: ImportOutcome & { kind: 'imported' }): void | Promise<void>;
}): ImportUi {
  const { input, dropTarget, store, messages } = opts;

  const askDuplicate = (existing: RunSummary[]) =>
    messages.ask(
      `This run is already stored as "${existing.map((r) => r.name).join('", "')}". Import another copy under a new name?`,
      [
        { label: 'Keep both', value: true },
        { label: 'Skip', value: false },
      ],
    );

  const run = async (source: string, getText: () => Promise<string>): Promise<ImportOutcome | null> => {
    messages.show('info', `Importing ${source} ...`);
    try {
      const text = await getText();
      const outcome = await importRunText(store, text, { source, confirmDuplicate: askDuplicate });
      if (outcome.kind === 'skipped') {
        messages.show('info', `Not imported: ${source} is already stored.`);
      } else {
        const g = outcome.run.generations.length;
        messages.show('success', `Imported "${outcome.name}" (${g} generation${g === 1 ? '' : 's'}).`);
        await opts.onImported(outcome);
      }
      return outcome;
    } catch (e) {
      messages.show('error', `Import refused: ${errorText(e)}\nStored runs are unchanged.`);
      return null;
    }
  };

  input.addEventListener('change', async () => {
    const files = Array.from(input.files ?? []);
    // Reset so choosing the same file again fires another change.
    input.value = '';
    for (const f of files) await run(f.name, () => readRunFile(f));
  });

  // Drops anywhere on the page: the browser would otherwise navigate to the dropped file.
  const hasFiles = (e: DragEvent) => Array.from(e.dataTransfer?.types ?? []).includes('Files');
  dropTarget.addEventListener('dragover', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy';
    dropTarget.classList.add('runs-dragging');
  });
  dropTarget.addEventListener('dragleave', (e) => {
    if (e.target === dropTarget || e.relatedTarget === null) dropTarget.classList.remove('runs-dragging');
  });
  dropTarget.addEventListener('drop', async (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    dropTarget.classList.remove('runs-dragging');
    for (const f of Array.from(e.dataTransfer?.files ?? [])) await run(f.name, () => readRunFile(f));
  });

  return {};
}
