// Links that open what was on screen: the address follows the replay (a history entry each, Back
// undoes it), a run link opens its replay at the candidate it names with the import said at the
// top, a reload does not import it twice, a stored run's link opens it, an unknown ?watch= says
// so, and a walker link copied from the page replays in a fresh browser context from the link
// alone, "reproduced bit-for-bit". Screenshots of a shared link opened go to SHOTS_DIR.
import { mkdirSync, readFileSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { tempDir, watchConsole } from './helpers.ts';
import { headlessRun, readVerdict, runRows } from './runs-helpers.ts';

const SHOTS = process.env.SHOTS_DIR || 'e2e/artifacts';
const walker = JSON.parse(readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8'));
const search = (page: Page) => new URL(page.url()).search;

test('the address follows the replay, Back undoes each step, and an unknown ?watch= says so', async ({ page }) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./?watch=bogus');
  await expect(page.getByTestId('link-notice')).toContainText('?watch=bogus is not a run this page ships');
  await expect(page.getByTestId('link-notice')).toContainText('?watch=walker');
  expect(search(page)).toBe('');

  await page.getByTestId('watch-walker').click();
  await expect(page).toHaveURL(/\?watch=walker$/);
  const { generation: g, candidate: c } = walker.best[0];
  await expect(page.getByTestId('replay-candidate')).toHaveValue(String(c));
  expect((await readVerdict(page)).badge).toContain('reproduced bit-for-bit');

  // Another candidate: a new entry that names it; Back returns to the best.
  await page.getByTestId('replay-candidate').selectOption(String(c === 0 ? 1 : 0));
  const other = c === 0 ? 1 : 0;
  await expect(page).toHaveURL(new RegExp(`\\?watch=walker&g=${g}&c=${other}$`));
  await page.goBack();
  await expect(page).toHaveURL(/\?watch=walker$/);
  await expect(page.getByTestId('replay-candidate')).toHaveValue(String(c));
  await page.getByRole('button', { name: 'Close replay' }).click();
  await expect(page.getByTestId('replay-view')).toBeHidden();
  expect(search(page)).toBe('');
  // Back reopens the replay; Back again is the unknown link's page.
  await page.goBack();
  await expect(page.getByTestId('replay-view')).toBeVisible();
  await expect(page).toHaveURL(/\?watch=walker$/);
  expect(errors).toEqual([]);
});

test('a run link opens its replay at the candidate it names, the import said at the top; a reload does not import it twice; its stored copy has a link', async ({
  page,
}) => {
  test.setTimeout(240_000);
  mkdirSync(SHOTS, { recursive: true });
  const errors = watchConsole(page);
  const { text, run } = headlessRun(tempDir('link'), 'shared');
  await page.route('https://runs.example.org/**', (route) =>
    route.fulfill({
      status: 200,
      body: text,
      headers: { 'content-type': 'application/json', 'access-control-allow-origin': '*' },
    }),
  );
  const url = 'https://runs.example.org/shared.json';
  await page.goto(`./?run=${encodeURIComponent(url)}&g=1&c=2`);
  await expect(page.getByTestId('replay-view')).toBeVisible();
  await expect(page.getByTestId('replay-generation')).toHaveValue('1');
  await expect(page.getByTestId('replay-candidate')).toHaveValue('2');
  const v = await readVerdict(page);
  expect(v.badge).toContain('reproduced bit-for-bit');
  expect(v.recorded).toBe((run.generations[1].fitness[2] as number).toPrecision(17));
  // The link's own episode played as it ran, and its whole recording took over without a jump.
  await expect(page.getByTestId('replay-view').getByText('played frame by frame as it ran')).toBeVisible();
  const notice = page.getByTestId('link-notice');
  await expect(notice).toContainText('Imported "shared" (3 generations)');
  // At the top: right under the replay's title, inside the window.
  const box = (await notice.boundingBox())!;
  expect(box.y).toBeLessThan(120);
  await page.screenshot({ path: `${SHOTS}/link-run-opened.png` });
  expect(search(page)).toBe(`?run=${encodeURIComponent(url)}&g=1&c=2`);

  await page.reload();
  await expect(page.getByTestId('replay-candidate')).toHaveValue('2');
  await expect(notice).toContainText('already in this browser');
  expect((await readVerdict(page)).badge).toContain('reproduced bit-for-bit');
  await page.getByRole('button', { name: 'Close replay' }).click();
  await expect(runRows(page)).toHaveCount(1);

  // The stored copy's own link (this browser only), and what it opens.
  await runRows(page).first().getByRole('button', { name: 'Link' }).click();
  const msg = page.getByTestId('runs-message');
  await expect(msg).toContainText('?stored=');
  const stored = /(http\S+\?stored=\S+)/.exec((await msg.locator('.runs-message-text').textContent()) ?? '')![1];
  await page.goto(`${stored}&g=2&c=0`);
  await expect(page.getByTestId('replay-generation')).toHaveValue('2');
  await expect(page.getByTestId('replay-candidate')).toHaveValue('0');
  expect((await readVerdict(page)).badge).toContain('reproduced bit-for-bit');
  expect(errors).toEqual([]);
});

test('a walker link copied from the replay opens in a fresh browser and replays from the link alone, reproduced bit-for-bit', async ({
  page,
  browser,
}) => {
  test.setTimeout(480_000);
  mkdirSync(SHOTS, { recursive: true });
  const errors = watchConsole(page);
  await page.goto('./?watch=walker');
  expect((await readVerdict(page)).badge).toContain('reproduced bit-for-bit');
  await page.getByTestId('copy-walker-link').click();
  const link = await page.getByTestId('share-link').inputValue();
  expect(link).toMatch(/\?walker=1\.[A-Za-z0-9_-]+$/);
  expect(link.length).toBeLessThan(8100);
  // "Copy link" gives the address of what is on screen.
  await page.getByTestId('copy-link').click();
  await expect(page.getByTestId('share-link')).toHaveValue(/\?watch=walker$/);

  const fresh = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  try {
    const p = await fresh.newPage();
    const freshErrors = watchConsole(p);
    const opened = Date.now();
    await p.goto(link);
    // The links are read once the runs library has opened (a fresh context's IndexedDB: slow under load).
    await expect(p.getByTestId('replay-view')).toBeVisible({ timeout: 90_000 });
    const badge = p.getByTestId('replay-badge');
    await expect(badge).toHaveAttribute('data-state', /reproduced|diverged|error/, { timeout: 300_000 });
    const v = await readVerdict(p);
    console.log(
      `walker link in a fresh context: verdict ${((Date.now() - opened) / 1000).toFixed(1)} s after the address was opened`,
    );
    const { generation: g, candidate: c } = walker.best[0];
    expect(v.badge).toContain('reproduced bit-for-bit');
    expect(v.recorded).toBe(walker.generations[g].fitness[c].toPrecision(17));
    await expect(p.getByTestId('replayed-hash')).toHaveText(walker.generations[g].stateHash[c]);
    await expect(p.getByTestId('replay-view').getByText('played frame by frame as it ran')).toBeVisible();
    await expect(p.getByTestId('link-notice')).toContainText('came in the link alone');
    // Drawn at the view's size, not the never-sized canvas's 300 x 150 (blocky, and its video that small).
    const buffer = await p
      .getByTestId('replay-view')
      .locator('canvas.replay-canvas')
      .first()
      .evaluate((c: HTMLCanvasElement) => ({
        width: c.width,
        box: c.clientWidth,
      }));
    expect(buffer.width * 2, JSON.stringify(buffer)).toBeGreaterThanOrEqual(buffer.box * 0.75);
    // The link stays in the address: opened again, it shows the same.
    expect(p.url()).toBe(link);
    // Nothing was imported: the link is the walker.
    await expect(p.getByTestId('run-row')).toHaveCount(0);
    await p.screenshot({ path: `${SHOTS}/link-walker-opened.png` });
    // A link cut short is refused with a reason, on the page.
    await p.goto(link.slice(0, link.length - 40));
    // Said once the page is built and its runs library open (as above: slow under load).
    await expect(p.getByTestId('link-notice')).toContainText('The walker link cannot be opened', { timeout: 90_000 });
    await expect(p.getByTestId('replay-view')).toBeHidden();
    expect(freshErrors).toEqual([]);
  } finally {
    await fresh.close();
  }
  expect(errors).toEqual([]);
});
