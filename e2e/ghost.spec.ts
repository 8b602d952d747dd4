// The live view's optional ghost: the best of the generation shown before, translucent, in the
// best's lane on the same clock, labelled with its generation; off again, it is gone.
import { expect, test } from '@playwright/test';
import { startRun, waitForGenerations, watchConsole } from './helpers.ts';

test('Ghost: the previous best drawn with the generation on screen, labelled; off removes it', async ({ page }) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./');
  // Far more generations than run before Pause, however fast the machine (the search is not paced by the view).
  await startRun(page, { population: 6, elitism: 1, generations: 100_000, episodeSeconds: 2, workers: 1, speed: '1x' });
  await waitForGenerations(page, 1, 180_000);
  await page.getByTestId('show-ghost').check();
  const label = page.getByTestId('ghost-label');
  // Once a second generation is on screen, the first one shown before it is its ghost.
  await expect(label).toBeVisible({ timeout: 120_000 });
  const shown = Number(await page.locator('#scene').getAttribute('data-generation'));
  const from = Number(/generation (\d+)/.exec((await label.textContent()) ?? '')![1]);
  expect(from).toBeLessThan(shown);
  await page.locator('#pause').click();
  await expect.poll(() => page.evaluate(() => window.__ragdoll?.state)).toBe('paused');
  await page.screenshot({ path: '/tmp/follow/ghost.png' });
  await page.getByTestId('show-ghost').uncheck();
  await expect(label).toBeHidden();
  await page.locator('#stop').click();
  expect(errors).toEqual([]);
});
