// "Watch a walker" right after a run is stopped, the page's slowest case for the walker's first
// frame: the stopped run's view no longer keeps the (software) compositor busy, the overlay's
// first walker frame is on screen before the check starts to compete with it for the CPU (the
// genome's rebuild on the main thread, the re-simulation in a worker), and the verdict still
// comes from that re-simulation, bit for bit. In Chromium (software WebGL) and Firefox ESR.
import { existsSync, readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { startRun, waitForGenerations, watchConsole } from './helpers.ts';
import { FIREFOX, launchFirefox } from './firefox-helpers.ts';
import { readVerdict } from './runs-helpers.ts';

const walker = JSON.parse(readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8')) as {
  best: Array<{ generation: number; candidate: number }>;
  generations: Array<{ fitness: number[] }>;
};
const { generation: G, candidate: C } = walker.best[0];
const RECORDED = walker.generations[G].fitness[C].toPrecision(17);
// Far more generations than can finish before Stop, however fast the machine.
const SMALL = { population: 8, episodeSeconds: 2, generations: 100_000 } as const;

/** Where the page's marks fell (ms), by name without the "ragdoll:" prefix: the last of each. */
const MARKS = `(() => Object.fromEntries(performance.getEntriesByType('mark').filter((m) => m.name.startsWith('ragdoll:replay')).map((m) => [m.name.slice(8), m.startTime])))()`;

test("after Evolve and Stop, the walker's check waits for its first frame on screen, and reproduces it", async ({
  page,
}) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./');
  await startRun(page, SMALL);
  await waitForGenerations(page, 1);
  // The badge's state when the first walker frame is drawn, and the live view's frame count then.
  await page.evaluate(() => {
    new MutationObserver((_, obs) => {
      if (!document.querySelector('[data-testid="replay-view"] canvas[data-pose-frame-at]')) return;
      const w = window as unknown as { atShown: { badge: string; frames: number } };
      w.atShown = {
        badge: document.querySelector<HTMLElement>('[data-testid="replay-badge"]')?.dataset.state ?? 'none',
        frames: window.__ragdoll!.frames,
      };
      obs.disconnect();
    }).observe(document.body, { subtree: true, attributes: true, attributeFilter: ['data-pose-frame-at'] });
  });
  await page.getByRole('button', { name: 'Stop', exact: true }).click();
  await page.getByTestId('watch-walker').click();
  await expect(page.getByTestId('replay-view')).toBeVisible();
  await expect
    .poll(() => page.evaluate(() => (window as unknown as { atShown?: { badge: string } }).atShown?.badge), {
      timeout: 60_000,
    })
    .toBe('pending');
  const v = await readVerdict(page);
  expect(v.badge).toContain('reproduced bit-for-bit');
  expect(v.recorded).toBe(RECORDED);
  expect(v.replayed).toBe(RECORDED);
  await expect(page.getByTestId('replay-generation')).toHaveValue(String(G));
  await expect(page.getByTestId('replay-candidate')).toHaveValue(String(C));

  // Drawn, then shown (two animation frames later); the check waited for it, or for the page's
  // 1 s target for it to pass (a timer never fires early; 5 ms for the clocks' rounding).
  await page.waitForFunction(() =>
    document.querySelector('[data-testid="replay-view"] canvas[data-pose-frame-shown-at]'),
  );
  const marks = (await page.evaluate(MARKS)) as Record<string, number>;
  expect(marks['replay-first-frame']).toBeGreaterThan(0);
  expect(marks['replay-first-shown']).toBeGreaterThan(marks['replay-first-frame']);
  expect(marks['replay-wait-frame']).toBeGreaterThan(0);
  expect(marks['replay-check']).toBeGreaterThanOrEqual(
    Math.min(marks['replay-first-shown'], marks['replay-wait-frame'] + 1000) - 5,
  );
  // The live view drew nothing while the replay covered it.
  const atShown = await page.evaluate(() => (window as unknown as { atShown: { frames: number } }).atShown.frames);
  expect(await page.evaluate(() => window.__ragdoll!.frames)).toBe(atShown);

  // Closed, the live view draws the stopped run again (paced, so it may take a moment).
  await page.getByRole('button', { name: 'Close replay' }).click();
  await expect.poll(() => page.evaluate(() => window.__ragdoll!.frames), { timeout: 60_000 }).toBeGreaterThan(atShown);
  expect(errors).toEqual([]);
});

test('Firefox ESR: after Evolve and Stop, Watch a walker reproduces the walker bit for bit, and the check waits for any first frame', async ({
  baseURL,
}) => {
  test.skip(!existsSync(FIREFOX), `Firefox not found at ${FIREFOX} (install firefox-esr, or set FIREFOX_PATH)`);
  test.setTimeout(300_000);
  const browser = await launchFirefox();
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1280, height: 800 });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(baseURL!, { waitUntil: 'load' });
    await page.waitForSelector('button[data-testid="evolve"], #evolve');
    // The small run, through the form's own fields (as startRun does in Chromium).
    await page.evaluate((r) => {
      const set = (label: string, value: string) => {
        const input = Array.from(document.querySelectorAll('label')).find((l) =>
          l.textContent?.trim().startsWith(label),
        )?.control as HTMLInputElement | null;
        if (!input) throw new Error(`no field "${label}"`);
        input.value = value;
        input.dispatchEvent(new Event('input', { bubbles: true }));
        input.dispatchEvent(new Event('change', { bubbles: true }));
      };
      set('Population', String(r.population));
      set('Episode (s)', String(r.episodeSeconds));
      set('Generations', String(r.generations));
    }, SMALL);
    await page.waitForFunction(() => !document.querySelector<HTMLButtonElement>('#evolve')?.disabled, { polling: 200 });
    await page.click('#evolve');
    await page.waitForFunction(() => Number(document.querySelector('[data-testid="generation"]')?.textContent) >= 1, {
      timeout: 180_000,
      polling: 500,
    });
    await page.click('#stop');
    await page.click('[data-testid="watch-walker"]');
    await page.waitForFunction(
      () =>
        /reproduced|diverged|error/.test(
          document.querySelector<HTMLElement>('[data-testid="replay-badge"]')?.dataset.state ?? '',
        ),
      { timeout: 240_000, polling: 200 },
    );
    const v = await page.evaluate(() => {
      const t = (id: string) => document.querySelector(`[data-testid="${id}"]`)?.textContent ?? '';
      const sel = (id: string) => document.querySelector<HTMLSelectElement>(`[data-testid="${id}"]`)?.value;
      return {
        badge: t('replay-badge'),
        recorded: t('recorded-fitness'),
        replayed: t('replayed-fitness'),
        g: sel('replay-generation'),
        c: sel('replay-candidate'),
      };
    });
    const marks = (await page.evaluate(MARKS)) as Record<string, number>;
    expect(v.badge).toContain('reproduced bit-for-bit');
    expect(v.recorded).toBe(RECORDED);
    expect(v.replayed).toBe(RECORDED);
    expect([v.g, v.c]).toEqual([String(G), String(C)]);
    // With WebGL the check waited for the walker's first frame (1 s at most); without it there is no frame and the check starts at once.
    // (Its first frame may come after the check has started: not waited for here.)
    if (marks['replay-wait-frame'] !== undefined)
      expect(marks['replay-check']).toBeGreaterThanOrEqual(
        Math.min(marks['replay-first-shown'] ?? Infinity, marks['replay-wait-frame'] + 1000) - 5,
      );
    else expect(marks['replay-first-frame']).toBeUndefined();
    expect(marks['replay-checked']).toBeGreaterThan(marks['replay-check']);
    expect(errors).toEqual([]);
  } finally {
    await browser.close();
  }
});
