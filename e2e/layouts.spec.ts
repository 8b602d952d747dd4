// Candidates you can tell apart: the live view's layouts (lanes, grid, overlapping) and show sets
// (all, best + elites, best only), a click selecting a ragdoll in each layout through the page's
// own selection path, and the "new best" banner when a generation beats the run's record.
import { expect, test, type Page } from '@playwright/test';
import { artifactPath, pauseSettled, startRun, waitIdle, watchConsole } from './helpers.ts';

type Hook = NonNullable<Window['__ragdoll']>;
const hook = <K extends keyof Hook>(page: Page, k: K) =>
  page.evaluate((key) => window.__ragdoll![key], k) as Promise<Hook[K]>;

/** Screen positions of every drawn ragdoll's pelvis, by slot. */
async function pelvisPoints(page: Page, slots: number[]): Promise<{ x: number; y: number }[]> {
  return page.evaluate((ss) => ss.map((s) => window.__ragdoll!.screenPosition(s)!), slots);
}

function minDistance(points: { x: number; y: number }[]): number {
  let min = Infinity;
  for (let i = 0; i < points.length; i++)
    for (let j = i + 1; j < points.length; j++)
      min = Math.min(min, Math.hypot(points[i].x - points[j].x, points[i].y - points[j].y));
  return min;
}

/** Does `act` and waits until the view has drawn a frame after it (the page's own frame count). */
async function andDrawn(page: Page, act: () => Promise<unknown>): Promise<void> {
  const before = await hook(page, 'frames');
  await act();
  await expect.poll(() => hook(page, 'frames'), { message: 'a frame drawn after the change' }).toBeGreaterThan(before);
}

/** Clicks slot `slot`'s pelvis and waits for the page to report it selected. */
async function clickSlot(page: Page, slot: number): Promise<void> {
  const at = (await page.evaluate((s) => window.__ragdoll!.screenPosition(s), slot))!;
  expect(at, `slot ${slot} is drawn`).not.toBeNull();
  await page.mouse.click(at.x, at.y);
  await expect
    .poll(() => hook(page, 'selected'), {
      message: `a click on slot ${slot} at (${at.x.toFixed(0)}, ${at.y.toFixed(0)}) selects it`,
    })
    .toBe(slot);
}

test('lanes and grid draw every candidate apart, a click selects one in each layout, the show sets draw fewer', async ({
  page,
}) => {
  test.setTimeout(180_000);
  const errors = watchConsole(page);
  await page.goto('./');
  await expect(page.getByTestId('layout')).toHaveValue('lanes');
  await expect(page.getByTestId('show-set')).toHaveValue('all');
  // 1x, paused once a generation with two elites carried over is on screen: the ragdolls hold
  // still while clicked (a paused generation's playback waits). Far more generations than can run
  // meanwhile, however fast the machine (the search is not paced by the view); the generation
  // under way at the pause completes before the clicks (pauseSettled), so nothing arrives then.
  await startRun(page, { population: 6, elitism: 2, generations: 100_000, episodeSeconds: 1, workers: 1, speed: '1x' });
  await expect(page.locator('#scene-info')).toContainText(/Generation [1-9]\d* · 6 ragdolls/, { timeout: 120_000 });
  await pauseSettled(page, 1);
  // And the view has caught up with it: a frame drawn since (a selection and its release make
  // one), so the generation the clicks land on is the one the page shows. A slow machine draws a
  // few frames a second: a click on the generation drawn before would be followed into the new
  // one, where a child's line may have ended (the selection let go, "Best so far" again).
  await page.locator('#scene').focus();
  await andDrawn(page, () => page.keyboard.press(']'));
  await page.keyboard.press('Escape');
  await expect(page.locator('#scene-info')).toContainText(/Generation [1-9]\d* · 6 ragdolls/);
  const all = [0, 1, 2, 3, 4, 5];
  await expect.poll(() => hook(page, 'drawnSlots'), { timeout: 60_000 }).toEqual(all);

  // Lanes: six ragdolls, each in its own place on screen.
  expect(await hook(page, 'layout')).toBe('lanes');
  expect(minDistance(await pelvisPoints(page, all))).toBeGreaterThan(20);
  // Two display refreshes: the frame that drew them all is on screen.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  await page.screenshot({ path: artifactPath('layout-lanes.png') });
  await clickSlot(page, 4);
  await expect(page.locator('#selected-info')).toContainText('Selected: candidate');

  // Grid: still apart, the selection kept; a click selects another one.
  await andDrawn(page, () => page.getByTestId('layout').selectOption('grid'));
  expect(await hook(page, 'layout')).toBe('grid');
  expect(await hook(page, 'selected')).toBe(4);
  await expect.poll(async () => minDistance(await pelvisPoints(page, all))).toBeGreaterThan(20);
  await page.screenshot({ path: artifactPath('layout-grid.png') });
  await clickSlot(page, 2);

  // Overlapping (today's pile): the selection survives the switch, and a click still selects.
  await page.getByTestId('layout').selectOption('overlap');
  await expect.poll(() => hook(page, 'layout')).toBe('overlap');
  expect(await hook(page, 'selected')).toBe(2);
  await page.getByTestId('layout').selectOption('lanes');
  await clickSlot(page, 5);

  // Best + elites: the two elites (slots 0 and 1, green outlines) and the best; the unselected rest are not drawn.
  await page.getByTestId('show-set').selectOption('elites');
  await expect.poll(async () => (await hook(page, 'drawnSlots')).length).toBeLessThanOrEqual(3);
  const elites = await hook(page, 'drawnSlots');
  expect(elites.slice(0, 2)).toEqual([0, 1]);
  // Slot 5 is not an elite: unless it is the best it is no longer drawn, and no longer selected.
  if (!elites.includes(5)) expect(await hook(page, 'selected')).toBe(-1);

  // Best only: one ragdoll, on the start spot in lanes too; clicking it selects it.
  await page.getByTestId('show-set').selectOption('best');
  await expect.poll(async () => (await hook(page, 'drawnSlots')).length).toBe(1);
  const [best] = await hook(page, 'drawnSlots');
  expect(elites).toContain(best);
  await clickSlot(page, best);

  // All again: every candidate drawn.
  await page.getByTestId('show-set').selectOption('all');
  await expect.poll(() => hook(page, 'drawnSlots')).toEqual(all);
  // The choice is kept for the next visit.
  await page.getByTestId('layout').selectOption('grid');
  await page.getByRole('button', { name: 'Stop', exact: true }).click();
  await waitIdle(page);
  await page.reload();
  await expect(page.getByTestId('layout')).toHaveValue('grid');
  expect(errors).toEqual([]);
});

test("a generation that beats the run's record says so over the view, with the new figure, in a live region", async ({
  page,
}) => {
  test.setTimeout(180_000);
  const errors = watchConsole(page);
  await page.goto('./');
  const banner = page.getByTestId('new-best');
  await expect(banner).toHaveAttribute('aria-live', 'polite');
  await expect(banner).toBeHidden();
  // Every text the banner shows, and whether it was on screen then (the page's own mutations, not a timer here).
  await page.evaluate(() => {
    const el = document.getElementById('new-best')!;
    const seen: { text: string; visible: boolean }[] = [];
    (window as unknown as { __bannerSeen: typeof seen }).__bannerSeen = seen;
    new MutationObserver(() => {
      const text = el.textContent ?? '';
      if (!text) return;
      const r = el.getBoundingClientRect();
      seen.push({ text, visible: getComputedStyle(el).display !== 'none' && r.width > 0 && r.height > 0 });
    }).observe(el, { childList: true, characterData: true, subtree: true });
  });
  // The stand task scores from the first second (the walking terms need longer episodes).
  await startRun(page, {
    task: 'stand',
    population: 4,
    elitism: 1,
    generations: 8,
    episodeSeconds: 1,
    workers: 1,
    seed: 3,
    speed: 'Max',
  });
  await waitIdle(page);
  const bests = await page.evaluate(() => window.__ragdoll!.records.map((r) => r.stats.best));
  expect(bests).toHaveLength(8);
  // The cues the run calls for: every generation after the first whose best beats all earlier ones.
  const expected: { generation: number; best: number; previous: number }[] = [];
  for (let g = 1; g < bests.length; g++) {
    const previous = Math.max(...bests.slice(0, g));
    if (bests[g] > previous) expected.push({ generation: g, best: bests[g], previous });
  }
  expect(expected.length, `seed 3 improves on its record at least once (bests ${bests.join(', ')})`).toBeGreaterThan(0);
  expect(await hook(page, 'newBests')).toEqual(expected);
  const seen = await page.evaluate(
    () => (window as unknown as { __bannerSeen: { text: string; visible: boolean }[] }).__bannerSeen,
  );
  expect(seen.map((s) => s.text)).toEqual(
    expected.map(
      (e) => `New best: ${e.best.toFixed(4)} in generation ${e.generation} (the record was ${e.previous.toFixed(4)})`,
    ),
  );
  expect(seen.every((s) => s.visible)).toBe(true);
  // It never stands in the way of a click on the view.
  expect(await banner.evaluate((el) => getComputedStyle(el).pointerEvents)).toBe('none');
  expect(errors).toEqual([]);
});
