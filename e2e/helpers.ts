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
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  return errors;
}

/** Types into a settings field by its label, as a person would (then leaves the field). */
export async function setField(page: Page, label: string, value: string): Promise<void> {
  const f = page.getByLabel(label, { exact: true });
  await f.fill(value);
  await f.blur();
}

export interface SmallRun { task?: string; strategy?: 'ga' | 'cma-es'; population?: number; elitism?: number; generations?: number; episodeSeconds?: number; seed?: number; workers?: number; speed?: '1x' | '2x' | '4x' | '8x' | 'Max' }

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
  await expect.poll(() => completedGenerations(page), { timeout, message: `waiting for ${n} completed generations` }).toBeGreaterThanOrEqual(n);
}

/** Waits until no run is in progress. */
export async function waitIdle(page: Page, timeout = 120_000): Promise<void> {
  await expect.poll(() => page.evaluate(() => window.__ragdoll?.state), { timeout }).toBe('idle');
}

/** The page's completed generation records (fitness per candidate etc.), exactly as computed there. */
export function pageRecords(page: Page): Promise<Array<{ index: number; fitness: number[]; stateHash: string[]; genomeHash: string }>> {
  return page.evaluate(() => (window.__ragdoll?.records ?? []).map((r) => ({ index: r.index, fitness: r.fitness, stateHash: r.stateHash, genomeHash: r.genomeHash })));
}

export function artifactPath(name: string): string {
  mkdirSync(ARTIFACTS, { recursive: true });
  return resolve(ARTIFACTS, name);
}
