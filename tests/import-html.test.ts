/** `?run=` pointing at a web page: one clear line saying so, and nothing stored. */
import 'fake-indexeddb/auto';
import { describe, expect, it } from 'vitest';
import { openRunStore } from '../src/app/store/idb-run-store.ts';
import { importRunText, ImportError } from '../src/app/runs/import-run.ts';

describe('import of a web page', () => {
  it('says it is a web page, not a run file, and stores nothing', async () => {
    const store = await openRunStore('import-html');
    const page = '<!doctype html>\n<html><head><title>walker.json · GitHub</title></head><body>…</body></html>';
    const err = await importRunText(store, page, {
      source: 'https://github.com/x/y/blob/main/walker.json',
      confirmDuplicate: () => false,
    }).catch((e) => e);
    expect(err).toBeInstanceOf(ImportError);
    expect(err.message).toBe(
      'https://github.com/x/y/blob/main/walker.json is a web page (HTML), not a run file: link to the .json file itself (on GitHub, its "Raw" address).',
    );
    expect(await store.listRuns()).toEqual([]);
    store.close();
  });
});
