// Importing run files: validation before any write, size limits, duplicates, fetch errors.
import 'fake-indexeddb/auto';
import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import { openRunStore } from '../src/app/store/idb-run-store.ts';
import type { RunStore } from '../src/app/store/run-store.ts';
import { fetchRunText, importRunText, ImportError, nameFromSource, readRunFile } from '../src/app/runs/import-run.ts';
import { RUN_VERSION, serializeRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { exportFileName } from '../src/app/runs/export-run.ts';
import { smallRun } from './replay-small-run.ts';

let run: RunFile;
let text: string;
beforeAll(async () => {
  run = await smallRun({ generations: 2 });
  text = serializeRunFile(run);
});

let n = 0;
const stores: RunStore[] = [];
async function storeWithOneRun() {
  const store = await openRunStore(`import-${++n}`);
  stores.push(store);
  const existing = await importRunText(store, text, { source: 'first.json', confirmDuplicate: () => true });
  if (existing.kind !== 'imported') throw new Error('setup failed');
  return { store, existingId: existing.id };
}
afterEach(() => {
  while (stores.length) stores.pop()!.close();
});

const never = () => {
  throw new Error('no duplicate expected');
};

async function refused(store: RunStore, body: string, source: string, message: RegExp) {
  const before = await store.listRuns();
  const snapshot = await Promise.all(before.map((r) => store.getRun(r.id).then(serializeRunFile)));
  const err = await importRunText(store, body, { source, confirmDuplicate: never }).then(
    () => null,
    (e: unknown) => e,
  );
  expect(err).toBeInstanceOf(ImportError);
  expect((err as Error).message).toMatch(message);
  expect((err as Error).message).toContain(source);
  expect(await store.listRuns()).toEqual(before);
  expect(await Promise.all(before.map((r) => store.getRun(r.id).then(serializeRunFile)))).toEqual(snapshot);
}

describe('run import', () => {
  it('stores a valid file so that exporting it gives back the very same text', async () => {
    const { store, existingId } = await storeWithOneRun();
    expect(serializeRunFile(await store.getRun(existingId))).toBe(text);
    const [s] = await store.listRuns();
    expect(s).toMatchObject({ name: 'first', generations: 2, task: 'reach', encoding: 'torque' });
  });

  it('refuses a truncated file and keeps the stored runs', async () => {
    const { store } = await storeWithOneRun();
    await refused(store, text.slice(0, Math.floor(text.length / 2)), 'cut.json', /truncated/);
  });

  it('refuses a file whose log contradicts it (the stats of a generation edited), naming the field, and keeps the stored runs', async () => {
    const { store } = await storeWithOneRun();
    const edited = JSON.parse(text) as { generations: { stats: { mean: number } }[] };
    edited.generations[1].stats.mean += 0.125;
    await refused(store, JSON.stringify(edited), 'edited.json', /^edited\.json: generations\[1\]\.stats/);
  });

  it('refuses a file from a newer version, naming the version', async () => {
    const { store } = await storeWithOneRun();
    await refused(store, text.replace(`"version":${RUN_VERSION}`, '"version":7'), 'future.json', /version 7 is newer/);
  });

  it('refuses a file whose log does not add up, naming the field', async () => {
    const { store } = await storeWithOneRun();
    const bad = JSON.parse(text);
    bad.generations[1].fitness.pop();
    await refused(store, JSON.stringify(bad), 'short.json', /generations\[1\]\.fitness/);
  });

  it('refuses something that is not a run file', async () => {
    const { store } = await storeWithOneRun();
    await refused(store, '{"hello": "world"}', 'other.json', /not a ragdoll-ga run file/);
    await refused(store, 'garbage', 'garbage.json', /not valid JSON/);
    await refused(store, '', 'empty.json', /empty/);
  });

  it('refuses an oversized file before reading or parsing it', async () => {
    const { store } = await storeWithOneRun();
    let read = false;
    const file = {
      name: 'huge.json',
      size: 60 * 1024 * 1024,
      text: async () => {
        read = true;
        return text;
      },
    };
    await expect(readRunFile(file)).rejects.toThrow(
      /huge\.json is 60\.0 MB; run files larger than 50\.0 MB are refused/,
    );
    expect(read).toBe(false);
    const err = await importRunText(store, text, {
      source: 'small-limit.json',
      confirmDuplicate: never,
      maxBytes: 100,
    }).catch((e: unknown) => e);
    expect(err).toBeInstanceOf(ImportError);
    expect((err as Error).message).toMatch(/larger than 100 bytes/);
    expect(await store.listRuns()).toHaveLength(1);
  });

  it('asks before storing the same run again, and keeps both under distinct names when told to', async () => {
    const { store, existingId } = await storeWithOneRun();
    let asked: string[] = [];
    const skipped = await importRunText(store, text, {
      source: 'first.json',
      confirmDuplicate: (ex) => {
        asked = ex.map((r) => r.id);
        return false;
      },
    });
    expect(skipped.kind).toBe('skipped');
    expect(asked).toEqual([existingId]);
    expect(await store.listRuns()).toHaveLength(1);
    const kept = await importRunText(store, text, { source: 'first.json', confirmDuplicate: () => true });
    expect(kept.kind).toBe('imported');
    expect(kept.kind === 'imported' && kept.name).toBe('first (2)');
    expect((await store.listRuns()).map((r) => r.name).sort()).toEqual(['first', 'first (2)']);
  });

  it('fetches a shared run, and names the problem when it cannot', async () => {
    const ok = await fetchRunText('https://example.test/r.json', async () => new Response(text));
    expect(ok).toBe(text);
    await expect(
      fetchRunText(
        'https://example.test/missing.json',
        async () => new Response('nope', { status: 404, statusText: 'Not Found' }),
      ),
    ).rejects.toThrow(/missing\.json could not be fetched: HTTP 404 Not Found/);
    await expect(
      fetchRunText('https://example.test/x.json', async () => {
        throw new TypeError('Failed to fetch');
      }),
    ).rejects.toThrow(/could not be fetched \(Failed to fetch\).*CORS/);
    // A body that keeps coming is cut off at the limit, not buffered whole.
    let pulled = 0;
    const endless = new ReadableStream<Uint8Array>({
      pull(c) {
        pulled++;
        c.enqueue(new Uint8Array(1024));
      },
    });
    await expect(
      fetchRunText('https://example.test/endless.json', async () => new Response(endless), 10_000),
    ).rejects.toThrow(/larger than 9\.8 KB/);
    expect(pulled).toBeLessThan(20);
  });

  it('derives names from file names and URLs, and safe file names from run names', () => {
    expect(nameFromSource('walk-42.json')).toBe('walk-42');
    expect(nameFromSource('https://host/a/b/my%20run.json?dl=1#x')).toBe('my run');
    expect(nameFromSource('https://host/')).toBe('host');
    expect(exportFileName('reach · torque · seed 11 (2)')).toBe('reach-torque-seed-11-2.json');
    expect(exportFileName('···')).toBe('run.json');
  });
});
