// The fitness chart (src/app/chart.ts, uPlot) as a person uses it after a small run: hovering a
// generation shows its best, mean and min; dragging zooms in and a double-click shows the whole
// run again; clicking a generation opens the replay of its best candidate, re-simulated to the
// recorded bits; the keyboard does the same (arrows, Enter).
import { expect, test, type Locator, type Page } from '@playwright/test';
import { startRun, waitIdle, watchConsole } from './helpers.ts';
import { readVerdict } from './runs-helpers.ts';

const GENERATIONS = 3;

/** Page coordinates of generation g on the chart's plot area (x runs over generations 0..n-1 when not zoomed). */
async function pointOf(chart: Locator, g: number): Promise<{ x: number; y: number }> {
  const box = await chart.locator('.u-over').boundingBox();
  if (!box) throw new Error('the chart has no plot area on screen');
  const inset = 2; // the extreme generations sit on the plot's edges
  return { x: box.x + inset + (g / (GENERATIONS - 1)) * (box.width - 2 * inset), y: box.y + box.height / 2 };
}

const fmt = (x: number) => x.toFixed(4);

async function expectReplayOf(page: Page, g: number, best: { index: number; fitness: number }): Promise<void> {
  await expect(page.getByTestId('replay-view')).toBeVisible();
  await expect(page.getByTestId('replay-generation')).toHaveValue(String(g));
  await expect(page.getByTestId('replay-candidate')).toHaveValue(String(best.index));
  const v = await readVerdict(page);
  expect(v.badge).toContain('reproduced bit-for-bit');
  expect(v.recorded).toBe(best.fitness.toPrecision(17));
  expect(v.replayed).toBe(v.recorded);
}

test("hover shows a generation's values, drag zooms and double-click resets, a click opens that generation's best in the replay", async ({
  page,
}) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./');
  const chart = page.getByTestId('fitness-chart');
  const readout = page.getByTestId('chart-readout');
  await expect(readout).toContainText('once a generation completes');

  await startRun(page, {
    population: 4,
    elitism: 1,
    generations: GENERATIONS,
    episodeSeconds: 1,
    seed: 5,
    workers: 1,
    speed: 'Max',
  });
  await waitIdle(page);
  await expect(chart).toHaveAttribute('data-points', String(GENERATIONS));
  const stats = await page.evaluate(() => window.__ragdoll!.records.map((r) => ({ ...r.stats, fitness: r.fitness })));
  // The text alternative: the latest generation's figures, without hovering.
  const last = stats[GENERATIONS - 1];
  await expect(page.getByTestId('chart-summary')).toContainText(
    `Latest, generation ${GENERATIONS - 1}: best ${fmt(last.best)}, mean ${fmt(last.mean)}, min ${fmt(last.min)}`,
  );

  // Hover: each generation's own values.
  for (const g of [1, 0, 2]) {
    const p = await pointOf(chart, g);
    await page.mouse.move(p.x, p.y);
    await expect(chart, `hovering generation ${g}`).toHaveAttribute('data-hover', String(g));
    await expect(readout).toHaveText(
      `generation ${g} · best ${fmt(stats[g].best)} · mean ${fmt(stats[g].mean)} · min ${fmt(stats[g].min)}`,
    );
  }

  // Drag across generations 0-1: zoomed in; a double-click shows the whole run again.
  const a = await pointOf(chart, 0),
    b = await pointOf(chart, 1);
  await page.mouse.move(a.x + 4, a.y);
  await page.mouse.down();
  await page.mouse.move((a.x + b.x) / 2, a.y, { steps: 4 });
  await page.mouse.move(b.x + 6, a.y, { steps: 4 });
  await page.mouse.up();
  await expect(chart).toHaveAttribute('data-zoomed', 'true');
  await page.mouse.dblclick(a.x + 10, a.y);
  await expect(chart).toHaveAttribute('data-zoomed', 'false');
  await expect(chart).toHaveAttribute('data-points', String(GENERATIONS));

  // A click on generation 1 opens the replay of its best, re-simulated to the recorded bits.
  const p1 = await pointOf(chart, 1);
  await page.mouse.move(p1.x, p1.y);
  await expect(chart).toHaveAttribute('data-hover', '1');
  await page.mouse.click(p1.x, p1.y);
  await expectReplayOf(page, 1, { index: stats[1].bestIndex, fitness: stats[1].fitness[stats[1].bestIndex] });
  await page.getByRole('button', { name: 'Close replay' }).click();
  await expect(page.getByTestId('replay-view')).toBeHidden();

  // The keyboard: focus the chart, step to generation 1 from the latest, Enter opens it.
  await page.mouse.move(0, 0);
  await chart.focus();
  await page.keyboard.press('End');
  await expect(chart).toHaveAttribute('data-hover', String(GENERATIONS - 1));
  await page.keyboard.press('ArrowLeft');
  await expect(chart).toHaveAttribute('data-hover', String(GENERATIONS - 2));
  await expect(readout).toContainText(`generation ${GENERATIONS - 2} · best ${fmt(stats[GENERATIONS - 2].best)}`);
  await page.keyboard.press('Home');
  await expect(chart).toHaveAttribute('data-hover', '0');
  await page.keyboard.press('Enter');
  await expectReplayOf(page, 0, { index: stats[0].bestIndex, fitness: stats[0].fitness[stats[0].bestIndex] });
  expect(errors).toEqual([]);
});
