// Pictures and videos from play mode (the replay's export, for a view with no end): "Save picture"
// downloads a PNG the size of the drawing buffer, named for play mode and the simulated time;
// "Record video" records until "Stop recording" (or leaving play mode, which saves it) a WebM the
// browser plays, as long as it was recorded. Chromium (SwiftShader WebGL) and Firefox ESR where it
// has WebGL (headless Firefox here has none: there play mode shows no export buttons).
import { existsSync, readFileSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { watchConsole } from './helpers.ts';
import { FIREFOX, launchFirefox } from './firefox-helpers.ts';
import { pngSize, READ_VIDEO } from './media-helpers.ts';

/** Simulated seconds play mode's status line shows. */
async function simSeconds(page: Page): Promise<number> {
  const m = /t = ([\d.]+) s/.exec((await page.getByTestId('play-status').textContent()) ?? '');
  return m ? Number(m[1]) : -1;
}

test('Chromium: play mode saves a PNG of the frame and a WebM from Record to Stop, playable, of that length', async ({
  page,
}) => {
  test.setTimeout(300_000);
  const errors = watchConsole(page);
  await page.goto('./');
  await page.locator('#play-walker').click();
  await expect(page.getByTestId('play-view')).toBeVisible({ timeout: 240_000 });
  await expect.poll(() => simSeconds(page), { timeout: 120_000 }).toBeGreaterThan(0);

  const [still] = await Promise.all([page.waitForEvent('download'), page.getByTestId('play-save-picture').click()]);
  expect(still.suggestedFilename()).toMatch(/^play-watch-a-course-[a-z0-9-]+-t\d+\.\d\ds\.png$/);
  // The drawing buffer as it was when the picture was taken (play mode lowers its resolution when slow).
  await expect(page.getByTestId('play-export-status')).toContainText('Saved the picture');
  const said = /\((\d+) × (\d+)\)/.exec((await page.getByTestId('play-export-status').textContent()) ?? '')!;
  const size = { width: Number(said[1]), height: Number(said[2]) };
  expect(pngSize(readFileSync(await still.path()))).toEqual(size);
  expect(size.width).toBeGreaterThan(0);

  // Record while the walker walks on for at least 2 more simulated seconds, then stop.
  const record = page.getByTestId('play-record-video');
  await record.click();
  await expect(record).toHaveText('Stop recording');
  const from = await simSeconds(page);
  const started = Date.now();
  await expect.poll(() => simSeconds(page), { timeout: 120_000 }).toBeGreaterThan(from + 2);
  const [video] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), record.click()]);
  const wall = (Date.now() - started) / 1000;
  expect(video.suggestedFilename()).toMatch(/^play-watch-a-course-[a-z0-9-]+-\d+s\.webm$/);
  const webm = readFileSync(await video.path());
  expect(webm.subarray(0, 4).toString('hex')).toBe('1a45dfa3');
  expect(webm.length).toBeGreaterThan(5_000);
  const read = await page.evaluate(READ_VIDEO, webm.toString('base64'));
  console.log(`play WebM: ${read.duration.toFixed(2)} s recorded over ${wall.toFixed(1)} s, ${webm.length} bytes`);
  // As long as it was recorded: from the click to Stop (a little less: the stop click's own wait).
  expect(read.duration).toBeGreaterThan(1);
  expect(read.duration).toBeLessThanOrEqual(wall + 1);
  expect(read.width).toBeGreaterThan(0);
  await expect(record).toHaveText('Record video');

  // Leaving play mode while recording saves what was recorded.
  await record.click();
  await expect(record).toHaveText('Stop recording');
  await expect.poll(() => simSeconds(page), { timeout: 120_000 }).toBeGreaterThan((await simSeconds(page)) + 1);
  const [left] = await Promise.all([
    page.waitForEvent('download', { timeout: 60_000 }),
    page.getByTestId('play-leave').click(),
  ]);
  expect(left.suggestedFilename()).toMatch(/\.webm$/);
  await expect(page.getByTestId('play-view')).toBeHidden();
  expect(errors).toEqual([]);
});

test('Firefox ESR: the same buttons where it has WebGL, none where it has not', async ({ baseURL }) => {
  test.skip(!existsSync(FIREFOX), `no Firefox at ${FIREFOX}`);
  test.setTimeout(300_000);
  const browser = await launchFirefox();
  try {
    const page = await browser.newPage();
    await page.goto(baseURL!, { waitUntil: 'load' });
    const webgl = await page.evaluate(() => document.createElement('canvas').getContext('webgl2') !== null);
    await page.click('#play-walker');
    await page.waitForFunction(
      () => /t = \d/.test(document.querySelector('[data-testid="play-status"]')?.textContent ?? ''),
      { timeout: 280_000, polling: 250 },
    );
    const shown = await page.evaluate(() =>
      ['play-save-picture', 'play-record-video'].map((id) => {
        const b = document.querySelector<HTMLElement>(`[data-testid="${id}"]`);
        return !!b && b.getClientRects().length > 0;
      }),
    );
    expect(shown).toEqual([webgl, webgl]);
  } finally {
    await browser.close();
  }
});
