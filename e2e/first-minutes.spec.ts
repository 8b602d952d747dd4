// The page's first minutes as a newcomer sees them: the ragdoll standing before Evolve with a line
// saying what to expect, controls readable (contrast >= 4.5:1) and the 3D view's keyboard focus
// visible, and a toggle that hides the view so evolution gets the CPU.
import { expect, test, type Page } from '@playwright/test';
import { startRun, waitForGenerations, watchConsole } from './helpers.ts';

/** WCAG contrast of every visible button's text against the first opaque background behind it. */
function contrasts(page: Page): Promise<Array<{ text: string; ratio: number }>> {
  return page.evaluate(() => {
    const rgb = (c: string) => (c.match(/[\d.]+/g) ?? []).map(Number);
    const lum = ([r, g, b]: number[]) => {
      const f = (v: number) => { const s = v / 255; return s <= 0.03928 ? s / 12.92 : ((s + 0.055) / 1.055) ** 2.4; };
      return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b);
    };
    const background = (el: Element | null): number[] => {
      for (let e = el; e; e = e.parentElement) {
        const c = rgb(getComputedStyle(e).backgroundColor);
        if (c.length >= 3 && (c.length < 4 || c[3] > 0.9)) return c;
      }
      return [15, 19, 26];
    };
    return Array.from(document.querySelectorAll<HTMLButtonElement>('button'))
      .filter((b) => b.offsetParent !== null && !b.disabled && b.textContent!.trim() !== '')
      .map((b) => {
        const a = lum(rgb(getComputedStyle(b).color)), c = lum(background(b));
        return { text: b.textContent!.trim(), ratio: (Math.max(a, c) + 0.05) / (Math.min(a, c) + 0.05) };
      });
  });
}

test('before Evolve the ragdoll stands at the start and the page says what to expect', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('./');
  await expect.poll(() => page.evaluate(() => window.__ragdoll?.screenPosition(0) ?? null)).not.toBeNull();
  await expect(page.locator('#scene-info')).toContainText('What to expect');
  await expect(page.locator('#scene-info')).toContainText('generation');
  // Another task: no measured figures for it, so no promise.
  await page.getByLabel('Task', { exact: true }).selectOption('stand');
  await expect(page.locator('#scene-info')).not.toContainText('What to expect');
  expect(errors).toEqual([]);
});

test('every button reads at 4.5:1 or more, and the 3D view shows keyboard focus', async ({ page }) => {
  await page.goto('./');
  const low = (await contrasts(page)).filter((c) => c.ratio < 4.5);
  expect(low).toEqual([]);
  await page.locator('#scene').focus();
  expect(await page.locator('#scene').evaluate((c) => getComputedStyle(c).outlineStyle)).not.toBe('none');
});

test('"Hide the 3D view" stops drawing while the run goes on', async ({ page }) => {
  test.setTimeout(180_000);
  await page.goto('./');
  await startRun(page, { population: 4, elitism: 1, generations: 30, episodeSeconds: 1, speed: 'Max' });
  await waitForGenerations(page, 1);
  await page.getByTestId('hide-view').check();
  await expect(page.locator('#view-hidden-note')).toBeVisible();
  const frames = await page.evaluate(() => window.__ragdoll!.frames);
  const done = Number(await page.getByTestId('generation').textContent());
  await waitForGenerations(page, done + 2);
  expect(await page.evaluate(() => window.__ragdoll!.frames)).toBe(frames);
  await page.getByTestId('hide-view').uncheck();
  await expect.poll(() => page.evaluate(() => window.__ragdoll!.frames)).toBeGreaterThan(frames);
});

/** Pairs of the given visible elements whose boxes overlap. */
function overlaps(page: Page, selectors: string[]): Promise<string[]> {
  return page.evaluate((sels) => {
    const boxes = sels.flatMap((s) => Array.from(document.querySelectorAll<HTMLElement>(s)).filter((e) => e.offsetParent !== null).map((e) => ({ s, r: e.getBoundingClientRect() })));
    const out: string[] = [];
    for (let i = 0; i < boxes.length; i++) for (let j = i + 1; j < boxes.length; j++) {
      const a = boxes[i].r, b = boxes[j].r;
      if (a.left < b.right - 1 && b.left < a.right - 1 && a.top < b.bottom - 1 && b.top < a.bottom - 1) out.push(`${boxes[i].s} / ${boxes[j].s}`);
    }
    return out;
  }, selectors);
}

test('at phone width (390 px) nothing on the view covers anything else, and the replay keeps its controls on screen', async ({ page }) => {
  test.setTimeout(180_000);
  await page.setViewportSize({ width: 390, height: 844 });
  await page.goto('./');
  await expect(page.locator('#scene-info')).toContainText('Press Evolve');
  expect(await overlaps(page, ['.toolbar > *', '#scene-info', '#selected-info'])).toEqual([]);
  await page.getByTestId('watch-walker').click();
  await expect(page.getByTestId('replay-badge')).toHaveAttribute('data-state', /reproduced|diverged|error/, { timeout: 120_000 });
  for (const name of ['Camera: follow', 'Restart', 'Close replay']) {
    const box = (await page.getByTestId('replay-view').getByRole('button', { name }).boundingBox())!;
    expect(box.x).toBeGreaterThanOrEqual(0);
    expect(box.x + box.width).toBeLessThanOrEqual(390);
  }
  const speed = (await page.getByTestId('replay-view').getByLabel('Playback speed').boundingBox())!;
  expect(speed.x + speed.width).toBeLessThanOrEqual(390);
  await page.screenshot({ path: 'e2e/artifacts/phone-replay.png' });
});
