// Two tabs on the same stored runs: what one tab does is seen by the other after a refresh, and
// acting on a run another tab deleted gives a clear message instead of corrupting anything.
import { expect, test } from '@playwright/test';
import { tempDir } from './helpers.ts';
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
