// A failed save is not the end of saving: with IndexedDB writes failing as a full quota makes
// them fail (QuotaExceededError from the store's own add/put) for a few generations mid-run, the
// page says what is stored, keeps evolving, writes every missing generation once storage works
// again and says so; after a reload the stored run has every generation the page completed.
import { expect, test } from '@playwright/test';
import { pauseSettled, startRun, waitForGenerations, waitIdle, watchConsole } from './helpers.ts';

const RUN = { population: 4, elitism: 1, generations: 8, episodeSeconds: 1, workers: 1, speed: 'Max' } as const;

test('saves fail for a while (quota) and recover: nothing is lost, and the messages count what is stored', async ({
  page,
}) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  // The quota as the browser enforces it: every write of the store fails while `__full` is set.
  await page.addInitScript(() => {
    const w = window as unknown as { __full: boolean };
    w.__full = false;
    for (const method of ['add', 'put'] as const) {
      const original = IDBObjectStore.prototype[method];
      IDBObjectStore.prototype[method] = function (this: IDBObjectStore, ...args: [unknown, IDBValidKey?]) {
        if (w.__full) throw new DOMException('The quota has been exceeded.', 'QuotaExceededError');
        return original.apply(this, args);
      };
    }
  });
  await page.goto('./');
  await expect(page.getByTestId('import-run')).toBeAttached();
  await startRun(page, RUN);
  // Storage fills while the run stands still after its second generation, so the generation that
  // first fails is known (whatever the machine's speed) and the run has generations left after it.
  const stored = await pauseSettled(page, 2);
  await page.evaluate(() => ((window as unknown as { __full: boolean }).__full = true));
  await page.locator('#pause').click();
  const messages = page.locator('#messages');
  await expect(messages).toContainText(
    /Generation \d+ could not be saved: Storage is full.*So far the stored run has generations 0-\d+; saving is retried/,
  );
  const text = (await messages.textContent()) ?? '';
  const [, failed, last] = /Generation (\d+) could not be saved: .*So far the stored run has generations 0-(\d+)/.exec(
    text,
  )!;
  expect(Number(failed)).toBe(stored);
  expect(Number(last)).toBe(stored - 1);
  // Two generations evolve while nothing can be stored (the run has generations to spare after them).
  expect(stored + 2).toBeLessThan(RUN.generations);
  await waitForGenerations(page, stored + 2);
  await page.evaluate(() => ((window as unknown as { __full: boolean }).__full = false));
  await expect(messages).toContainText(/Saving works again: all \d+ generations of this run are stored/);
  await waitIdle(page);
  await page.reload();
  const row = page.getByTestId('run-row').first();
  await expect(row.getByTestId('run-generations')).toHaveText(String(RUN.generations));
  await expect(row.getByTestId('run-status')).toHaveText('complete');
  expect(errors.filter((e) => !/quota|storage is full/i.test(e))).toEqual([]);
});
