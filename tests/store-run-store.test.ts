// The IndexedDB run store, on fake-indexeddb (a spec-following in-memory IndexedDB).
import 'fake-indexeddb/auto';
import { afterEach, describe, expect, it } from 'vitest';
import { openDB } from 'idb';
import { openRunStore } from '../src/app/store/idb-run-store.ts';
import { StoreError, type RunStore } from '../src/app/store/run-store.ts';
import { sampleRun, sampleGeneration, sampleBest } from './store-fixtures.ts';
import { serializeRunFile } from '../src/core/runfile/index.ts';

let n = 0;
const opened: RunStore[] = [];
async function freshStore(name = `test-${++n}`, opts = {}) {
  const s = await openRunStore(name, opts);
  opened.push(s);
  return { store: s, name };
}
afterEach(() => {
  while (opened.length) opened.pop()!.close();
});

async function expectStoreError(p: Promise<unknown>, code: string, text?: RegExp) {
  const err = await p.then(
    () => null,
    (e: unknown) => e,
  );
  expect(err).toBeInstanceOf(StoreError);
  expect((err as StoreError).code).toBe(code);
  if (text) expect((err as StoreError).message).toMatch(text);
  return err as StoreError;
}

describe('run store', () => {
  it('reassembles a stored run into exactly the same run file', async () => {
    const { store } = await freshStore();
    const run = sampleRun({ seed: 7, generations: 3 });
    const id = await store.createRun(run);
    const back = await store.getRun(id);
    expect(back).toEqual(run);
    expect(serializeRunFile(back)).toBe(serializeRunFile(run));
    // Key order too: a byte-for-byte export needs it whatever the serializer does.
    expect(JSON.stringify(back)).toBe(JSON.stringify(run));
  });

  it('appends generations one transaction at a time and keeps the header current', async () => {
    const { store } = await freshStore();
    const full = sampleRun({ seed: 3, generations: 3 });
    const id = await store.createRun({ ...full, generations: [], best: [], status: 'running' });
    for (const g of full.generations) {
      await store.appendGeneration(
        id,
        g,
        sampleBest(g.index),
        g.index === 2 ? 'complete' : 'running',
        g.index === 2 ? 'generations' : null,
      );
    }
    const back = await store.getRun(id);
    expect(back.generations).toEqual(full.generations);
    expect(back.status).toBe('complete');
    expect(back.stopReason).toBe('generations');
    expect(back.best).toEqual(sampleBest(2));
    const [s] = await store.listRuns();
    expect(s).toMatchObject({ id, generations: 3, status: 'complete', task: 'reach', encoding: 'torque' });
    expect(s.best).toBe(Math.max(...full.generations.map((g) => g.stats.best), ...sampleBest(2).map((b) => b.fitness)));
  });

  it('refuses a generation that is already stored or not the next one, and changes nothing', async () => {
    const { store } = await freshStore();
    const run = sampleRun({ seed: 1, generations: 2 });
    const id = await store.createRun(run);
    const before = serializeRunFile(await store.getRun(id));
    await expectStoreError(
      store.appendGeneration(id, sampleGeneration(1, 99), [], 'running', null),
      'conflict',
      /Generation 1 .* already stored/,
    );
    await expectStoreError(
      store.appendGeneration(id, sampleGeneration(5, 99), [], 'running', null),
      'conflict',
      /must be saved in order/,
    );
    expect(serializeRunFile(await store.getRun(id))).toBe(before);
  });

  it('records how a run ended in the header and the summary together', async () => {
    const { store } = await freshStore();
    const full = sampleRun({ seed: 6, generations: 2 });
    const id = await store.createRun({ ...full, generations: [], best: [], status: 'running' });
    await store.appendGeneration(id, full.generations[0], sampleBest(0), 'running', null);
    await store.setStatus(id, 'stopped', 'aborted', 1);
    const back = await store.getRun(id);
    expect(back.status).toBe('stopped');
    expect(back.stopReason).toBe('aborted');
    expect(back.generations).toEqual([full.generations[0]]);
    expect(back.best).toEqual(sampleBest(0));
    expect((await store.listRuns())[0]).toMatchObject({ id, status: 'stopped', generations: 1 });
    // A stopped run goes on: the next generation is accepted and the status follows it.
    await store.appendGeneration(id, full.generations[1], sampleBest(1), 'running', null);
    expect((await store.listRuns())[0]).toMatchObject({ status: 'running', generations: 2 });
  });

  it('leaves the status alone when the run has moved on elsewhere, or is gone', async () => {
    const { store } = await freshStore();
    const id = await store.createRun(sampleRun({ seed: 8, generations: 2 }));
    const before = serializeRunFile(await store.getRun(id));
    await expectStoreError(store.setStatus(id, 'stopped', 'aborted', 1), 'conflict', /has 2 stored generations, not 1/);
    expect(serializeRunFile(await store.getRun(id))).toBe(before);
    expect((await store.listRuns())[0].status).toBe('running');
    await expectStoreError(store.setStatus('nope', 'stopped', 'aborted'), 'not-found');
  });

  it('lets only one of two tabs store the same generation', async () => {
    const { store: tabA, name } = await freshStore();
    const { store: tabB } = await freshStore(name);
    const id = await tabA.createRun(sampleRun({ seed: 2, generations: 1 }));
    const a = sampleGeneration(1, 10),
      b = sampleGeneration(1, 20);
    const outcomes = await Promise.allSettled([
      tabA.appendGeneration(id, a, [], 'running', null),
      tabB.appendGeneration(id, b, [], 'running', null),
    ]);
    expect(outcomes.filter((o) => o.status === 'fulfilled')).toHaveLength(1);
    const failed = outcomes.find((o) => o.status === 'rejected') as PromiseRejectedResult;
    expect(failed.reason).toBeInstanceOf(StoreError);
    expect(failed.reason.code).toBe('conflict');
    const stored = await tabB.getRun(id);
    expect(stored.generations).toHaveLength(2);
    expect([a, b]).toContainEqual(stored.generations[1]);
  });

  it('rolls back the generation record when the header update fails', async () => {
    const { store } = await freshStore();
    const id = await store.createRun(sampleRun({ seed: 4, generations: 1 }));
    const before = serializeRunFile(await store.getRun(id));
    // A function cannot be structured-cloned: the header put fails after the generation add was issued.
    const badBest = [{ ...sampleBest(1)[0], genome: (() => 'x') as unknown as string }];
    await expectStoreError(store.appendGeneration(id, sampleGeneration(1, 5), badBest, 'running', null), 'invalid');
    expect(serializeRunFile(await store.getRun(id))).toBe(before);
    // The index is still free: nothing half-written blocks the next save.
    await store.appendGeneration(id, sampleGeneration(1, 5), sampleBest(1, 5), 'running', null);
    expect((await store.getRun(id)).generations).toHaveLength(2);
  });

  it('turns a quota error into a clear StoreError and keeps the stored run', async () => {
    const { store } = await freshStore();
    const id = await store.createRun(sampleRun({ seed: 5, generations: 1 }));
    const before = serializeRunFile(await store.getRun(id));
    // Simulates a full disk: the browser fails the write with a QuotaExceededError.
    const proto = globalThis.IDBObjectStore.prototype;
    const realPut = proto.put;
    proto.put = function () {
      throw new DOMException('The quota has been exceeded.', 'QuotaExceededError');
    };
    try {
      const err = await expectStoreError(
        store.appendGeneration(id, sampleGeneration(1, 5), sampleBest(1, 5), 'running', null),
        'quota',
        /Storage is full/,
      );
      expect(err.message).toMatch(/generation 1/);
    } finally {
      proto.put = realPut;
    }
    expect(serializeRunFile(await store.getRun(id))).toBe(before);
  });

  it('renames, lists newest first, and gives clashing names a suffix', async () => {
    const { store } = await freshStore();
    const older = await store.createRun(
      sampleRun({ seed: 1, generations: 1, createdAt: '2024-01-01T00:00:00.000Z' }),
      'mine',
    );
    const newer = await store.createRun(
      sampleRun({ seed: 2, generations: 1, createdAt: '2025-01-01T00:00:00.000Z' }),
      'mine',
    );
    const third = await store.createRun(
      sampleRun({ seed: 3, generations: 1, createdAt: '2023-01-01T00:00:00.000Z' }),
      'mine',
    );
    expect((await store.listRuns()).map((r) => [r.id, r.name])).toEqual([
      [newer, 'mine (2)'],
      [older, 'mine'],
      [third, 'mine (3)'],
    ]);
    await store.renameRun(older, '  walking champion ');
    expect((await store.listRuns()).find((r) => r.id === older)?.name).toBe('walking champion');
    await expectStoreError(store.renameRun(older, '   '), 'invalid', /empty/);
    await expectStoreError(store.renameRun('nope', 'x'), 'not-found');
  });

  it('finds the same run imported before', async () => {
    const { store } = await freshStore();
    const run = sampleRun({ seed: 9, generations: 2 });
    expect(await store.findSameRun!(run)).toEqual([]);
    const id = await store.createRun(run);
    expect((await store.findSameRun!(run)).map((r) => r.id)).toEqual([id]);
    expect(await store.findSameRun!({ ...run, seed: 10 })).toEqual([]);
    expect(
      await store.findSameRun!({ ...run, config: { ...run.config, ga: { ...run.config.ga, population: 5 } } }),
    ).toEqual([]);
  });

  it('deletes a run with all its generations and leaves the others alone', async () => {
    const { store, name } = await freshStore();
    const keep = await store.createRun(sampleRun({ seed: 1, generations: 2 }));
    const gone = await store.createRun(sampleRun({ seed: 2, generations: 3 }));
    const kept = serializeRunFile(await store.getRun(keep));
    await store.deleteRun(gone);
    await expectStoreError(store.getRun(gone), 'not-found');
    await expectStoreError(store.deleteRun(gone), 'not-found');
    expect(serializeRunFile(await store.getRun(keep))).toBe(kept);
    const raw = await openDB(name);
    expect((await raw.getAll('generations')).map((g: { runId: string }) => g.runId)).toEqual([keep, keep]);
    raw.close();
  });

  it('reports a damaged run instead of returning a partial one', async () => {
    const { store, name } = await freshStore();
    const id = await store.createRun(sampleRun({ seed: 1, generations: 3 }));
    const raw = await openDB(name);
    await raw.delete('generations', [id, 1]);
    raw.close();
    await expectStoreError(store.getRun(id), 'corrupt', /generation 1 is missing/);
  });

  it('validates a stored run like a file: a record edited or damaged in storage is reported, not returned', async () => {
    const { store, name } = await freshStore();
    const id = await store.createRun(sampleRun({ seed: 1, generations: 3 }));
    const raw = await openDB(name);
    const row = await raw.get('generations', [id, 1]);
    row.record.fitness[0] = -4;
    await raw.put('generations', row);
    raw.close();
    await expectStoreError(store.getRun(id), 'corrupt', /is damaged: generations\[1\]\.fitness\[0\]: Too small/);
  });

  it('refuses generations that are not numbered in order when creating a run', async () => {
    const { store } = await freshStore();
    const run = sampleRun({ seed: 1, generations: 2 });
    run.generations[1] = { ...run.generations[1], index: 4 };
    await expectStoreError(store.createRun(run), 'invalid', /generations\[1\]\.index/);
    expect(await store.listRuns()).toEqual([]);
  });

  it('steps aside when another tab upgrades the database, and says so', async () => {
    let told = 0;
    const { store, name } = await freshStore(undefined, {
      onVersionChange: () => {
        told++;
      },
    });
    await store.createRun(sampleRun({ seed: 1, generations: 1 }));
    // A newer version opening elsewhere must not be blocked by this connection.
    const newer = await openDB(name, 2);
    newer.close();
    expect(told).toBe(1);
    await expectStoreError(store.listRuns(), 'unavailable', /upgraded in another tab/);
  });
});
