// Two tabs on the same stored runs: what one tab does is seen by the other after a refresh,
// acting on a run another tab deleted gives a clear message instead of corrupting anything, and
// a run one tab is evolving cannot be resumed in the other (a Web Lock per run).
import { expect, test } from '@playwright/test';
import { startRun, tempDir, waitForGenerations, waitIdle } from './helpers.ts';
import { headlessRun, importFile, runRows } from './runs-helpers.ts';

test('a run deleted in one tab is reported, not resurrected, in another', async ({ context }) => {
  test.setTimeout(180_000);
  const { file } = headlessRun(tempDir('tabs'), 'shared-tabs');
  const a = await context.newPage();
  const b = await context.newPage();
  await a.goto('./');
  await b.goto('./');
  await importFile(a, file);
  await b.reload();
  await expect(runRows(b)).toHaveCount(1);

  const rowA = runRows(a).first();
  await rowA.getByRole('button', { name: 'Delete' }).click();
  await rowA.getByRole('button', { name: 'Yes, delete' }).click();
  await expect(runRows(a)).toHaveCount(0);

  // Tab b still lists it; opening it reports the deletion and changes nothing.
  await runRows(b).first().getByRole('button', { name: 'Open' }).click();
  await expect(b.getByTestId('runs-message')).toContainText('not in the store (deleted in another tab?)');
  await b.reload();
  await expect(runRows(b)).toHaveCount(0);
});

test('a run being evolved in one tab is refused at once in another, which can view it read-only', async ({
  context,
}) => {
  test.setTimeout(240_000);
  const a = await context.newPage();
  await a.goto('./');
  // Far more generations than can finish, however fast the machine (the search is not paced by
  // the 1x view): still running while the other tab tries to resume it.
  await startRun(a, {
    population: 4,
    elitism: 1,
    generations: 100_000,
    episodeSeconds: 1,
    seed: 3,
    workers: 1,
    speed: '1x',
  });
  await waitForGenerations(a, 1);

  const b = await context.newPage();
  await b.goto('./');
  await expect(runRows(b)).toHaveCount(1);
  await runRows(b).first().getByRole('button', { name: 'Resume' }).click();
  const message = b.getByTestId('runs-message');
  await expect(message).toContainText('is being evolved in another tab of this page, so it cannot be resumed here');
  // Nothing started in b.
  expect(await b.evaluate(() => window.__ragdoll?.state)).toBe('idle');
  await message.getByRole('button', { name: 'View read-only' }).click();
  await expect(b.getByTestId('run-detail')).toBeVisible();
  expect(await b.evaluate(() => window.__ragdoll?.state)).toBe('idle');

  // Once a has stopped, the lock is free and b resumes the run.
  await a.getByRole('button', { name: 'Stop', exact: true }).click();
  await waitIdle(a);
  await runRows(b).first().getByRole('button', { name: 'Resume' }).click();
  await expect
    .poll(() => b.evaluate(() => window.__ragdoll?.storeId), { timeout: 60_000 })
    .toBe(await a.evaluate(() => window.__ragdoll?.storeId));
  await b.getByRole('button', { name: 'Stop', exact: true }).click();
  await waitIdle(b);
});
