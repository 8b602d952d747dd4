// An island-model run file from `npm run headless` replays bit for bit in the page: a candidate
// of the second island, in a generation bred after a migration, is rebuilt and re-simulated.
import { expect, test } from '@playwright/test';
import { tempDir, watchConsole } from './helpers.ts';
import { headlessRun, importFile, replayCandidate, runRows } from './runs-helpers.ts';

test('an islands run file replays bit-for-bit in the browser', async ({ page }) => {
  test.setTimeout(240_000);
  const { file, run } = headlessRun(tempDir('islands'), 'islands', [
    '--population',
    '6',
    '--islands',
    '2',
    '--migrate-every',
    '1',
    '--elitism',
    '1',
  ]);
  expect(run.config.ga.islands).toEqual({ count: 2, migrateEvery: 1, migrants: 1 });
  const errors = watchConsole(page);
  await page.goto('./');
  await importFile(page, file);
  await expect(runRows(page)).toHaveCount(1);
  const g = 2,
    c = 4;
  const v = await replayCandidate(page, g, c);
  expect(v.badge).toContain('reproduced bit-for-bit');
  expect(v.recorded).toBe((run.generations[g].fitness[c] as number).toPrecision(17));
  expect(v.replayed).toBe(v.recorded);
  await expect(page.getByTestId('replayed-hash')).toHaveText(run.generations[g].stateHash[c]);
  expect(errors).toEqual([]);
});
