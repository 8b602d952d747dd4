// The page's first minutes as a newcomer sees them: the ragdoll standing before Evolve with a line
// saying what to expect, controls readable (contrast >= 4.5:1) and the 3D view's keyboard focus
// visible, and a toggle that hides the view so evolution gets the CPU.
import { expect, test } from '@playwright/test';
import { contrasts, overlaps, startRun, waitForGenerations, watchConsole } from './helpers.ts';

test('before Evolve the ragdoll stands at the start and the page says what to expect', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('./');
  await expect.poll(() => page.evaluate(() => window.__ragdoll?.screenPosition(0) ?? null)).not.toBeNull();
  await expect(page.locator('#scene-info')).toContainText('What to expect');
  await expect(page.locator('#scene-info')).toContainText('generation');
  // Another task: no measured figures for it, so no promise.
  await page.getByLabel('Task', { exact: true }).selectOption('stand');
  await expect(page.locator('#scene-info')).not.toContainText('What to expect');
  expect(errors).toEqual([]);
});

test('every button reads at 4.5:1 or more, and the 3D view shows keyboard focus', async ({ page }) => {
  await page.goto('./');
  // Every visible, enabled button with text (the controls the newcomer presses first).
  const all = await contrasts(page, 'body', 'button');
  expect(all.map((c) => c.text)).toContain('button "Evolve"');
  expect(all.filter((c) => c.ratio < 4.5)).toEqual([]);
  await page.locator('#scene').focus();
  expect(await page.locator('#scene').evaluate((c) => getComputedStyle(c).outlineStyle)).not.toBe('none');
});

test('"Hide the 3D view" stops drawing while the run goes on', async ({ page }) => {
  test.setTimeout(180_000);
  await page.goto('./');
  // Far more generations than the test waits for, however fast the machine (stopped at the end).
  await startRun(page, { population: 4, elitism: 1, generations: 100_000, episodeSeconds: 1, speed: 'Max' });
  await waitForGenerations(page, 1);
  await page.getByTestId('hide-view').check();
  await expect(page.locator('#view-hidden-note')).toBeVisible();
  const frames = await page.evaluate(() => window.__ragdoll!.frames);
  const done = Number(await page.getByTestId('generation').textContent());
  await waitForGenerations(page, done + 2);
  expect(await page.evaluate(() => window.__ragdoll!.frames)).toBe(frames);
  await page.getByTestId('hide-view').uncheck();
  await expect.poll(() => page.evaluate(() => window.__ragdoll!.frames)).toBeGreaterThan(frames);
  await page.getByRole('button', { name: 'Stop', exact: true }).click();
});

test('at phone width (390 px) nothing on the view covers anything else, and the replay keeps its controls on screen', async ({
  page,
}) => {
  test.setTimeout(180_000);
  await page.setViewportSize({ width: 390, height: 844 });
  await page.goto('./');
  await expect(page.locator('#scene-info')).toContainText('Press Evolve');
  expect(await overlaps(page, ['.toolbar > *', '#scene-info', '#selected-info'])).toEqual([]);
  await page.getByTestId('watch-walker').click();
  await expect(page.getByTestId('replay-badge')).toHaveAttribute('data-state', /reproduced|diverged|error/, {
    timeout: 120_000,
  });
  for (const name of ['Camera: follow', 'Restart', 'Close replay']) {
    const box = (await page.getByTestId('replay-view').getByRole('button', { name }).boundingBox())!;
    expect(box.x).toBeGreaterThanOrEqual(0);
    expect(box.x + box.width).toBeLessThanOrEqual(390);
  }
  const speed = (await page.getByTestId('replay-view').getByLabel('Playback speed').boundingBox())!;
  expect(speed.x + speed.width).toBeLessThanOrEqual(390);
  await page.screenshot({ path: 'e2e/artifacts/phone-replay.png' });
});
