// A run that cannot be saved says so: without IndexedDB, and while the run database is held up
// by another tab (a newer version of the page waiting for an older tab to let go). The tab
// holding the old version is told its database was upgraded elsewhere.
import { expect, test, type Page } from '@playwright/test';
import { startRun, waitIdle, watchConsole } from './helpers.ts';

const RUN = { population: 4, elitism: 1, generations: 1, episodeSeconds: 1, workers: 1, speed: 'Max' } as const;

function messages(page: Page) {
  return page.locator('#messages');
}

test('without IndexedDB a run goes on and the page says it is not saved', async ({ page }) => {
  const errors = watchConsole(page);
  await page.addInitScript(() => {
    Object.defineProperty(window, 'indexedDB', { value: undefined });
  });
  await page.goto('./');
  await expect(page.locator('.runs-unavailable')).toContainText('Runs cannot be saved in this browser');
  await startRun(page, RUN);
  await expect(messages(page)).toContainText('This run is not being saved: This browser offers no IndexedDB');
  await waitIdle(page);
  await expect(page.getByTestId('generation')).toHaveText('1');
  expect(errors).toEqual([]);
});

test('a run started while the store is held up by another tab is reported unsaved; once free, runs are saved', async ({
  context,
}) => {
  test.setTimeout(120_000);
  // The old tab: the page, plus a connection that ignores upgrade requests (as an old page
  // without a versionchange handler would), so a newer version cannot open the database.
  const old = await context.newPage();
  await old.goto('./');
  await expect(old.getByTestId('import-run')).toBeAttached();
  await old.evaluate(
    () =>
      new Promise<void>((resolve, reject) => {
        const req = indexedDB.open('ragdoll-ga');
        req.onsuccess = () => {
          (window as unknown as { held: IDBDatabase }).held = req.result;
          resolve();
        };
        req.onerror = () => reject(req.error);
      }),
  );

  // The new tab asks for the next database version, like a newer build of the page would.
  const page = await context.newPage();
  const errors = watchConsole(page);
  await page.addInitScript(() => {
    const open = IDBFactory.prototype.open;
    IDBFactory.prototype.open = function (this: IDBFactory, name: string, version?: number) {
      return open.call(this, name, name === 'ragdoll-ga' && version !== undefined ? version + 1 : version);
    };
  });
  await page.goto('./');
  await expect(messages(page)).toContainText('waiting for another tab of this page');
  // The old tab's page let go of the database at once, and says so.
  await expect(messages(old)).toContainText('upgraded in another tab');

  await startRun(page, RUN);
  await expect(messages(page)).toContainText('This run is not being saved: the run database has not opened yet');
  await waitIdle(page);
  await expect(page.getByTestId('generation')).toHaveText('1');
  expect(await page.evaluate(() => window.__ragdoll!.storeId)).toBeNull();

  // The old connection closes: the upgrade goes through, the library appears, the next run is saved.
  await old.evaluate(() => (window as unknown as { held: IDBDatabase }).held.close());
  await expect(page.getByTestId('import-run')).toBeAttached();
  await startRun(page, RUN);
  await waitIdle(page);
  await expect(page.getByTestId('run-row')).toHaveCount(1);
  await expect(page.getByTestId('run-row').first().getByTestId('run-status')).toHaveText('complete');
  await expect(messages(page)).not.toContainText('not being saved');
  expect(errors).toEqual([]);
});
