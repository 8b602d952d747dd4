/**
 * The result collector and chunking rule the pool and the farm share (src/workers/evaluator.ts):
 * results land at their index whatever order chunks arrive in, onResult sees each genome once
 * (also when a result is discarded and simulated again), checks hold the call open, and an
 * aborted or failed call settles once and ignores what comes after.
 */
import { describe, expect, it } from 'vitest';
import { chunkSize, Collector, spans } from '../src/workers/evaluator.ts';

describe('Collector', () => {
  it('resolves in genome order once every chunk is in, whatever order they came in', async () => {
    const seen: number[] = [];
    const c = new Collector<string>(5, { onResult: (i) => seen.push(i) });
    expect(c.take(3, ['d', 'e'])).toBe(true);
    expect(c.done).toBe(false);
    c.take(0, ['a', 'b', 'c']);
    expect(await c.promise).toEqual(['a', 'b', 'c', 'd', 'e']);
    expect(seen).toEqual([3, 4, 0, 1, 2]);
    // A chunk answered twice after the call settled is ignored.
    expect(c.take(0, ['x'])).toBe(false);
    expect(await c.promise).toEqual(['a', 'b', 'c', 'd', 'e']);
  });

  it('a reopened chunk is needed again, and its new result is reported to onResult only once', async () => {
    const seen: Array<[number, string]> = [];
    const c = new Collector<string>(2, { onResult: (i, r) => seen.push([i, r]) });
    const release = c.hold();
    c.take(0, ['lie', 'b']);
    c.reopen(0, 1);
    release();
    expect(c.done).toBe(false);
    c.take(0, ['a']);
    expect(await c.promise).toEqual(['a', 'b']);
    expect(seen).toEqual([
      [0, 'lie'],
      [1, 'b'],
    ]);
  });

  it('a hold keeps a complete call open until it is released', async () => {
    const c = new Collector<number>(1);
    const release = c.hold();
    c.take(0, [7]);
    expect(c.done).toBe(false);
    release();
    release(); // twice is once
    expect(await c.promise).toEqual([7]);
  });

  it('an abort rejects with an AbortError carrying the reason, tells the owner once, and ignores later results', async () => {
    const ctl = new AbortController();
    const settled: unknown[] = [];
    const c = new Collector<number>(2, { signal: ctl.signal, onSettle: (e) => settled.push(e) });
    c.take(0, [1]);
    ctl.abort(new Error('stopped'));
    await expect(c.promise).rejects.toMatchObject({ name: 'AbortError', message: 'stopped' });
    expect(c.take(1, [2])).toBe(false);
    expect(settled).toHaveLength(1);
    expect((settled[0] as Error).name).toBe('AbortError');
  });

  it('an onResult that throws fails the call with its error', async () => {
    const c = new Collector<number>(2, {
      onResult: () => {
        throw new Error('display broke');
      },
    });
    expect(c.take(0, [1, 2])).toBe(false);
    await expect(c.promise).rejects.toThrow('display broke');
  });

  it('refuses results outside the call', () => {
    const c = new Collector<number>(2);
    expect(() => c.take(1, [1, 2])).toThrow(/genomes 1-2 of a call with 2/);
  });

  it('an empty call resolves at once', async () => {
    expect(await new Collector<number>(0).promise).toEqual([]);
  });
});

describe('chunking rule', () => {
  it('about four chunks per slot, at least one genome (or the minimum) each', () => {
    expect(chunkSize(16, 2)).toBe(2);
    expect(chunkSize(17, 2)).toBe(3);
    expect(chunkSize(5, 0)).toBe(2); // no slot seen yet counts as one
    expect(chunkSize(3, 4)).toBe(1);
    expect(chunkSize(3, 4, 2)).toBe(2);
  });

  it('spans cover every genome once, in order, the last one shorter', () => {
    expect(spans(7, 3)).toEqual([
      { start: 0, count: 3 },
      { start: 3, count: 3 },
      { start: 6, count: 1 },
    ]);
    expect(spans(0, 3)).toEqual([]);
    expect(() => spans(4, 0)).toThrow(/chunk size must be a whole number >= 1/);
  });
});
