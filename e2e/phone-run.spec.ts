// A phone (390 x 844) during a run: the 3D view is shown whole (at least 75 % of it uncovered is
// the target; the toolbar, the scene line, the candidate's panel and the new-best banner sit under
// it, not over it), and the banner never covers the legend on a desktop window. Screenshots of the
// phone before and during a run go to SHOTS_DIR (looked at by hand).
import { mkdirSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { overlaps, startRun, waitForGenerations, watchConsole } from './helpers.ts';

const SHOTS = process.env.SHOTS_DIR || 'e2e/artifacts';

/** The share of the 3D view's box on screen that no other visible element covers (sampled on a grid). */
function viewVisible(page: Page): Promise<number> {
  return page.evaluate(() => {
    const canvas = document.getElementById('scene')!;
    const r = canvas.getBoundingClientRect();
    const top = Math.max(r.top, 0),
      bottom = Math.min(r.bottom, innerHeight);
    if (bottom <= top) return 0;
    let seen = 0,
      all = 0;
    for (let y = r.top + 2; y < r.bottom; y += 8)
      for (let x = r.left + 2; x < r.right; x += 8) {
        all++;
        if (y < 0 || y >= innerHeight) continue;
        if (document.elementFromPoint(x, y) === canvas) seen++;
      }
    return seen / all;
  });
}

test('390 x 844 during a run: the 3D view is uncovered, the panels under it', async ({ page }) => {
  test.setTimeout(240_000);
  mkdirSync(SHOTS, { recursive: true });
  const errors = watchConsole(page);
  await page.setViewportSize({ width: 390, height: 844 });
  await page.goto('./');
  await expect(page.locator('#scene-info')).toContainText('Press Evolve');
  await page.screenshot({ path: `${SHOTS}/phone-cold.png` });
  // Still running at Stop, however fast the machine (the search is not paced by the view).
  await startRun(page, { population: 6, elitism: 1, generations: 100_000, episodeSeconds: 1, workers: 1, speed: '2x' });
  await waitForGenerations(page, 2);
  // Select a ragdoll so its panel is there too.
  const p = await page.evaluate(() => window.__ragdoll!.screenPosition(0));
  if (p) await page.mouse.click(p.x, p.y);
  await page.evaluate(() => window.scrollTo(0, 0));
  const share = await viewVisible(page);
  console.log(`390 x 844 during a run: ${(share * 100).toFixed(1)} % of the 3D view uncovered`);
  expect(share).toBeGreaterThanOrEqual(0.75);
  const box = (await page.locator('#scene').boundingBox())!;
  expect(box.width).toBeGreaterThanOrEqual(389);
  expect(box.height).toBeGreaterThan(844 * 0.5);
  expect(
    await overlaps(page, ['.toolbar > *', '.view-options > *', '#scene-info', '#selected-info', '#new-best']),
  ).toEqual([]);
  await page.screenshot({ path: `${SHOTS}/phone-run.png` });
  await page.getByRole('button', { name: 'Stop', exact: true }).click();
  expect(errors).toEqual([]);
});

test('a desktop window: the new-best banner clear of the legend and the layout menus', async ({ page }) => {
  await page.goto('./');
  // The banner as a run shows it (its text is set by the page when a generation beats the record).
  await page.evaluate(() => {
    document.getElementById('new-best')!.textContent = 'New best: 0.5123 (was 0.4012) in generation 12';
  });
  for (const width of [1280, 1000]) {
    await page.setViewportSize({ width, height: 800 });
    // The legend where it fits beside the menus (1280), none where it would not (1000).
    await expect(page.locator('.legend')).toBeVisible({ visible: width > 1240 });
    expect(await overlaps(page, ['#new-best', '.legend', '.view-options > *'])).toEqual([]);
  }
});
