// A lost WebGL context (a GPU reset, the browser reclaiming contexts; forced here with the
// WEBGL_lose_context extension in Chromium): the page says the 3D view is gone for now, evolution
// goes on, and when the browser gives the context back the view draws again, also with nothing
// moving (before Evolve).
import { expect, test, type Page } from '@playwright/test';
import { startRun, waitForGenerations, watchConsole, completedGenerations } from './helpers.ts';

/** Loses (or restores) the 3D view's context through the extension, kept from before the loss. */
function lose(page: Page, how: 'loseContext' | 'restoreContext'): Promise<void> {
  return page.evaluate((m) => {
    const w = window as unknown as { loseExt?: WEBGL_lose_context };
    const canvas = document.getElementById('scene') as HTMLCanvasElement;
    w.loseExt ??= (canvas.getContext('webgl2') ?? canvas.getContext('webgl'))!.getExtension('WEBGL_lose_context')!;
    w.loseExt[m]();
  }, how);
}

/**
 * How many distinct colours the view's canvas shows, copied in the frame after a render of the
 * page's own (a drawing buffer is only readable until it is presented): one for a blank canvas.
 */
function colours(page: Page): Promise<number> {
  return page.evaluate(
    () =>
      new Promise<number>((done) => {
        const canvas = document.getElementById('scene') as HTMLCanvasElement;
        requestAnimationFrame(() => {
          const c = document.createElement('canvas');
          c.width = 64;
          c.height = 64;
          const g = c.getContext('2d', { willReadFrequently: true })!;
          g.drawImage(canvas, 0, 0, 64, 64);
          const d = g.getImageData(0, 0, 64, 64).data;
          const seen = new Set<number>();
          for (let i = 0; i < d.length; i += 4) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2] | (d[i + 3] << 24));
          done(seen.size);
        });
      }),
  );
}

test('a lost WebGL context: the page says so, evolution goes on, the view comes back', async ({ page }) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./');
  // The ragdoll standing at the start, drawn.
  await expect.poll(() => page.evaluate(() => window.__ragdoll?.screenPosition(0) ?? null)).not.toBeNull();
  await expect.poll(() => colours(page)).toBeGreaterThan(8);
  const note = page.locator('#gl-lost');
  await expect(note).toBeHidden();

  // Before Evolve: nothing moves, and the view must still be drawn again once restored.
  await lose(page, 'loseContext');
  await expect(note).toBeVisible();
  await expect(note).toContainText('WebGL');
  // The colour count tells a drawn view from a blank one.
  await expect.poll(() => colours(page)).toBeLessThanOrEqual(2);
  await expect.poll(() => page.evaluate(() => window.__ragdoll!.glLost)).toBe(true);
  await lose(page, 'restoreContext');
  await expect(note).toBeHidden();
  await expect.poll(() => colours(page)).toBeGreaterThan(8);

  // During a run: lost, the generations keep coming; restored, the view draws the run again.
  await startRun(page, {
    population: 4,
    elitism: 1,
    generations: 100_000,
    episodeSeconds: 1,
    workers: 1,
    speed: 'Max',
  });
  await waitForGenerations(page, 1);
  await lose(page, 'loseContext');
  await expect(note).toBeVisible();
  const atLoss = await completedGenerations(page);
  await waitForGenerations(page, atLoss + 2);
  await expect(note).toBeVisible();
  await lose(page, 'restoreContext');
  await expect(note).toBeHidden();
  await expect.poll(() => colours(page)).toBeGreaterThan(8);
  await expect.poll(() => page.evaluate(() => window.__ragdoll!.glLost)).toBe(false);
  const atRestore = await completedGenerations(page);
  await waitForGenerations(page, atRestore + 1);
  await page.getByRole('button', { name: 'Stop', exact: true }).click();
  expect(errors).toEqual([]);
});
