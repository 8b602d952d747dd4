// Candidates you can follow: candidate numbers over the ragdolls (a toggle), keyboard selection in
// the 3D view (] next, [ previous, Escape back to the best), a click beside a figure still picks
// it, and the keyboard's focus kept when Evolve is pressed with Enter (it goes to Pause).
import { expect, test, type Page } from '@playwright/test';
import { pauseSettled, setField, watchConsole } from './helpers.ts';

const hook = (page: Page) =>
  page.evaluate(() => ({ selected: window.__ragdoll!.selected, drawn: window.__ragdoll!.drawnSlots }));

test('numbers over the ragdolls, keyboard selection, a forgiving click, focus kept after Enter on Evolve', async ({
  page,
}) => {
  test.setTimeout(180_000);
  const errors = watchConsole(page);
  await page.goto('./');
  await setField(page, 'Population', '6');
  await setField(page, 'Elitism', '1');
  // Far more than can finish before Pause, however fast the machine (the view does not pace the search).
  await setField(page, 'Generations', '100000');
  await setField(page, 'Episode (s)', '2');
  await setField(page, 'Workers', '1');
  await page.getByLabel('1x', { exact: true }).check();
  // Enter on Evolve: the button is disabled while the run runs, and the focus goes to Pause, not the page.
  await page.locator('#evolve').focus();
  await page.keyboard.press('Enter');
  await expect.poll(() => page.evaluate(() => window.__ragdoll?.state)).toBe('running');
  await expect.poll(() => page.evaluate(() => document.activeElement?.id)).toBe('pause');
  // Paused with the generation under way completed (nothing arrives during the checks), and a
  // frame drawn since (a selection and its release make one): the keys and the click then act on
  // the generation the page shows, not on one drawn before it that the next frame would replace.
  await pauseSettled(page, 1);
  await page.locator('#scene').focus();
  const frames = await page.evaluate(() => window.__ragdoll!.frames);
  await page.keyboard.press(']');
  await expect.poll(() => page.evaluate(() => window.__ragdoll!.frames)).toBeGreaterThan(frames);
  await page.keyboard.press('Escape');

  await page.getByTestId('show-numbers').check();
  const labels = page.locator('.ragdoll-label:not([hidden])');
  await expect.poll(async () => (await hook(page)).drawn.length).toBeGreaterThan(1);
  const drawn = (await hook(page)).drawn;
  await expect(labels).toHaveCount(drawn.length);
  expect((await labels.allTextContents()).map(Number).sort((a, b) => a - b)).toEqual(drawn);

  // The keyboard: ] selects the next drawn candidate after the followed one, [ the one before, Escape lets go.
  await page.locator('#scene').focus();
  await page.keyboard.press(']');
  const first = (await hook(page)).selected;
  expect(drawn).toContain(first);
  await page.keyboard.press(']');
  const second = (await hook(page)).selected;
  expect(second).toBe(drawn[(drawn.indexOf(first) + 1) % drawn.length]);
  await page.keyboard.press('[');
  expect((await hook(page)).selected).toBe(first);
  await expect(page.locator('#selected-info')).toContainText(`candidate ${first}`);
  await page.keyboard.press('Escape');
  expect((await hook(page)).selected).toBe(-1);

  // A click 20 px beside a ragdoll's pelvis (off the figure, away from its nearest neighbour) still selects it.
  const pos = await page.evaluate((ss) => ss.map((s) => window.__ragdoll!.screenPosition(s)!), drawn);
  const slot = drawn[drawn.length - 1];
  const at = pos[pos.length - 1];
  const near = pos
    .slice(0, -1)
    .reduce((a, b) => (Math.hypot(b.x - at.x, b.y - at.y) < Math.hypot(a.x - at.x, a.y - at.y) ? b : a));
  await page.mouse.click(at.x + (near.x > at.x ? -20 : 20), at.y);
  await expect.poll(async () => (await hook(page)).selected).toBe(slot);
  await page.getByTestId('show-numbers').uncheck();
  await expect(page.locator('.ragdoll-labels')).toBeHidden();
  await page.locator('#stop').click();
  expect(errors).toEqual([]);
});
