// Compare generations in the replay: "Race" replays the bests of the chosen generations side by
// side, one lane each on one clock, each re-simulated and checked against its record; a bad list
// is refused with the reason; "End race" goes back to the selected candidate.
import { expect, test } from '@playwright/test';
import { watchConsole } from './helpers.ts';
import { readVerdict } from './runs-helpers.ts';

test('a race of three generations of the walker, side by side, each reproduced bit-for-bit', async ({ page }) => {
  test.setTimeout(300_000);
  const errors = watchConsole(page);
  await page.goto('./?watch=walker');
  expect((await readVerdict(page)).badge).toContain('reproduced bit-for-bit');
  const canvas = page.locator('[data-testid="replay-view"] .replay-stage canvas:not([hidden])');
  const legend = page.getByTestId('race-legend');

  await page.getByTestId('race-generations').fill('0, 99');
  await page.getByTestId('race').click();
  await expect(legend).toHaveAttribute('data-state', 'error');
  await expect(legend).toContainText('"99" is not a generation of this run (0 to 40, or "last")');

  await page.getByTestId('race-generations').fill('0, 20, last');
  await page.getByTestId('race').click();
  await expect(legend).toHaveAttribute('data-state', /reproduced|diverged|error/, { timeout: 240_000 });
  await expect(legend).toHaveAttribute('data-state', 'reproduced');
  await expect(legend).toContainText('each reproduced bit-for-bit');
  expect(
    await legend.locator('.race-lane').evaluateAll((els) => els.map((e) => e.getAttribute('data-generation'))),
  ).toEqual(['0', '20', '40']);
  await expect(canvas).toHaveAttribute('data-race-lanes', '3');
  // Let the pack walk a few seconds before the picture.
  await expect
    .poll(() => page.getByTestId('replay-scrubber').evaluate((e) => Number((e as HTMLInputElement).value)), {
      timeout: 120_000,
    })
    .toBeGreaterThan(180);
  await page.screenshot({ path: '/tmp/follow/race.png' });

  await page.getByTestId('race-end').click();
  await expect(legend).toBeHidden();
  await expect(canvas).not.toHaveAttribute('data-race-lanes', /./);
  expect(errors).toEqual([]);
});
