// Shared steps of the e2e specs: the repository root, temporary folders, watching the console,
// settings, starting a run, waiting on the stable hooks (the Evolve button,
// data-testid="generation" / "best-fitness") and the window.__ragdoll hook. The runs specs' own
// steps (CLI, import, replay) are in runs-helpers.ts.
import { mkdirSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { expect, type Page } from '@playwright/test';

export const ROOT = resolve(import.meta.dirname, '..');
export const ARTIFACTS = resolve(ROOT, 'e2e/artifacts');

/** A fresh temporary folder for one test's files. */
export function tempDir(prefix: string): string {
  return mkdtempSync(join(tmpdir(), `ragdoll-${prefix}-`));
}

/** Collects console errors and uncaught exceptions of the page (a test asserts it stays empty). */
export function watchConsole(page: Page): string[] {
  const errors: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(e.message));
  return errors;
}

/** Types into a settings field by its label, as a person would (then leaves the field). */
export async function setField(page: Page, label: string, value: string): Promise<void> {
  const f = page.getByLabel(label, { exact: true });
  await f.fill(value);
  await f.blur();
}

export interface SmallRun {
  task?: string;
  strategy?: 'ga' | 'cma-es';
  population?: number;
  elitism?: number;
  generations?: number;
  episodeSeconds?: number;
  seed?: number;
  workers?: number;
  speed?: '1x' | '2x' | '4x' | '8x' | 'Max';
}

/** Sets a small run up and presses Evolve. */
export async function startRun(page: Page, r: SmallRun): Promise<void> {
  if (r.task !== undefined) await page.getByLabel('Task', { exact: true }).selectOption(r.task);
  if (r.population !== undefined) await setField(page, 'Population', String(r.population));
  // Before the strategy: elitism is a GA field, hidden (and ignored) with CMA-ES.
  if (r.elitism !== undefined && r.strategy !== 'cma-es') await setField(page, 'Elitism', String(r.elitism));
  if (r.strategy !== undefined) await page.getByLabel('Strategy', { exact: true }).selectOption(r.strategy);
  if (r.generations !== undefined) await setField(page, 'Generations', String(r.generations));
  if (r.episodeSeconds !== undefined) await setField(page, 'Episode (s)', String(r.episodeSeconds));
  if (r.seed !== undefined) await setField(page, 'Seed', String(r.seed));
  if (r.workers !== undefined) await setField(page, 'Workers', String(r.workers));
  if (r.speed) await page.getByLabel(r.speed, { exact: true }).check();
  const evolve = page.getByRole('button', { name: 'Evolve', exact: true });
  await expect(evolve).toBeEnabled();
  await evolve.click();
}

/** Completed generations as the page shows them. */
export async function completedGenerations(page: Page): Promise<number> {
  return Number(await page.getByTestId('generation').textContent());
}

export async function waitForGenerations(page: Page, n: number, timeout = 120_000): Promise<void> {
  await expect
    .poll(() => completedGenerations(page), { timeout, message: `waiting for ${n} completed generations` })
    .toBeGreaterThanOrEqual(n);
}

/** Waits until no run is in progress. */
export async function waitIdle(page: Page, timeout = 120_000): Promise<void> {
  await expect.poll(() => page.evaluate(() => window.__ragdoll?.state), { timeout }).toBe('idle');
}

/**
 * Pauses the run once the counter shows `after` completed generations and waits until the
 * generation under way then has completed: from then on the search stands still until Resume,
 * however fast or slow the machine. Returns the completed generations. The click and the reads
 * that tell whether a generation is under way happen in one task of the page, so no generation
 * can complete between them: the run holds a generation being saved before the counter counts
 * it (then that one is the last), otherwise the one under way is (Pause gates the next one).
 * At Max as at paced speeds; the run must not end first (give it generations to spare).
 */
export async function pauseSettled(page: Page, after = 1, timeout = 120_000): Promise<number> {
  await page.waitForFunction(
    (n) => Number(document.querySelector('[data-testid="generation"]')?.textContent) >= n,
    after,
    { timeout, polling: 20 },
  );
  const last = await page.evaluate(() => {
    const hook = window.__ragdoll!;
    if (hook.state !== 'running') throw new Error(`pauseSettled: the run is ${hook.state}, not running`);
    document.querySelector<HTMLButtonElement>('#pause')!.click();
    const held = hook.records.length;
    const counted = Number(document.querySelector('[data-testid="generation"]')!.textContent);
    return held > counted ? held : held + 1;
  });
  await expect.poll(() => page.evaluate(() => window.__ragdoll?.state)).toBe('paused');
  await waitForGenerations(page, last, timeout);
  expect(await completedGenerations(page), 'no generation started while paused').toBe(last);
  return last;
}

/** The page's completed generation records (fitness per candidate etc.), exactly as computed there. */
export function pageRecords(
  page: Page,
): Promise<Array<{ index: number; fitness: number[]; stateHash: string[]; genomeHash: string }>> {
  return page.evaluate(() =>
    (window.__ragdoll?.records ?? []).map((r) => ({
      index: r.index,
      fitness: r.fitness,
      stateHash: r.stateHash,
      genomeHash: r.genomeHash,
    })),
  );
}

export function artifactPath(name: string): string {
  mkdirSync(ARTIFACTS, { recursive: true });
  return resolve(ARTIFACTS, name);
}

/** The controls whose text a person reads (contrasts' default): buttons, menus, links, labels, summaries and text inputs. */
export const READABLE_CONTROLS =
  'button, select, a[href], label, summary, input:not([type=range]):not([type=checkbox]):not([type=radio]):not([type=file])';

/**
 * WCAG contrast of the text of every visible, enabled control matching `controls` inside `scope`
 * (a selector), against the first opaque background behind it (the page's own colour when none
 * is). A control counts when it shows text or is an input (its value). Ratios are not rounded.
 */
export function contrasts(
  page: Page,
  scope = 'body',
  controls = READABLE_CONTROLS,
): Promise<Array<{ text: string; ratio: number }>> {
  return page.evaluate(
    ([sel, ctl]) => {
      const rgb = (c: string) => (c.match(/[\d.]+/g) ?? []).map(Number);
      const lum = ([r, g, b]: number[]) => {
        const f = (v: number) => {
          const s = v / 255;
          return s <= 0.03928 ? s / 12.92 : ((s + 0.055) / 1.055) ** 2.4;
        };
        return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b);
      };
      const background = (el: Element | null): number[] => {
        for (let e = el; e; e = e.parentElement) {
          const c = rgb(getComputedStyle(e).backgroundColor);
          if (c.length >= 3 && (c.length < 4 || c[3] > 0.9)) return c;
        }
        return [15, 19, 26];
      };
      const root = document.querySelector(sel);
      if (!root) throw new Error(`contrasts: nothing on the page matches ${sel}`);
      return Array.from(root.querySelectorAll<HTMLElement>(ctl))
        .filter(
          (b) =>
            b.offsetParent !== null &&
            !(b as HTMLButtonElement).disabled &&
            (b.textContent!.trim() !== '' || b instanceof HTMLInputElement),
        )
        .map((b) => {
          const a = lum(rgb(getComputedStyle(b).color)),
            c = lum(background(b));
          return {
            text: `${b.tagName.toLowerCase()} "${(b.textContent || (b as HTMLInputElement).value || '').trim().slice(0, 30)}"`,
            ratio: (Math.max(a, c) + 0.05) / (Math.min(a, c) + 0.05),
          };
        });
    },
    [scope, controls] as const,
  );
}

/**
 * Pairs of the given elements whose boxes overlap by more than a pixel, each named by its
 * selector and the start of its text. Only what can cover something counts: elements laid out
 * (offsetParent), not visibility:hidden, with a non-empty box.
 */
export function overlaps(page: Page, selectors: readonly string[]): Promise<string[]> {
  return page.evaluate(
    (sels) => {
      const boxes = sels
        .flatMap((s) =>
          Array.from(document.querySelectorAll<HTMLElement>(s))
            .filter(
              (e) =>
                e.offsetParent !== null && e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden',
            )
            .map((e) => ({
              s: `${s}${e.textContent ? ` "${e.textContent.trim().slice(0, 20)}"` : ''}`,
              r: e.getBoundingClientRect(),
            })),
        )
        .filter((b) => b.r.width > 0 && b.r.height > 0);
      const out: string[] = [];
      for (let i = 0; i < boxes.length; i++)
        for (let j = i + 1; j < boxes.length; j++) {
          const a = boxes[i].r,
            b = boxes[j].r;
          if (a.left < b.right - 1 && b.left < a.right - 1 && a.top < b.bottom - 1 && b.top < a.bottom - 1)
            out.push(`${boxes[i].s} / ${boxes[j].s}`);
        }
      return out;
    },
    [...selectors],
  );
}
