// Play mode (src/app/play): from the replay of the shipped walker, a "Play live" toggle runs its
// genome live in a worker; a push (Space, and a drag from a body part) acts and is drawn, the flag
// moves (arrow keys, and a drag of its pole), Reset starts over, and leaving returns to the replay
// where it was, its bit-for-bit verdict untouched. The same steps in Chromium (Playwright) and
// Firefox ESR (puppeteer-core over WebDriver BiDi; Playwright cannot drive a stock Firefox).
import { existsSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { type Page as PPage } from 'puppeteer-core';
import { FIREFOX, launchFirefox } from './firefox-helpers.ts';
import { watchConsole } from './helpers.ts';

/** What the steps need of a browser: both drivers evaluate expressions and move the mouse. */
interface Driver {
  value<T>(expr: string): Promise<T>;
  until(expr: string, timeoutMs?: number): Promise<void>;
  press(key: 'Space' | 'ArrowLeft' | 'Escape'): Promise<void>;
  click(testid: string): Promise<void>;
  drag(x1: number, y1: number, x2: number, y2: number): Promise<void>;
}

function playwrightDriver(page: Page): Driver {
  return {
    value: (expr) => page.evaluate(expr),
    until: async (expr, timeout = 60_000) => {
      await page.waitForFunction(expr, undefined, { timeout, polling: 100 });
    },
    press: (key) => page.keyboard.press(key),
    click: (id) => page.getByTestId(id).click(),
    drag: async (x1, y1, x2, y2) => {
      await page.mouse.move(x1, y1);
      await page.mouse.down();
      await page.mouse.move(x2, y2, { steps: 6 });
      await page.mouse.up();
    },
  };
}

function puppeteerDriver(page: PPage): Driver {
  return {
    value: (expr) => page.evaluate(expr) as Promise<never>,
    until: async (expr, timeout = 60_000) => {
      await page.waitForFunction(expr, { timeout, polling: 100 });
    },
    // WebDriver BiDi knows the space bar as ' ', not 'Space'.
    press: (key) => page.keyboard.press(key === 'Space' ? ' ' : key),
    click: (id) => page.click(`[data-testid="${id}"]`),
    drag: async (x1, y1, x2, y2) => {
      await page.mouse.move(x1, y1);
      await page.mouse.down();
      await page.mouse.move(x2, y2, { steps: 6 });
      await page.mouse.up();
    },
  };
}

const P = 'window.__ragdollPlay';
const testid = (id: string) => `document.querySelector('[data-testid="${id}"]')`;

interface Seen {
  label: string;
  flagStep: number;
  flagDragged: number;
  resetTime: number;
  beforeReset: number;
  scrubBefore: string;
  scrubAfter: string;
  badgeAfter: string;
  pushes: number;
  arrowFrames: number;
}

/**
 * The steps, on the page showing the walker's replay; returns what the assertions check. `drawn`:
 * the browser has WebGL (headless Firefox here has none: play mode then simulates without a 3D
 * view, and the steps that need one, the arrows and the drags, are left out).
 */
async function playSteps(d: Driver, drawn: boolean): Promise<Seen> {
  await d.until(`${testid('replay-badge')}?.dataset.state === 'reproduced'`, 150_000);
  // Pause the replay: leaving play mode must find it at this very frame.
  if ((await d.value<string>(`document.querySelector('.replay-play').textContent`)) === 'Pause')
    await d.value(`document.querySelector('.replay-play').click()`);
  const scrubBefore = await d.value<string>(`${testid('replay-scrubber')}.value`);
  await d.until(`!${testid('play-toggle')}.disabled`);
  await d.click('play-toggle');
  await d.until(`${P}?.open && ${P}.running && ${P}.time > 1`);
  const label = await d.value<string>(`${testid('play-label')}.textContent`);

  // Push from behind (Space), then a drag from the pelvis: both applied, an arrow drawn while they act.
  await d.press('Space');
  await d.until(`${P}.pushesApplied === 1 && ${P}.arrowFrames > ${drawn ? 0 : -1}`);
  if (drawn) {
    // The walker moves between reading where its pelvis is drawn and the press landing there (a
    // loaded machine draws a few frames a second): a press that found empty space orbits the
    // camera instead, so try again from where the pelvis is now.
    for (let tries = 0; ; tries++) {
      const s = await d.value<{ x: number; y: number }>(
        `(() => { const p = ${P}.pelvis; return ${P}.screenOf(p.x, p.y, p.z); })()`,
      );
      await d.drag(s.x, s.y, s.x + 80, s.y + 10);
      try {
        await d.until(`${P}.pushesApplied === 2`, 5_000);
        break;
      } catch (e) {
        if (tries >= 5) throw e;
      }
    }
  }
  const arrowFrames = await d.value<number>(`${P}.arrowFrames`);

  // The flag, first put 2.5 m beyond the walker and 3 m to its right as the camera sees them (the
  // walker may have turned or fallen: its own heading says nothing of the view): four presses of
  // the left arrow move it 2 m left, 1 m right of the walker, on screen; a drag of its pole moves it again.
  await d.value(
    `(() => { const p = ${P}.pelvis, f = ${P}.viewForward; ${P}.setFlag(p.x + 2.5 * f.x - 3 * f.z, p.z + 2.5 * f.z + 3 * f.x); })()`,
  );
  const f0 = await d.value<{ x: number; z: number }>(`${P}.flag`);
  for (let i = 0; i < 4; i++) await d.press('ArrowLeft');
  await d.until(`Math.hypot(${P}.flag.x - ${f0.x}, ${P}.flag.z - ${f0.z}) > 1.9`);
  const f1 = await d.value<{ x: number; z: number }>(`${P}.flag`);
  const flagStep = Math.hypot(f1.x - f0.x, f1.z - f0.z);
  if (drawn) {
    // The top of the pole, by the cloth: above a walker that may have fallen at its foot.
    // The following camera moves between reading where the pole is drawn and the press: try again
    // from where it is drawn now (a press that missed it orbits the camera instead).
    // The walker heads for the flag and may stand in front of its pole: press the highest point
    // of the pole that a press there would take (the page says which, without pressing).
    const seenPicks: string[] = [];
    for (let tries = 0; ; tries++) {
      const fs = await d.value<{ x: number; y: number; seen: string }>(`(() => {
        const r = ${testid('play-canvas')}.getBoundingClientRect();
        const seen = [];
        for (const y of [1.85, 1.6, 1.35, 1.1, 0.85, 0.6, 0.35]) {
          const s = ${P}.screenOf(${f1.x}, y, ${f1.z});
          if (s.x < r.left + 2 || s.x > r.right - 2 || s.y < r.top + 2 || s.y > r.bottom - 2) { seen.push(y + ' m off screen (' + s.x.toFixed(0) + ',' + s.y.toFixed(0) + ')'); continue; }
          const pick = ${P}.pickAt(s.x, s.y);
          if (pick === 'flag') return { ...s, seen: 'at ' + s.x.toFixed(0) + ',' + s.y.toFixed(0) };
          seen.push(y + ' m takes ' + pick);
        }
        return { x: NaN, y: NaN, seen: 'none free (' + seen.join(', ') + '; canvas ' + [r.left, r.top, r.width, r.height].map(Math.round).join(',') + '; flag ' + ${P}.flag.x.toFixed(2) + ',' + ${P}.flag.z.toFixed(2) + ')' };
      })()`);
      seenPicks.push(fs.seen);
      if (Number.isFinite(fs.x)) await d.drag(fs.x, fs.y, fs.x - 120, fs.y + 40);
      try {
        await d.until(`Math.hypot(${P}.flag.x - ${f1.x}, ${P}.flag.z - ${f1.z}) > 0.3`, 5_000);
        break;
      } catch (e) {
        if (tries >= 7)
          throw new Error(
            `the flag's pole was not dragged in ${tries + 1} tries (presses at: ${seenPicks.join('; ')}): ${String(e)}`,
          );
      }
    }
  }
  const f2 = await d.value<{ x: number; z: number }>(`${P}.flag`);
  const flagDragged = Math.hypot(f2.x - f1.x, f2.z - f1.z);
  const pushes = await d.value<number>(`${P}.pushesApplied`);

  // Reset: back to the start, the task's flag (10 m ahead), no pushes.
  await d.until(`${P}.time > 2`);
  const beforeReset = await d.value<number>(`${P}.time`);
  await d.click('play-reset');
  await d.until(
    `${P}.running && ${P}.time < ${beforeReset - 1} && ${P}.pushesApplied === 0 && ${P}.flag.x === 10 && ${P}.flag.z === 0`,
  );
  const resetTime = await d.value<number>(`${P}.time`);

  // Leave: the replay again, where it was.
  await d.press('Escape');
  await d.until(`!${P}.open && ${testid('play-view')}.hidden && !${testid('replay-view')}.hidden`);
  const scrubAfter = await d.value<string>(`${testid('replay-scrubber')}.value`);
  const badgeAfter = await d.value<string>(`${testid('replay-badge')}.textContent`);
  return {
    label,
    flagStep,
    flagDragged,
    resetTime,
    beforeReset,
    scrubBefore,
    scrubAfter,
    badgeAfter,
    pushes,
    arrowFrames,
  };
}

function check(seen: Seen, drawn: boolean): void {
  expect(seen.label).toContain('not a replay');
  expect(seen.pushes).toBe(drawn ? 2 : 1);
  if (drawn) expect(seen.arrowFrames).toBeGreaterThan(0);
  // Four steps of 0.5 m along the camera's forward (fixed while it follows); without a view along
  // the walker's heading, which turns between the presses.
  if (drawn) expect(seen.flagStep).toBeCloseTo(2, 9);
  else {
    expect(seen.flagStep).toBeGreaterThan(1.9);
    expect(seen.flagStep).toBeLessThanOrEqual(2 + 1e-9);
  }
  if (drawn) expect(seen.flagDragged).toBeGreaterThan(0.3);
  expect(seen.resetTime).toBeLessThan(seen.beforeReset - 1);
  expect(seen.scrubAfter).toBe(seen.scrubBefore);
  expect(seen.badgeAfter).toContain('reproduced bit-for-bit');
}

test('Chromium: play the walker live, push it, move its flag, reset, and return to the replay where it was', async ({
  page,
}) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./?watch=walker');
  const seen = await playSteps(playwrightDriver(page), true);
  check(seen, true);
  // The page says how it keeps up (measured), and play mode left nothing behind in the replay.
  await expect(page.getByTestId('play-view')).toBeHidden();
  expect(errors).toEqual([]);
});

test('Firefox: the same steps (those that need WebGL only where it has it)', async ({ baseURL }) => {
  test.skip(!existsSync(FIREFOX), `Firefox not found at ${FIREFOX} (install firefox-esr, or set FIREFOX_PATH)`);
  test.setTimeout(300_000);
  const browser = await launchFirefox();
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1280, height: 800 });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(`${baseURL}?watch=walker`, { waitUntil: 'load' });
    const drawn = (await page.evaluate(`!!document.createElement('canvas').getContext('webgl2')`)) as boolean;
    check(await playSteps(puppeteerDriver(page), drawn), drawn);
    expect(errors).toEqual([]);
  } finally {
    await browser.close();
  }
});
