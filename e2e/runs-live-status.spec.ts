// The runs list tells the run this tab evolves from the others: its card says "running" from
// the moment it starts or is resumed (not "stopped" until its next generation is stored), and
// "stopped" again once stopped.
import { expect, test, type Page } from '@playwright/test';
import { startRun, waitForGenerations, waitIdle, watchConsole, completedGenerations } from './helpers.ts';
import { runRows } from './runs-helpers.ts';

/** Records every "status|generations" the first run card shows, in order (the list is re-rendered on each change). */
function recordCard(page: Page): Promise<void> {
  return page.evaluate(() => {
    const w = window as unknown as { cardSeen: string[] };
    w.cardSeen = [];
    const read = () => {
      const card = document.querySelector('[data-testid="run-row"]');
      if (!card) return;
      const s = `${card.querySelector('[data-testid="run-status"]')?.textContent}|${card.querySelector('[data-testid="run-generations"]')?.textContent}`;
      if (w.cardSeen[w.cardSeen.length - 1] !== s) w.cardSeen.push(s);
    };
    new MutationObserver(read).observe(document.querySelector('#runs-panel')!, {
      subtree: true,
      childList: true,
      characterData: true,
    });
    read();
  });
}
const seen = (page: Page) => page.evaluate(() => (window as unknown as { cardSeen: string[] }).cardSeen);

test('a run card says "running" while this tab evolves it, from the Resume on', async ({ page }) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./');
  await startRun(page, {
    population: 4,
    elitism: 1,
    generations: 100_000,
    episodeSeconds: 1,
    workers: 1,
    speed: 'Max',
  });
  await expect(runRows(page)).toHaveCount(1);
  const row = runRows(page).first();
  await expect(row.getByTestId('run-status')).toHaveText('running');
  await waitForGenerations(page, 1);
  const stop = page.getByRole('button', { name: 'Stop', exact: true });
  await stop.click();
  await waitIdle(page);
  const done = await completedGenerations(page);
  await expect(row.getByTestId('run-status')).toHaveText('stopped');
  await expect(row.getByTestId('run-generations')).toHaveText(String(done));

  await recordCard(page);
  await row.getByRole('button', { name: 'Resume' }).click();
  await waitForGenerations(page, done + 1);
  // At Max speed with 1 s episodes more generations may be stored before the card is read: the
  // card counts at least one more than at the stop.
  await expect.poll(async () => Number(await row.getByTestId('run-generations').textContent())).toBeGreaterThan(done);
  // "running" was on the card before the first generation after the Resume was stored.
  const shown = await seen(page);
  expect(shown[0]).toBe(`stopped|${done}`);
  expect(shown).toContain(`running|${done}`);
  const firstLater = shown.findIndex((s) => Number(s.split('|')[1]) > done);
  expect(firstLater, shown.join(' ')).toBeGreaterThan(-1);
  expect(shown.indexOf(`running|${done}`)).toBeLessThan(firstLater);
  await expect(row.getByTestId('run-status')).toHaveText('running');
  await stop.click();
  await waitIdle(page);
  await expect(row.getByTestId('run-status')).toHaveText('stopped');
  expect(errors).toEqual([]);
});
