// What a first visit on a phone and a shared link meet: at 390 px nothing over the 3D view covers
// anything else (the toolbar, the candidates' menus, the scene line, the legend, the selected
// candidate's panel, the new-best banner), the replay's controls stay on screen without covering
// each other; and a ?run= address that returns a web page is refused in one message that says so,
// with nothing stored. Screenshots of both widths go to /tmp/team/shots (looked at by hand).
import { mkdirSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { overlaps, watchConsole } from './helpers.ts';
import { runRows } from './runs-helpers.ts';

const SHOTS = process.env.SHOTS_DIR || 'e2e/artifacts';

/** Visible elements that stick out of the viewport's width. */
function offScreen(page: Page, scope: string): Promise<string[]> {
  return page.evaluate(
    (sel) =>
      Array.from(document.querySelector(sel)!.querySelectorAll<HTMLElement>('button, select, input, a, label'))
        .filter((e) => e.offsetParent !== null)
        .filter((e) => {
          const r = e.getBoundingClientRect();
          return r.width > 0 && (r.left < -1 || r.right > innerWidth + 1);
        })
        .map((e) => `${e.tagName.toLowerCase()} "${(e.textContent ?? '').trim().slice(0, 20)}"`),
    scope,
  );
}

const VIEW_PARTS = ['.toolbar > *', '.view-options > *', '#scene-info', '#selected-info', '.legend', '#new-best'];

test("at 390 px the view's overlays and the replay's controls neither overlap nor leave the screen", async ({
  page,
}) => {
  test.setTimeout(240_000);
  mkdirSync(SHOTS, { recursive: true });
  const errors = watchConsole(page);
  await page.setViewportSize({ width: 390, height: 844 });
  await page.goto('./');
  await expect(page.locator('#scene-info')).toContainText('Press Evolve');
  expect(await overlaps(page, VIEW_PARTS)).toEqual([]);
  expect(await offScreen(page, 'body')).toEqual([]);
  await page.screenshot({ path: `${SHOTS}/phone-page.png` });

  await page.getByTestId('watch-walker').click();
  await expect(page.getByTestId('replay-badge')).toHaveAttribute('data-state', /reproduced|diverged|error/, {
    timeout: 180_000,
  });
  expect(await offScreen(page, '[data-testid="replay-view"]')).toEqual([]);
  expect(
    await overlaps(page, ['.replay-transport > *:not(.replay-scrub)', '.replay-scrub', '.replay-head > *']),
  ).toEqual([]);
  await page.screenshot({ path: `${SHOTS}/phone-replay.png` });
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.screenshot({ path: `${SHOTS}/replay-overlay.png` });
  expect(errors).toEqual([]);
});

test('?run= pointing at a web page: one message saying it is a web page, nothing stored', async ({ page }) => {
  const errors = watchConsole(page);
  const url = 'https://example.org/user/repo/blob/main/run.json';
  await page.route(url, (r) =>
    r.fulfill({
      status: 200,
      contentType: 'text/html',
      body: '<!doctype html><html><head><title>repo</title></head><body>a repository page</body></html>',
    }),
  );
  await page.goto(`./?run=${encodeURIComponent(url)}`);
  const msg = page.getByTestId('runs-message');
  await expect(msg).toContainText('web page');
  await expect(msg).toContainText('Raw');
  await expect(msg).not.toContainText(/JSON\.parse|Unexpected token/);
  // One message that names the address and the fix (and that nothing stored changed), no parser's reason.
  await expect(msg.locator('.runs-message-text')).toHaveCount(1);
  await expect(msg).toContainText(url);
  await expect(msg).toContainText('Stored runs are unchanged');
  await expect(runRows(page)).toHaveCount(0);
  await expect(page).not.toHaveURL(/run=/);
  expect(errors.filter((e) => !/Failed to load resource/.test(e))).toEqual([]);
});
