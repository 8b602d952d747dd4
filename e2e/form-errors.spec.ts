// The settings say what is wrong in plain words, under the field that is wrong: a range as a rule
// ("must be at least 2", not the validator's "Too small: expected number to be >=2"), a negative
// custom weight refused at that weight, no weight above 0 said under the weight just set to 0;
// Evolve stays disabled meanwhile. Chromium and Firefox ESR (the form needs no WebGL).
import { existsSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { FIREFOX, launchFirefox } from './firefox-helpers.ts';
import { setField } from './helpers.ts';

const error = (id: string) => `#e-${id}`;

test('Chromium: range, negative weight and all-zero weights, each under its field', async ({ page }) => {
  await page.goto('./');
  const evolve = page.getByRole('button', { name: 'Evolve', exact: true });
  await setField(page, 'Population', '1');
  await expect(page.locator(error('population'))).toHaveText('must be at least 2');
  await expect(evolve).toBeDisabled();
  await setField(page, 'Population', '8');
  await expect(page.locator(error('population'))).toHaveText('');

  await page.getByLabel('Task', { exact: true }).selectOption('custom');
  await setField(page, 'weight: walk', '-1');
  await expect(page.locator(error('w_walk'))).toHaveText('must be 0 or more (0 leaves the term out)');
  await expect(evolve).toBeDisabled();
  await setField(page, 'weight: walk', '0');
  // Every weight at 0 now: said under the one just set to 0, not under the first.
  for (const id of ['reach', 'headHeight', 'thesisWalk', 'gaitWalk', 'robustWalk', 'humanGait', 'effort', 'course'])
    if (await page.getByLabel(`weight: ${id}`, { exact: true }).isVisible())
      if ((await page.getByLabel(`weight: ${id}`, { exact: true }).inputValue()) !== '0')
        await setField(page, `weight: ${id}`, '0');
  await setField(page, 'weight: walk', '0');
  await expect(page.locator(error('w_walk'))).toHaveText('at least one term needs a weight above 0');
  await expect(page.locator(error('w_reach'))).toHaveText('');
  await expect(evolve).toBeDisabled();
  const texts = await page.locator('.field-error').allTextContents();
  expect(texts.join(' | ')).not.toMatch(/Too small|Too big|Invalid input|expected/);
});

test('Firefox ESR: the same plain message under Population', async ({ baseURL }) => {
  test.skip(!existsSync(FIREFOX), `no Firefox at ${FIREFOX}`);
  test.setTimeout(120_000);
  const browser = await launchFirefox();
  try {
    const page = await browser.newPage();
    await page.goto(baseURL!, { waitUntil: 'load' });
    await page.waitForSelector('#f-population');
    await page.evaluate(() => {
      const el = document.querySelector<HTMLInputElement>('#f-population')!;
      el.value = '1';
      el.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await page.waitForFunction(() => document.querySelector('#e-population')?.textContent === 'must be at least 2', {
      timeout: 30_000,
    });
    expect(await page.evaluate(() => (document.querySelector('#evolve') as HTMLButtonElement).disabled)).toBe(true);
  } finally {
    await browser.close();
  }
});
