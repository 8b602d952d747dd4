// LatestOnly (src/app/latest-only.ts): each selection's signal aborts the one before, with an
// AbortError as its reason, and cancel() aborts the last; the pool's side of it (an aborted
// replay's episode is cancelled, ten quick selections run at most two) is tests/replay-signal.test.ts.
import { describe, expect, it } from 'vitest';
import { LatestOnly } from '../src/app/latest-only.ts';

describe('LatestOnly', () => {
  it('a new signal aborts the one before; cancel aborts the last; a fresh one after is live', () => {
    const latest = new LatestOnly();
    const signals = Array.from({ length: 10 }, () => latest.next());
    expect(signals.map((s) => s.aborted)).toEqual([...Array(9).fill(true), false]);
    expect((signals[0].reason as Error).name).toBe('AbortError');
    latest.cancel();
    expect(signals[9].aborted).toBe(true);
    latest.cancel();
    expect(latest.next().aborted).toBe(false);
  });
});
