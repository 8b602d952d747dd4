// The replay overlay as a keyboard and screen-reader user meets it: opening it moves the focus
// into it, Tab and Shift+Tab stay inside it, the page behind it is inert, and Escape or "Close
// replay" gives the focus back to what opened it (the "Watch a walker" link, a run card's Replay
// button). Every control the overlay and the page show reads at 4.5:1 or more, the 3D canvas
// shows a focus ring when it has the focus.
import { expect, test, type Page } from '@playwright/test';
import { contrasts, watchConsole } from './helpers.ts';
import { runRows } from './runs-helpers.ts';

/** Where the focus is: inside the overlay, or a short description of the element outside it. */
function focusPlace(page: Page): Promise<string> {
  return page.evaluate(() => {
    const a = document.activeElement;
    const overlay = document.querySelector('[data-testid="replay-view"]')!;
    if (a && overlay.contains(a)) return 'overlay';
    return a
      ? `${a.tagName.toLowerCase()}${a.id ? `#${a.id}` : ''}${a.getAttribute('data-testid') ? `[${a.getAttribute('data-testid')}]` : ''} "${(a.textContent ?? '').trim().slice(0, 30)}"`
      : 'none';
  });
}

/** The page's top-level parts other than the overlays, and whether each is inert. */
function inertParts(page: Page): Promise<Record<string, boolean>> {
  return page.evaluate(() =>
    Object.fromEntries(
      Array.from(document.body.children)
        .filter((e) => !e.classList.contains('replay-overlay') && e.tagName !== 'SCRIPT')
        .map((e) => [`${e.tagName.toLowerCase()}.${e.className}`, (e as HTMLElement).inert]),
    ),
  );
}

/** The controls in `scope` whose text reads below 4.5:1 (after checking that some were read at all). */
async function lowContrast(page: Page, scope: string): Promise<Array<{ text: string; ratio: number }>> {
  const all = await contrasts(page, scope);
  expect(all.length, `controls read in ${scope}`).toBeGreaterThan(3);
  return all.filter((c) => c.ratio < 4.5);
}

test('the replay overlay takes the focus, keeps Tab inside, makes the page inert and gives the focus back', async ({
  page,
}) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./');
  expect(await lowContrast(page, 'body')).toEqual([]);
  const link = page.getByTestId('watch-walker');
  await link.focus();
  await page.keyboard.press('Enter');
  const overlay = page.getByTestId('replay-view');
  await expect(overlay).toBeVisible();
  expect(await focusPlace(page)).toBe('overlay');
  const parts = await inertParts(page);
  expect(Object.keys(parts).length).toBeGreaterThanOrEqual(2);
  expect(Object.entries(parts).filter(([, inert]) => !inert)).toEqual([]);
  await expect(page.getByTestId('replay-badge')).toHaveAttribute('data-state', /reproduced|diverged|error/, {
    timeout: 180_000,
  });
  expect(await lowContrast(page, '[data-testid="replay-view"]')).toEqual([]);

  // Round the overlay's controls twice each way: the focus never leaves it.
  const count = await overlay.evaluate(
    (el) => el.querySelectorAll('button:not(:disabled), select, input, canvas[tabindex], [tabindex="0"]').length,
  );
  expect(count).toBeGreaterThan(5);
  let sawCanvas = false;
  for (const key of ['Tab', 'Shift+Tab']) {
    for (let i = 0; i < 2 * count + 2; i++) {
      await page.keyboard.press(key);
      expect(await focusPlace(page), `after ${i + 1} × ${key}`).toBe('overlay');
      const ring = await page.evaluate(() => {
        const a = document.activeElement;
        return a instanceof HTMLCanvasElement ? getComputedStyle(a).outlineStyle : null;
      });
      if (ring !== null) {
        sawCanvas = true;
        expect(ring).not.toBe('none');
      }
    }
  }
  // The 3D view is one of the stops, and shows that it has the focus.
  expect(sawCanvas).toBe(true);

  // Escape from inside a picker too: the overlay closes, the link that opened it has the focus.
  await page.getByTestId('replay-candidate').focus();
  await page.keyboard.press('Escape');
  await expect(overlay).toBeHidden();
  await expect(link).toBeFocused();
  expect(Object.values(await inertParts(page)).some((x) => x)).toBe(false);

  // Opened from a run card (the walker is stored by now): closing returns to that card's Replay button.
  await expect(runRows(page)).toHaveCount(1);
  await runRows(page).first().getByRole('button', { name: 'Replay' }).click();
  await expect(overlay).toBeVisible();
  expect(await focusPlace(page)).toBe('overlay');
  await expect(page.getByTestId('replay-badge')).toHaveAttribute('data-state', /reproduced|diverged|error/, {
    timeout: 180_000,
  });
  await overlay.getByRole('button', { name: 'Close replay' }).click();
  await expect(overlay).toBeHidden();
  await expect(runRows(page).first().getByRole('button', { name: 'Replay' })).toBeFocused();
  expect(errors).toEqual([]);
});
