// "Watch a walker": the run file that ships with the page is stored once and its best candidate
// re-simulated in the browser, bit for bit against the file's record.
import { readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { watchConsole } from './helpers.ts';
import { readVerdict, runRows } from './runs-helpers.ts';

const walker = JSON.parse(readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8')) as { best: Array<{ generation: number; candidate: number }>; generations: Array<{ fitness: number[] }> };

test('the Watch a walker link replays the shipped walker at its best candidate, reproduced bit-for-bit', async ({ page }) => {
  test.setTimeout(180_000);
  const errors = watchConsole(page);
  await page.goto('./');
  await page.getByTestId('watch-walker').click();
  const { generation: g, candidate: c } = walker.best[0];
  await expect(page.getByTestId('replay-generation')).toHaveValue(String(g));
  await expect(page.getByTestId('replay-candidate')).toHaveValue(String(c));
  const v = await readVerdict(page);
  expect(v.badge).toContain('reproduced bit-for-bit');
  expect(v.recorded).toBe(walker.generations[g].fitness[c].toPrecision(17));
  await page.getByRole('button', { name: 'Close replay' }).click();
  await expect(runRows(page)).toHaveCount(1);
  await expect(runRows(page).first()).toContainText('Watch a walker');

  // As an address (shareable): stored once, not twice.
  await page.goto('./?watch=walker');
  await expect(page.getByTestId('replay-candidate')).toHaveValue(String(c));
  expect((await readVerdict(page)).badge).toContain('reproduced bit-for-bit');
  await expect(page).not.toHaveURL(/watch=/);
  await page.getByRole('button', { name: 'Close replay' }).click();
  await expect(runRows(page)).toHaveCount(1);
  expect(errors).toEqual([]);
});
