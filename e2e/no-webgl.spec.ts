// A browser without WebGL (Chromium with its 3D APIs turned off; headless Firefox here has none
// either): the page says in one line why there is no 3D view, shows none of the view's own
// controls (camera, "hide the 3D view", legend) nor the orbit hint, and the replay shows no
// playback controls for a motion it cannot draw, while its numbers and verdict still work.
import { expect, test } from '@playwright/test';
import { watchConsole } from './helpers.ts';

test.use({
  launchOptions: {
    executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-3d-apis', '--disable-webgl', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'],
  },
});

test('without WebGL: a line says why, no 3D controls or orbit hint, no playback controls in the replay', async ({ page }) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./');
  expect(await page.evaluate(() => document.createElement('canvas').getContext('webgl2') === null && document.createElement('canvas').getContext('webgl') === null)).toBe(true);
  const why = page.locator('#no-webgl');
  await expect(why).toBeVisible();
  await expect(why).toContainText('WebGL');
  // The reason itself, not only that there is none.
  await expect(why).toContainText(/because|:/);
  for (const sel of ['#scene', '#camera-mode', '[data-testid="hide-view"]', '.hide-view', '.legend', '.view-options']) await expect(page.locator(sel), sel).toBeHidden();
  await expect(page.locator('#scene-info')).toContainText('Press Evolve');
  await expect(page.locator('#scene-info')).not.toContainText(/orbit|zoom|click a ragdoll/i);

  await page.getByTestId('watch-walker').click();
  const overlay = page.getByTestId('replay-view');
  await expect(overlay).toBeVisible();
  await expect(page.getByTestId('replay-badge')).toHaveAttribute('data-state', /reproduced|diverged|error/, { timeout: 180_000 });
  await expect(page.getByTestId('replay-badge')).toContainText('reproduced bit-for-bit');
  await expect(overlay.getByTestId('replay-no-webgl')).toBeVisible();
  await expect(overlay.getByTestId('replay-no-webgl')).toContainText('WebGL');
  for (const name of ['Pause', 'Play', 'Restart', 'Camera: follow', 'Camera: free']) await expect(overlay.getByRole('button', { name, exact: true }), name).toHaveCount(0);
  await expect(page.getByTestId('replay-scrubber')).toBeHidden();
  await expect(overlay.getByLabel('Playback speed')).toBeHidden();
  await page.screenshot({ path: '/tmp/team/shots/no-webgl-replay.png' });
  await overlay.getByRole('button', { name: 'Close replay' }).click();
  await page.screenshot({ path: '/tmp/team/shots/no-webgl-page.png' });
  expect(errors.filter((e) => !/WebGL/i.test(e))).toEqual([]);
});
