// The Gait panel (src/app/gait): a watched walker's joint curves over the gait cycle against the
// human band, and its figures, in Chromium (on a phone's screen too) and in Firefox ESR.
import { existsSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { artifactPath, contrasts, watchConsole } from './helpers.ts';
import { FIREFOX, launchFirefox } from './firefox-helpers.ts';

const CHARTS = ['hip', 'knee', 'ankle', 'trunkLean', 'shoulder'];

/** The panel's figures as { label: value }. */
function figures(page: Page): Promise<Record<string, string>> {
  return page.evaluate(() =>
    Object.fromEntries(
      Array.from(document.querySelectorAll('[data-testid="gait-figures"] tbody tr')).map((r) => [
        r.querySelector('th')!.textContent,
        r.querySelector('td')!.textContent,
      ]),
    ),
  );
}

async function openWalker(page: Page): Promise<void> {
  await page.goto('./?watch=walker');
  await expect(page.getByTestId('replay-view')).toBeVisible();
  // The panel appears with the re-simulation's recording.
  await expect(page.getByTestId('gait-panel')).toBeVisible({ timeout: 120_000 });
}

test('the watched walker: hip, knee, ankle, trunk and shoulder over the cycle with the human band, and its figures', async ({
  page,
}) => {
  test.setTimeout(180_000);
  const errors = watchConsole(page);
  await openWalker(page);
  const panel = page.getByTestId('gait-panel');
  for (const c of CHARTS) {
    const chart = page.getByTestId(`gait-chart-${c}`);
    await expect(chart.locator('canvas')).toHaveCount(1);
    await expect(chart.locator('figcaption')).toContainText('RMS');
  }
  const f = await figures(page);
  // examples/walker.json walks about 0.6 m/s in 10 s (docs/walking.md): a speed, a cadence, no effort without torques.
  expect(Number(/^([\d.]+) m\/s$/.exec(f['speed'])![1])).toBeGreaterThan(0.3);
  expect(Number(/^(\d+) \/min$/.exec(f['cadence'])![1])).toBeGreaterThan(60);
  expect(f['hip RMS from human']).toMatch(/^[\d.]+° \(\d+ % in band\)$/);
  await expect(panel).toContainText('Kadaba');
  expect(errors).toEqual([]);
});

test('on a phone (390 x 844) the panel fits the screen, one chart a row, its text readable', async ({ browser }) => {
  test.setTimeout(180_000);
  const context = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2 });
  const page = await context.newPage();
  await openWalker(page);
  const panel = page.getByTestId('gait-panel');
  await panel.scrollIntoViewIfNeeded();
  const box = (await panel.boundingBox())!;
  expect(box.x).toBeGreaterThanOrEqual(0);
  expect(box.x + box.width).toBeLessThanOrEqual(390 + 1);
  // Nothing inside wider than the panel (no sideways scrolling to read a chart or a figure).
  const wide = await page.evaluate(() => {
    const p = document.querySelector<HTMLElement>('[data-testid="gait-panel"]')!;
    const r = p.getBoundingClientRect();
    return Array.from(p.querySelectorAll<HTMLElement>('canvas, table, figure'))
      .map((e) => e.getBoundingClientRect())
      .filter((b) => b.right > r.right + 1 || b.left < r.left - 1).length;
  });
  expect(wide).toBe(0);
  // One chart a row: each chart starts below the one before.
  const tops = await page.evaluate(() =>
    Array.from(document.querySelectorAll('[data-testid^="gait-chart-"]')).map((e) => e.getBoundingClientRect().top),
  );
  expect(tops.length).toBe(CHARTS.length);
  for (let i = 1; i < tops.length; i++) expect(tops[i]).toBeGreaterThan(tops[i - 1]);
  for (const c of await contrasts(page, '[data-testid="gait-panel"]', 'th, td, figcaption, p'))
    expect(c.ratio, c.text).toBeGreaterThanOrEqual(4.5);
  // What a phone shows: the panel's top (its first charts), then its figures.
  await page.evaluate(() => document.querySelector('[data-testid="gait-panel"]')!.scrollIntoView({ block: 'start' }));
  await page.screenshot({ path: artifactPath('gait-panel-phone.png') });
  await page.evaluate(() => document.querySelector('[data-testid="gait-figures"]')!.scrollIntoView({ block: 'start' }));
  await page.screenshot({ path: artifactPath('gait-panel-phone-figures.png') });
  await context.close();
});

test('Firefox ESR shows the same panel', async ({ baseURL }) => {
  test.skip(!existsSync(FIREFOX), `Firefox not found at ${FIREFOX} (install firefox-esr, or set FIREFOX_PATH)`);
  test.setTimeout(240_000);
  const browser = await launchFirefox();
  try {
    const page = await browser.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(new URL('./?watch=walker', baseURL).href, { waitUntil: 'load' });
    await page.waitForFunction(
      () => {
        const p = document.querySelector<HTMLElement>('[data-testid="gait-panel"]');
        return p !== null && !p.hidden && p.querySelectorAll('canvas').length === 5;
      },
      { timeout: 180_000 },
    );
    const speed = await page.evaluate(
      () =>
        Array.from(document.querySelectorAll('[data-testid="gait-figures"] tbody tr'))
          .find((r) => r.querySelector('th')!.textContent === 'speed')!
          .querySelector('td')!.textContent,
    );
    expect(speed).toMatch(/^[\d.]+ m\/s$/);
    expect(Number(speed!.split(' ')[0])).toBeGreaterThan(0.3);
    expect(errors).toEqual([]);
  } finally {
    await browser.close();
  }
});
