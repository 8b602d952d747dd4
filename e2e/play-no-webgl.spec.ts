// Play mode where WebGL cannot start (Chromium with its 3D APIs off; headless Firefox here has
// none): no black pane whose help says to drag, but a stage that says why there is no view, a help
// that names only the buttons and keys, and the walker simulated live all the same.
import { existsSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { FIREFOX, launchFirefox } from './firefox-helpers.ts';

/** What play mode shows: the stage's text, the help's, the status line, whether a canvas is drawn. */
function seen() {
  const q = (s: string) => document.querySelector<HTMLElement>(s);
  const stage = q('[data-testid="play-view"] .replay-stage');
  const canvas = q('[data-testid="play-canvas"]');
  return {
    stage: stage?.innerText ?? '',
    stageHigh: stage ? stage.getBoundingClientRect().height : 0,
    help: q('[data-testid="play-help"]')?.innerText ?? '',
    status: q('[data-testid="play-status"]')?.textContent ?? '',
    canvasShown: !!canvas && canvas.getClientRects().length > 0,
  };
}

function check(s: ReturnType<typeof seen>): void {
  expect(s.stage).toMatch(/No 3D view: WebGL could not start here \(.+\)/);
  expect(s.stage).toContain('simulated live');
  expect(s.stageHigh).toBeGreaterThan(100);
  expect(s.canvasShown).toBe(false);
  expect(s.help).not.toMatch(/drag|orbit|scroll|zoom|drawn/i);
  expect(s.help).toMatch(/buttons/);
  expect(s.help).toMatch(/Space/);
}

test.use({
  launchOptions: {
    executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-3d-apis', '--disable-webgl', '--disable-background-networking', '--no-first-run'],
  },
});

test('play mode says why there is no view, and its buttons still push the walker', async ({ page }) => {
  test.setTimeout(300_000);
  await page.goto('./');
  await expect(page.locator('#no-webgl')).toBeVisible();
  await page.locator('#play-walker').click();
  const view = page.getByTestId('play-view');
  await expect(view).toBeVisible({ timeout: 240_000 });
  // Simulated: the status line counts simulated time, and a push is taken.
  await expect(page.getByTestId('play-status')).toContainText(/t = \d/, { timeout: 120_000 });
  check(await page.evaluate(seen));
  await page.getByTestId('play-push-behind').click();
  await expect(page.getByTestId('play-status')).toContainText('1 push', { timeout: 60_000 });
  await page.screenshot({ path: '/tmp/follow/play-no-webgl.png' });
  await page.keyboard.press('Escape');
  await expect(view).toBeHidden();
});

test('headless Firefox (no WebGL here): the same stage and help', async ({ baseURL }) => {
  test.setTimeout(300_000);
  test.skip(!existsSync(FIREFOX), `no Firefox at ${FIREFOX}`);
  const browser = await launchFirefox();
  try {
    const page = await browser.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(baseURL!, { waitUntil: 'load' });
    const webgl = await page.evaluate(() => document.createElement('canvas').getContext('webgl2') !== null);
    test.skip(webgl, 'this Firefox has WebGL: play mode draws, covered by the other specs');
    await page.waitForSelector('#play-walker');
    await page.click('#play-walker');
    await page.waitForFunction(
      () => /t = \d/.test(document.querySelector('[data-testid="play-status"]')?.textContent ?? ''),
      { timeout: 280_000, polling: 250 },
    );
    check(await page.evaluate(seen));
    expect(errors).toEqual([]);
  } finally {
    await browser.close();
  }
});
