// "Play with a walker": the header link (and the address ?watch=course&play) opens play mode on
// the shipped course walker, the shipped walker evolved to turn (docs/page.md has what was measured
// of it: upright after the default pushes, at flags moved 90 degrees aside). Play mode starts once
// its replay has the candidate; leaving it finds that replay.
import { readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { watchConsole } from './helpers.ts';

const course = JSON.parse(readFileSync(new URL('../examples/course-capture.json', import.meta.url), 'utf8')) as {
  best: Array<{ generation: number; candidate: number }>;
};
const P = 'window.__ragdollPlay';

test('Play with a walker opens play mode on the course walker, as a link and as an address', async ({ page }) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  const { generation: g, candidate: c } = course.best[0];
  await page.goto('./');
  await page.getByTestId('play-walker').click();
  await page.waitForFunction(`${P}?.open && ${P}.running && ${P}.time > 0.5`, undefined, {
    timeout: 180_000,
    polling: 100,
  });
  await expect(page.getByTestId('play-label')).toContainText('not a replay');
  // The course walker's own task: its last flag, its best candidate.
  expect(await page.evaluate(`${P}.flag`)).toEqual({ x: 7.5, z: 2.5 });
  await expect(page.getByTestId('play-view')).toContainText(`Watch a course · generation ${g}, candidate ${c}`);
  await page.keyboard.press('Escape');
  await page.waitForFunction(`!${P}.open`, undefined, { timeout: 30_000, polling: 100 });
  await expect(page.getByTestId('replay-view')).toBeVisible();
  await expect(page.getByTestId('replay-candidate')).toHaveValue(String(c));

  // As an address: the same; the address keeps saying so while play mode is open.
  await page.goto('./?watch=course&play');
  await page.waitForFunction(`${P}?.open && ${P}.running`, undefined, { timeout: 180_000, polling: 100 });
  expect(await page.evaluate(`${P}.flag`)).toEqual({ x: 7.5, z: 2.5 });
  expect(new URL(page.url()).search).toBe('?watch=course&play');
  // Leaving play mode takes &play out: the replay is what is on screen.
  await page.keyboard.press('Escape');
  await page.waitForFunction(`!${P}.open`, undefined, { timeout: 30_000, polling: 100 });
  await expect(page).toHaveURL(/\?watch=course$/);
  expect(errors).toEqual([]);
});
