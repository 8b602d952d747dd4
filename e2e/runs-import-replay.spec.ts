// A run file written by `npm run headless` is imported in the page and a candidate of a middle
// generation is re-simulated in the browser: its fitness must equal the recorded one exactly.
import { expect, test } from '@playwright/test';
import { tempDir, watchConsole } from './helpers.ts';
import { headlessRun, importFile, readVerdict, replayCandidate, runRows } from './runs-helpers.ts';

test('a headless run file replays bit-for-bit in the browser', async ({ page }, info) => {
  test.setTimeout(240_000);
  const { file, run } = headlessRun(tempDir('import'), 'headless-11');
  const errors = watchConsole(page);
  await page.goto('./');
  await importFile(page, file);
  await expect(runRows(page)).toHaveCount(1);
  const row = runRows(page).first();
  await expect(row).toContainText('headless-11');
  await expect(row.getByTestId('run-generations')).toHaveText('3');

  // Opening the run shows its generations and chart.
  await row.getByRole('button', { name: 'Open' }).click();
  await expect(page.getByTestId('run-detail')).toBeVisible();
  await expect(page.getByTestId('run-chart')).toHaveAttribute('data-points', '3');

  const g = 1,
    c = 2;
  const liveFrames = () => page.evaluate(() => window.__ragdoll!.frames);
  const v = await replayCandidate(page, g, c);
  // The replay covers the live scene, which is not drawn meanwhile (software WebGL would draw twice per frame).
  const framesBehind = await liveFrames();
  expect(v.badge).toContain('reproduced bit-for-bit');
  expect(v.replayed).toBe(v.recorded);
  // What the page shows is the file's number, all 17 digits.
  expect(v.recorded).toBe((run.generations[g].fitness[c] as number).toPrecision(17));
  await expect(page.getByTestId('replayed-hash')).toHaveText(run.generations[g].stateHash[c]);

  // Next candidate with the arrow key (focus away from the pickers, which use arrows themselves).
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  await page.keyboard.press('ArrowRight');
  await expect(page.getByTestId('replay-candidate')).toHaveValue(String(c + 1));
  const next = await readVerdict(page);
  expect(next.badge).toContain('reproduced bit-for-bit');
  expect(next.recorded).toBe((run.generations[g].fitness[c + 1] as number).toPrecision(17));
  expect(next.replayed).toBe(next.recorded);

  // Let the playback run a moment, then keep a picture of the replay view.
  await page.waitForTimeout(800);
  await page.screenshot({ path: info.outputPath('replay.png') });
  expect(await liveFrames()).toBe(framesBehind);
  await page.getByRole('button', { name: 'Close replay' }).click();
  await expect.poll(liveFrames).toBeGreaterThan(framesBehind);
  await page.locator('.runs-panel').screenshot({ path: info.outputPath('library.png') });
  expect(errors).toEqual([]);
});

test('a run shared by URL (?run=<url>) is fetched and imported; a bad URL is reported', async ({ page }) => {
  test.setTimeout(180_000);
  const { text } = headlessRun(tempDir('url'), 'shared');
  await page.route('https://runs.example.org/**', (route) => {
    if (route.request().url().endsWith('/walk-11.json')) {
      return route.fulfill({
        status: 200,
        body: text,
        headers: { 'content-type': 'application/json', 'access-control-allow-origin': '*' },
      });
    }
    return route.fulfill({ status: 404, body: 'not here', headers: { 'access-control-allow-origin': '*' } });
  });
  await page.goto('./?run=' + encodeURIComponent('https://runs.example.org/walk-11.json'));
  await expect(page.getByTestId('runs-message')).toContainText('Imported "walk-11"');
  await expect(runRows(page)).toHaveCount(1);
  // The address keeps the link (it says what is on screen); a reload does not import it again.
  await expect(page).toHaveURL(/run=/);
  await page.reload();
  await expect(page.getByTestId('link-notice')).toContainText('already in this browser');
  await expect(runRows(page)).toHaveCount(1);

  await page.goto('./?run=' + encodeURIComponent('https://runs.example.org/gone.json'));
  await expect(page.getByTestId('runs-message')).toContainText('gone.json could not be fetched: HTTP 404');
  await expect(runRows(page)).toHaveCount(1);
});
