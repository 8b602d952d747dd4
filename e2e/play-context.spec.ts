// Play mode draws on the page's one WebGL context: from the walker's replay, play mode borrows
// the live view's canvas (as the replay does) instead of making a context of its own, and draws
// through the page's render loop, so the page's ?fps cap holds there too.
import { expect, test } from '@playwright/test';
import { watchConsole } from './helpers.ts';

const P = 'window.__ragdollPlay';

test('play mode holds no WebGL context of its own and keeps the page frame cap', async ({ page }) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  // Every WebGL context the page makes, kept to be counted (a probe the page lets go is lost then).
  await page.addInitScript(() => {
    const made: (WebGLRenderingContext | WebGL2RenderingContext)[] = [];
    (window as unknown as { __contexts: typeof made }).__contexts = made;
    const get = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (this: HTMLCanvasElement, kind: string, ...rest: unknown[]) {
      const ctx = (get as (...a: unknown[]) => RenderingContext | null).call(this, kind, ...rest);
      if (ctx && /webgl/.test(kind) && !made.includes(ctx as WebGLRenderingContext))
        made.push(ctx as WebGLRenderingContext);
      return ctx;
    } as typeof get;
  });
  const live = () =>
    page.evaluate(
      () =>
        (window as unknown as { __contexts: WebGLRenderingContext[] }).__contexts.filter((c) => !c.isContextLost())
          .length,
    );
  await page.goto('./?watch=walker&fps=12');
  await expect(page.getByTestId('replay-badge')).toHaveAttribute('data-state', 'reproduced', { timeout: 150_000 });
  expect(await live()).toBe(1);
  await expect(page.getByTestId('play-toggle')).toBeEnabled();
  await page.getByTestId('play-toggle').click();
  await page.waitForFunction(`${P}?.open && ${P}.running && ${P}.time > 2 && ${P}.fps > 0`, undefined, {
    timeout: 120_000,
    polling: 100,
  });
  // One context for the page, and play mode draws on the live view's canvas.
  expect(await live()).toBe(1);
  expect(await page.evaluate(() => document.querySelector('[data-testid="play-canvas"]')?.id)).toBe('scene');
  // The page's cap (?fps=12, a frame at most every 83 ms less 2 ms of slack) holds in play mode.
  expect(await page.evaluate(`${P}.fps`)).toBeLessThanOrEqual(12.5);
  await page.keyboard.press('Escape');
  await page.waitForFunction(`!${P}.open`, undefined, { timeout: 30_000, polling: 100 });
  // The canvas went back to the replay, still the one context.
  expect(
    await page.evaluate(() => document.getElementById('scene')?.closest('[data-testid="replay-view"]') !== null),
  ).toBe(true);
  expect(await live()).toBe(1);
  expect(errors).toEqual([]);
});
