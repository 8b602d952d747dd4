// A browser without WebGL (Chromium with its 3D APIs turned off; headless Firefox here has none
// either): the page says in one line why there is no 3D view, shows none of the view's own
// controls (camera, "hide the 3D view", legend) nor the orbit hint, and the replay shows no
// playback controls for a motion it cannot draw, while its numbers and verdict still work.
import { existsSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { FIREFOX, launchFirefox } from './firefox-helpers.ts';
import { watchConsole } from './helpers.ts';

test.use({
  launchOptions: {
    executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium',
    args: [
      '--no-sandbox',
      '--disable-3d-apis',
      '--disable-webgl',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--no-first-run',
    ],
  },
});

test('without WebGL: a line says why, no 3D controls or orbit hint, no playback controls in the replay', async ({
  page,
}) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./');
  expect(
    await page.evaluate(
      () =>
        document.createElement('canvas').getContext('webgl2') === null &&
        document.createElement('canvas').getContext('webgl') === null,
    ),
  ).toBe(true);
  const why = page.locator('#no-webgl');
  await expect(why).toBeVisible();
  await expect(why).toContainText('WebGL');
  // The reason itself, not only that there is none.
  await expect(why).toContainText(/because|:/);
  for (const sel of ['#scene', '#camera-mode', '[data-testid="hide-view"]', '.hide-view', '.legend', '.view-options'])
    await expect(page.locator(sel), sel).toBeHidden();
  await expect(page.locator('#scene-info')).toContainText('Press Evolve');
  await expect(page.locator('#scene-info')).not.toContainText(/orbit|zoom|click a ragdoll/i);

  await page.getByTestId('watch-walker').click();
  const overlay = page.getByTestId('replay-view');
  await expect(overlay).toBeVisible();
  await expect(page.getByTestId('replay-badge')).toHaveAttribute('data-state', /reproduced|diverged|error/, {
    timeout: 180_000,
  });
  await expect(page.getByTestId('replay-badge')).toContainText('reproduced bit-for-bit');
  await expect(overlay.getByTestId('replay-no-webgl')).toBeVisible();
  await expect(overlay.getByTestId('replay-no-webgl')).toContainText('WebGL');
  for (const name of ['Pause', 'Play', 'Restart', 'Camera: follow', 'Camera: free'])
    await expect(overlay.getByRole('button', { name, exact: true }), name).toHaveCount(0);
  await expect(page.getByTestId('replay-scrubber')).toBeHidden();
  await expect(overlay.getByLabel('Playback speed')).toBeHidden();
  await page.screenshot({ path: '/tmp/team/shots/no-webgl-replay.png' });
  await overlay.getByRole('button', { name: 'Close replay' }).click();
  await page.screenshot({ path: '/tmp/team/shots/no-webgl-page.png' });
  expect(errors.filter((e) => !/WebGL/i.test(e))).toEqual([]);
});

test('headless Firefox (no WebGL here): the same line, no 3D controls, no replay transport', async ({ baseURL }) => {
  test.setTimeout(240_000);
  test.skip(!existsSync(FIREFOX), `no Firefox at ${FIREFOX}`);
  const browser = await launchFirefox();
  try {
    const page = await browser.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(baseURL!, { waitUntil: 'load' });
    await page.waitForFunction(() => !document.getElementById('no-webgl')!.hidden, { timeout: 60_000 });
    const seen = await page.evaluate(() => ({
      webgl: document.createElement('canvas').getContext('webgl2') !== null,
      why: document.getElementById('no-webgl')!.textContent,
      shown: ['#scene', '#camera-mode', '.hide-view', '.legend', '.view-options'].filter((s) => {
        const e = document.querySelector<HTMLElement>(s);
        return !!e && e.getClientRects().length > 0;
      }),
      info: document.getElementById('scene-info')!.textContent,
    }));
    expect(seen.webgl).toBe(false);
    expect(seen.why).toContain('because');
    expect(seen.shown).toEqual([]);
    expect(seen.info).toContain('Press Evolve');
    expect(seen.info).not.toMatch(/orbit|zoom|click a ragdoll/i);
    await page.click('[data-testid="watch-walker"]');
    await page.waitForFunction(
      () =>
        /reproduced|diverged|error/.test(
          document.querySelector<HTMLElement>('[data-testid="replay-badge"]')?.dataset.state ?? '',
        ),
      { timeout: 200_000, polling: 200 },
    );
    const replay = await page.evaluate(() => ({
      badge: document.querySelector('[data-testid="replay-badge"]')!.textContent,
      note: document.querySelector('[data-testid="replay-no-webgl"]')?.textContent ?? null,
      transport: Array.from(document.querySelectorAll<HTMLElement>('.replay-transport > *'))
        .filter((e) => e.getClientRects().length > 0)
        .map((e) => e.textContent || e.getAttribute('aria-label')),
    }));
    expect(replay.badge).toContain('reproduced bit-for-bit');
    expect(replay.note).toContain('WebGL');
    // Only Play mode is left: it simulates without a view.
    expect(replay.transport).toEqual(['▶ Play live']);
    expect(errors).toEqual([]);
  } finally {
    await browser.close();
  }
});
