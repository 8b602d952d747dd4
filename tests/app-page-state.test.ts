// The page's state record (src/app/model/page-state.ts): one update path that writes what
// differs and tells exactly the subscribers of the fields that changed.
import { describe, expect, it } from 'vitest';
import { createPageState, INITIAL_PAGE_STATE, type PageKey } from '../src/app/model/page-state.ts';

describe('page state', () => {
  it('starts from the initial record, with overrides', () => {
    expect(createPageState().state).toEqual(INITIAL_PAGE_STATE);
    expect(createPageState({ runWorkers: 3 }).state).toEqual({ ...INITIAL_PAGE_STATE, runWorkers: 3 });
  });

  it('calls a subscriber once per update that changes one of its fields, with the changed fields', () => {
    const page = createPageState();
    const heard: { busy: boolean; pending: boolean; changed: PageKey[] }[] = [];
    page.subscribe(['busy', 'pendingStart'], (s, changed) =>
      heard.push({ busy: s.busy, pending: s.pendingStart, changed: [...changed].sort() }),
    );
    page.update({ busy: true, pendingStart: true, evaluations: 4 });
    page.update({ busy: true }); // no change: not heard
    page.update({ evaluations: 5 }); // not its field: not heard
    page.update({ pendingStart: false });
    expect(heard).toEqual([
      { busy: true, pending: true, changed: ['busy', 'evaluations', 'pendingStart'] },
      { busy: true, pending: false, changed: ['pendingStart'] },
    ]);
    expect(page.state.evaluations).toBe(5);
  });

  it('gives a new record after a change and keeps the old one as it was', () => {
    const page = createPageState();
    const before = page.state;
    page.update({ completedBest: 0.5 });
    expect(before.completedBest).toBeNull();
    expect(page.state.completedBest).toBe(0.5);
    page.update({ completedBest: 0.5 });
    const same = page.state;
    page.update({ completedBest: 0.5 });
    expect(page.state).toBe(same);
  });

  it('tells subscribers in subscription order, and stops after unsubscribe', () => {
    const page = createPageState();
    const order: string[] = [];
    const offA = page.subscribe(['glLost'], () => order.push('a'));
    page.subscribe(['glLost', 'replayOpen'], () => order.push('b'));
    page.update({ glLost: true });
    offA();
    page.update({ glLost: false });
    page.update({ replayOpen: true });
    expect(order).toEqual(['a', 'b', 'b', 'b']);
  });

  it('refuses a field the record does not have, and changes nothing', () => {
    const page = createPageState();
    let calls = 0;
    page.subscribe(['busy'], () => calls++);
    expect(() => page.update({ busy: true, replayOpn: true } as never)).toThrow('page state: no field "replayOpn"');
    expect(page.state).toEqual(INITIAL_PAGE_STATE);
    expect(calls).toBe(0);
  });
});
