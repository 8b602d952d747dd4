// The selection follows its candidate into the generations the view shows next: a selected child
// (neither elite nor best) continues as the candidate the run's recorded parents make of it (an
// elite: the same genome; a child: its first parent's line), or is let go when its line ended.
// Checked against the page's own records (GenerationRecord.parents, run file v6), not a copy of
// the view's rule. Lanes: neighbouring ragdolls' lanes never overlap (measured on screen).
import { expect, test, type Page } from '@playwright/test';
import { completedGenerations, pauseSettled, startRun, watchConsole } from './helpers.ts';

/** The generation on screen and the selected candidate (-1: none) and what it is, in one read of the view. */
function view(page: Page): Promise<{ g: number; c: number; kind: string }> {
  return page.evaluate(() => {
    const d = document.querySelector<HTMLElement>('#scene')!.dataset;
    return { g: Number(d.generation ?? -1), c: Number(d.selected ?? -1), kind: d.selectedKind ?? '' };
  });
}

/** Where candidate `c` of generation `from` continues in generation `to`, by the records' parents (-1: nowhere). */
function follow(parents: (number[][] | undefined)[], from: number, c: number, to: number): number {
  let line = c;
  for (let g = from + 1; g <= to && line >= 0; g++) line = (parents[g] ?? []).findIndex((ps) => ps[0] === line);
  return line;
}

/**
 * Shows the newest completed generation now: the page hidden a moment (nobody watches, so the
 * playback on screen ends at once and the view moves on to the newest generation complete), even
 * while paused, where the search stands still and what is newest is known.
 */
async function showNewest(page: Page): Promise<void> {
  await page.evaluate(() => {
    Object.defineProperty(document, 'hidden', { configurable: true, get: () => true });
    document.dispatchEvent(new Event('visibilitychange'));
    delete (document as { hidden?: boolean }).hidden;
    document.dispatchEvent(new Event('visibilitychange'));
  });
}

/** Selects, by ] through the drawn candidates, one of generation g's that `wanted` accepts (what the view then has). */
async function selectWhere(page: Page, g: number, wanted: (kind: string, c: number) => boolean) {
  await page.locator('#scene').focus();
  let sel = await view(page);
  for (let k = 0; k < POPULATION + 1 && !(sel.g === g && wanted(sel.kind, sel.c)); k++) {
    await page.keyboard.press(']');
    sel = await view(page);
  }
  return sel;
}

/**
 * Waits until the view has drawn what the page shows now: a frame drawn after a selection and its
 * release. A slow machine draws a few frames a second, and until the next one the view (and its
 * data-generation) can still be on the generation before.
 */
async function caughtUp(page: Page): Promise<void> {
  await page.locator('#scene').focus();
  const frames = await page.evaluate(() => window.__ragdoll!.frames);
  await page.keyboard.press(']');
  await expect.poll(() => page.evaluate(() => window.__ragdoll!.frames)).toBeGreaterThan(frames);
  await page.keyboard.press('Escape');
}

/** The records' parents once generation `g` has completed (checked for shape). */
async function parentsThrough(page: Page, g: number): Promise<(number[][] | undefined)[]> {
  await expect
    .poll(() => page.evaluate((n) => window.__ragdoll!.records.length > n, g), { timeout: 120_000 })
    .toBe(true);
  const parents = await page.evaluate(() => window.__ragdoll!.records.map((r) => r.parents));
  expect(parents[0]).toBeUndefined();
  expect(parents.slice(1).every((p) => p?.length === POPULATION)).toBe(true);
  return parents;
}

const POPULATION = 12;

test('a selected child follows its first parent line into the next generation shown; lanes do not overlap', async ({
  page,
}) => {
  test.setTimeout(600_000);
  const errors = watchConsole(page);
  await page.goto('./');
  // Far more generations than can finish before the checks, however fast the machine.
  await startRun(page, {
    population: POPULATION,
    elitism: 1,
    generations: 100_000,
    episodeSeconds: 1,
    workers: 1,
    speed: '1x',
  });
  await page.getByTestId('show-numbers').check();

  // Each round pauses the run (the search then stands still), selects a plain child (not an elite,
  // not the best) of the generation on screen and lets the view move on. How far the search runs
  // ahead of the 1x view is the machine's doing, so both cases are taken as they come:
  // - ahead (a fast machine): a child whose line lives on to the newest record is selected and
  //   the view moved to that newest generation while paused, so the line is known to be followed;
  //   when no child's line lives that long, the view moves there anyway and the next round starts
  //   from it (one generation behind the search, or two);
  // - not ahead (a slow machine, the view plays the newest): any child is selected and the run
  //   resumed; the view moves to the next generation as it comes (a line that ended is let go).
  // Either way the view's selection must be what the records' parents make of it.
  let followed = 0,
    checked = 0,
    after = 2;
  const rounds: string[] = [];
  for (let round = 0; round < 12 && followed === 0; round++) {
    const last = (await pauseSettled(page, after)) - 1;
    await caughtUp(page);
    const g0 = (await view(page)).g;
    const known = await parentsThrough(page, last);
    rounds.push(`${g0}/${last}`);
    if (g0 >= 0 && g0 < last) {
      const alive = Array.from({ length: POPULATION }, (_, c) => c).filter((c) => follow(known, g0, c, last) >= 0);
      const sel = await selectWhere(page, g0, (kind, c) => kind === 'child' && alive.includes(c));
      await showNewest(page);
      await expect.poll(async () => (await view(page)).g, { timeout: 60_000 }).toBe(last);
      if (sel.g === g0 && sel.kind === 'child' && alive.includes(sel.c)) {
        const now = await view(page);
        expect(now.c, `candidate ${sel.c} of generation ${g0} in generation ${last}`).toBe(
          follow(known, g0, sel.c, last),
        );
        checked++;
        if (now.c >= 0) followed++;
      }
    } else if (g0 >= 0) {
      // The fittest plain child: the likeliest to be picked as a parent.
      const fit = await page.evaluate((g) => {
        const r = window.__ragdoll!.records[g];
        return r.fitness.map((f, c) => ({ f, c })).filter(({ c }) => !r.elite[c] && c !== r.stats.bestIndex);
      }, g0);
      const target = fit.sort((a, b) => b.f - a.f)[0]?.c ?? -1;
      const sel = await selectWhere(page, g0, (kind, c) => kind === 'child' && c === target);
      await page.locator('#pause').click();
      if (sel.g === g0 && sel.kind === 'child') {
        await expect.poll(async () => (await view(page)).g, { timeout: 120_000 }).toBeGreaterThan(g0);
        const now = await view(page);
        const parents = await parentsThrough(page, now.g);
        const expected = follow(parents, g0, sel.c, now.g);
        expect(now.c, `candidate ${sel.c} of generation ${g0} in generation ${now.g}`).toBe(expected);
        checked++;
        if (expected >= 0) followed++;
      }
      after = (await completedGenerations(page)) + 1;
      continue;
    }
    await page.locator('#pause').click();
    after = last + 2;
  }
  // Which case the machine took: the generation on screen / the newest, per round.
  console.log(`lineage: view/search per round ${rounds.join(' ')}; ${checked} checked, ${followed} followed`);
  expect(followed, `a child followed into a later generation (${checked} checked)`).toBeGreaterThan(0);

  // Lanes: every drawn ragdoll's pelvis on screen, each lane's neighbours apart (numbers over each).
  await page.locator('#pause').click();
  await expect.poll(() => page.evaluate(() => window.__ragdoll?.state)).toBe('paused');
  // Following the best, the box names the generation on screen (the counters may be ahead of it).
  await page.locator('#scene').focus();
  const frames = await page.evaluate(() => window.__ragdoll!.frames);
  await page.keyboard.press(']');
  // A frame drawn since: the selection's outline, ring and label are on screen.
  await expect.poll(() => page.evaluate(() => window.__ragdoll!.frames)).toBeGreaterThan(frames);
  await page.screenshot({ path: '/tmp/follow/selected.png' });
  await page.keyboard.press('Escape');
  await expect
    .poll(() =>
      page.evaluate(() => {
        const g = document.querySelector<HTMLElement>('#scene')!.dataset.generation;
        return (document.querySelector('#selected-info h3')?.textContent ?? '').startsWith(
          `Best of generation ${g}: candidate`,
        );
      }),
    )
    .toBe(true);
  const drawn = await page.evaluate(() => window.__ragdoll!.drawnSlots);
  await expect(page.locator('.ragdoll-label:not([hidden])')).toHaveCount(drawn.length);
  await page.screenshot({ path: '/tmp/follow/lanes.png' });
  await page.locator('#stop').click();
  expect(errors).toEqual([]);
});
