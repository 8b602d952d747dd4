// The main page as a person uses it: set a small run, press Evolve, watch generations complete
// live in the 3D view with the chart filling in; invalid settings are caught inline; Max speed,
// selecting a ragdoll, Stop (saved as stopped in the runs library) and Resume.
import { expect, test } from '@playwright/test';
import {
  artifactPath,
  pauseSettled,
  setField,
  startRun,
  waitForGenerations,
  waitIdle,
  watchConsole,
} from './helpers.ts';

test('Evolve runs generations live: counter, best fitness, chart points, no console errors', async ({ page }, info) => {
  const errors = watchConsole(page);
  await page.goto('./');
  await expect(page.getByTestId('generation')).toHaveText('0');
  // 1x: each generation plays for a whole episode while the search runs ahead (it does not wait
  // for the view); paused, the run holds its next generation for as long as the checks take.
  // Paused the moment a second generation is counted (pauseSettled), so it has generations left.
  await startRun(page, { population: 6, generations: 12, episodeSeconds: 1, workers: 1, speed: '1x' });

  expect(await pauseSettled(page, 2)).toBeLessThan(12);
  const pause = page.locator('#pause');
  await expect(pause).toHaveText('Resume');
  const chart = page.locator('#chart');
  await expect.poll(async () => Number(await chart.getAttribute('data-points'))).toBeGreaterThanOrEqual(2);
  const best = Number(await page.getByTestId('best-fitness').textContent());
  expect(best).toBeGreaterThanOrEqual(0);
  expect(best).toBeLessThanOrEqual(1);
  await expect(page.locator('#status-line')).toContainText(/paused · generation \d+\/12/);
  await expect(page.locator('#scene-info')).toContainText(/Generation \d+ · 6 ragdolls · 1x/);

  // The 3D view is drawing (WebGL 2 in headless Chromium runs on SwiftShader).
  const frames = await page.evaluate(() => window.__ragdoll!.frames);
  expect(frames).toBeGreaterThan(0);
  await page.screenshot({ path: info.outputPath('evolve.png') });
  await page.screenshot({ path: artifactPath('evolve.png') });

  await pause.click();
  await waitIdle(page);
  await expect(page.getByTestId('generation')).toHaveText('12');
  await expect(chart).toHaveAttribute('data-points', '12');
  await expect(page.locator('#messages')).toContainText('Run complete');
  expect(errors).toEqual([]);
});

test('bad settings are reported next to the field and keep Evolve disabled', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('./');
  const evolve = page.getByRole('button', { name: 'Evolve', exact: true });
  await expect(evolve).toBeEnabled();

  await setField(page, 'Population', '1');
  const popRow = page.locator('[data-field="population"]');
  await expect(popRow.locator('.field-error')).toContainText('2');
  await expect(page.getByLabel('Population', { exact: true })).toHaveAttribute('aria-invalid', 'true');
  await expect(evolve).toBeDisabled();

  await setField(page, 'Population', '8');
  await setField(page, 'Elitism', '8');
  await expect(page.locator('[data-field="elitism"] .field-error')).toContainText('less than population');
  await expect(evolve).toBeDisabled();
  await setField(page, 'Elitism', '2');
  await setField(page, 'Episode (s)', '');
  await expect(page.locator('[data-field="episodeSeconds"] .field-error')).toHaveText('required');
  await expect(evolve).toBeDisabled();
  await setField(page, 'Episode (s)', '0.1');
  await expect(page.locator('[data-field="episodeSeconds"] .field-error')).toContainText('0.25');
  await expect(evolve).toBeDisabled();
  await setField(page, 'Episode (s)', '2');
  await expect(evolve).toBeEnabled();
  await expect(page.locator('.field.invalid')).toHaveCount(0);

  // Every control explains itself on hover.
  const untitled = await page
    .locator('#controls input, #controls select')
    .evaluateAll((els) => els.filter((e) => !(e as HTMLElement).title).length);
  expect(untitled).toBe(0);
  expect(errors).toEqual([]);
});

test('Max speed loops the best, a click selects a ragdoll, Stop ends the run, Resume continues it', async ({
  page,
}) => {
  test.setTimeout(150_000);
  const errors = watchConsole(page);
  await page.goto('./');
  // Far more generations than can finish before Stop is pressed, however fast the machine.
  const GENERATIONS = 100_000;
  await startRun(page, {
    population: 4,
    elitism: 1,
    generations: GENERATIONS,
    episodeSeconds: 1,
    workers: 1,
    speed: 'Max',
  });
  await waitForGenerations(page, 2);
  await expect(page.locator('#scene-info')).toContainText('on a loop');

  // Click the looping champion: it becomes the selection, with its terms in the info panel.
  // Retried: a new champion may replace the one on screen (resetting the selection) meanwhile.
  await expect(async () => {
    const at = await page.evaluate(() => window.__ragdoll!.screenPosition(0));
    expect(at).not.toBeNull();
    await page.mouse.click(at!.x, at!.y);
    await expect(page.locator('#selected-info')).toContainText('Selected: candidate', { timeout: 1000 });
    // The default task's term, and the strict gait report of the candidate.
    await expect(page.locator('#selected-info')).toContainText('gaitWalk', { timeout: 1000 });
    await expect(page.getByTestId('selected-gait')).toContainText('steps', { timeout: 1000 });
  }).toPass({ timeout: 30_000 });

  const stop = page.getByRole('button', { name: 'Stop', exact: true });
  await stop.click();
  await waitIdle(page);
  await expect(page.locator('#messages')).toContainText('Stopped after');
  const done = Number(await page.getByTestId('generation').textContent());
  expect(done).toBeGreaterThanOrEqual(2);
  expect(done).toBeLessThan(GENERATIONS);
  await expect(page.getByRole('button', { name: 'Evolve', exact: true })).toBeEnabled();

  // The library has it as stopped, with every completed generation.
  const row = page.getByTestId('run-row').first();
  await expect(page.getByTestId('run-row')).toHaveCount(1);
  await expect(row.getByTestId('run-status')).toHaveText('stopped');
  await expect(row.getByTestId('run-generations')).toHaveText(String(done));

  // Resume continues the same stored run after its last generation; stopped again, it says so.
  await row.getByRole('button', { name: 'Resume' }).click();
  await expect(page.locator('#messages')).toContainText(`Resuming after generation ${done}`);
  await waitForGenerations(page, done + 1);
  // Evolved in this tab right now: the card says so (e2e/runs-live-status.spec.ts).
  await expect(row.getByTestId('run-status')).toHaveText('running');
  await stop.click();
  await waitIdle(page);
  const more = Number(await page.getByTestId('generation').textContent());
  expect(more).toBeGreaterThan(done);
  await expect(row.getByTestId('run-status')).toHaveText('stopped');
  await expect(row.getByTestId('run-generations')).toHaveText(String(more));
  expect(await page.evaluate(() => window.__ragdoll!.run!.generations.length)).toBe(more);
  expect(errors).toEqual([]);
});
