// "Watch a walker": the run file that ships with the page is stored once and its best candidate
// re-simulated in the browser, bit for bit against the file's record; its shipped motion plays
// from the first moment, before that check has finished.
import { readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { watchConsole } from './helpers.ts';
import { readVerdict, runRows } from './runs-helpers.ts';

const walker = JSON.parse(readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8')) as { best: Array<{ generation: number; candidate: number }>; generations: Array<{ fitness: number[] }> };

test('the Watch a walker link replays the shipped walker at its best candidate, reproduced bit-for-bit', async ({ page }) => {
  test.setTimeout(180_000);
  const errors = watchConsole(page);
  await page.goto('./');
  // The badge's state when the first walker frame is drawn: the shipped motion plays while the check runs.
  await page.evaluate(() => {
    new MutationObserver((_, obs) => {
      const canvas = document.querySelector<HTMLElement>('[data-testid="replay-view"] canvas[data-pose-frame-at]');
      if (!canvas) return;
      (window as unknown as { badgeAtFirstFrame: string }).badgeAtFirstFrame = document.querySelector<HTMLElement>('[data-testid="replay-badge"]')?.dataset.state ?? 'none';
      obs.disconnect();
    }).observe(document.body, { subtree: true, attributes: true, attributeFilter: ['data-pose-frame-at'] });
  });
  await page.getByTestId('watch-walker').click();
  await expect(page.getByTestId('replay-view')).toBeVisible();
  await expect.poll(() => page.evaluate(() => (window as unknown as { badgeAtFirstFrame?: string }).badgeAtFirstFrame)).toBe('pending');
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
