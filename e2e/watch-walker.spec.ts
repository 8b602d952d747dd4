// "Watch a walker": the run file that ships with the page is stored once and its best candidate
// re-simulated in the browser, bit for bit against the file's record; its shipped motion plays
// from the first moment, before that check has finished.
import { readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { watchConsole } from './helpers.ts';
import { readVerdict, runRows } from './runs-helpers.ts';

const walker = JSON.parse(readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8')) as {
  best: Array<{ generation: number; candidate: number }>;
  generations: Array<{ fitness: number[] }>;
};

test('the Watch a walker link replays the shipped walker at its best candidate, reproduced bit-for-bit', async ({
  page,
}) => {
  test.setTimeout(180_000);
  const errors = watchConsole(page);
  await page.goto('./');
  // The badge's state when the first walker frame is drawn: the shipped motion plays while the check runs.
  await page.evaluate(() => {
    new MutationObserver((_, obs) => {
      const canvas = document.querySelector<HTMLElement>('[data-testid="replay-view"] canvas[data-pose-frame-at]');
      if (!canvas) return;
      (window as unknown as { badgeAtFirstFrame: string }).badgeAtFirstFrame =
        document.querySelector<HTMLElement>('[data-testid="replay-badge"]')?.dataset.state ?? 'none';
      obs.disconnect();
    }).observe(document.body, { subtree: true, attributes: true, attributeFilter: ['data-pose-frame-at'] });
  });
  await page.getByTestId('watch-walker').click();
  await expect(page.getByTestId('replay-view')).toBeVisible();
  await expect
    .poll(() => page.evaluate(() => (window as unknown as { badgeAtFirstFrame?: string }).badgeAtFirstFrame))
    .toBe('pending');
  const { generation: g, candidate: c } = walker.best[0];
  await expect(page.getByTestId('replay-generation')).toHaveValue(String(g));
  await expect(page.getByTestId('replay-candidate')).toHaveValue(String(c));
  const v = await readVerdict(page);
  expect(v.badge).toContain('reproduced bit-for-bit');
  expect(v.recorded).toBe(walker.generations[g].fitness[c].toPrecision(17));
  await page.getByRole('button', { name: 'Close replay' }).click();
  await expect(runRows(page)).toHaveCount(1);
  await expect(runRows(page).first()).toContainText('Watch a walker');

  // As an address (shareable): stored once, not twice.
  await page.goto('./?watch=walker');
  await expect(page.getByTestId('replay-candidate')).toHaveValue(String(c));
  expect((await readVerdict(page)).badge).toContain('reproduced bit-for-bit');
  // The address says what is on screen (a link to copy), until the replay closes.
  await expect(page).toHaveURL(/\?watch=walker$/);
  await page.getByRole('button', { name: 'Close replay' }).click();
  await expect(page).not.toHaveURL(/watch=/);
  await expect(runRows(page)).toHaveCount(1);
  expect(errors).toEqual([]);
});

// The other shipped walkers: one "Watch" link each beside the walker's, and the same address
// form (?watch=<key>); each replays its file's best candidate, re-simulated here to the bits.
const SHIPPED = [
  { key: 'robust', file: 'robust-walker.json', link: 'Watch a robust walker' },
  { key: 'course', file: 'course-capture.json', link: 'Watch a course' },
  { key: 'reach', file: 'reach-walker.json', link: 'Watch a stop at the flag' },
] as const;

for (const { key, file, link } of SHIPPED)
  test(`the ${link} link replays examples/${file} at its best candidate, reproduced bit-for-bit; ?watch=${key} too`, async ({
    page,
  }) => {
    // The robust walker's best is re-simulated over its three scenarios (70 simulated seconds).
    test.setTimeout(600_000);
    const errors = watchConsole(page);
    const run = JSON.parse(readFileSync(new URL(`../examples/${file}`, import.meta.url), 'utf8')) as typeof walker;
    const { generation: g, candidate: c } = run.best[0];
    const recorded = run.generations[g].fitness[c].toPrecision(17);
    await page.goto('./');
    await expect(page.getByTestId(`watch-${key}`)).toHaveText(link);
    await page.getByTestId(`watch-${key}`).click();
    await expect(page.getByTestId('replay-view')).toBeVisible();
    await expect(page.getByTestId('replay-generation')).toHaveValue(String(g));
    await expect(page.getByTestId('replay-candidate')).toHaveValue(String(c));
    // The page's own verdict: the re-simulation finished (the cap is generous for a loaded machine).
    await expect(page.getByTestId('replay-badge')).toHaveAttribute('data-state', /reproduced|diverged|error/, {
      timeout: 480_000,
    });
    const v = await readVerdict(page);
    expect(v.badge).toContain('reproduced bit-for-bit');
    expect(v.recorded).toBe(recorded);
    expect(v.replayed).toBe(recorded);
    await page.getByRole('button', { name: 'Close replay' }).click();
    await expect(runRows(page)).toHaveCount(1);
    await expect(runRows(page).first()).toContainText(link);

    // As an address: the same candidate, stored once, not twice.
    await page.goto(`./?watch=${key}`);
    await expect(page.getByTestId('replay-candidate')).toHaveValue(String(c));
    await expect(page.getByTestId('replay-badge')).toHaveAttribute('data-state', /reproduced|diverged|error/, {
      timeout: 480_000,
    });
    expect((await readVerdict(page)).badge).toContain('reproduced bit-for-bit');
    await expect(page).toHaveURL(new RegExp(`\\?watch=${key}$`));
    await page.getByRole('button', { name: 'Close replay' }).click();
    await expect(page).not.toHaveURL(/watch=/);
    await expect(runRows(page)).toHaveCount(1);
    expect(errors).toEqual([]);
  });

// Ready before the click: while the page is idle it fetches the walker's files and starts its
// simulation workers (their engine initialised), so the click waits for neither; the replay
// borrows the 3D view's canvas without resizing its drawing buffer (on this software rasteriser a
// resize stalls the page for up to seconds), in both directions.
test('the page readies the walker while idle, and the replay borrows the 3D view without resizing its drawing buffer', async ({
  page,
}) => {
  test.setTimeout(180_000);
  const errors = watchConsole(page);
  await page.goto('./');
  const fetched = (part: string) =>
    page.evaluate((p) => performance.getEntriesByType('resource').filter((e) => e.name.includes(p)).length, part);
  await expect
    .poll(() => page.evaluate(() => performance.getEntriesByName('ragdoll:workers-ready').length), { timeout: 120_000 })
    .toBe(1);
  await expect.poll(() => fetched('walker-poses')).toBe(1);
  // The run file and the recorded motion, once each.
  await expect.poll(() => fetched('/walker-')).toBe(2);
  const filesBefore = await fetched('/walker-');
  await page.waitForFunction(() => (window.__ragdoll?.frames ?? 0) >= 1);
  const box = () =>
    page.evaluate(() => {
      const c = document.getElementById('scene') as HTMLCanvasElement;
      return {
        width: c.width,
        height: c.height,
        cssWidth: c.clientWidth,
        cssHeight: c.clientHeight,
        inReplay: c.closest('[data-testid="replay-view"]') !== null,
      };
    });
  const live = await box();
  expect(live.inReplay).toBe(false);

  await page.getByTestId('watch-walker').click();
  await page.waitForFunction(() =>
    document.querySelector<HTMLElement>('[data-testid="replay-view"] canvas[data-pose-frame-at]'),
  );
  const lent = await box();
  expect(lent.inReplay).toBe(true);
  // The replay's box is not the page's (a resize would have followed it, else this checks nothing) ...
  expect([lent.cssWidth, lent.cssHeight]).not.toEqual([live.cssWidth, live.cssHeight]);
  // ... and the buffer is the one the page drew into.
  expect([lent.width, lent.height]).toEqual([live.width, live.height]);
  expect((await readVerdict(page)).badge).toContain('reproduced bit-for-bit');
  // The click read the files fetched while idle: none was fetched again.
  expect(await fetched('/walker-')).toBe(filesBefore);

  await page.getByRole('button', { name: 'Close replay' }).click();
  const back = await box();
  expect(back.inReplay).toBe(false);
  expect([back.width, back.height]).toEqual([live.width, live.height]);
  expect(errors).toEqual([]);
});
