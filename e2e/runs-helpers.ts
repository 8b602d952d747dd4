// Shared steps of the runs e2e specs: the headless CLI (run and replay), importing a file in
// the page, opening the replay of a stored run. (Root, temp folders, console: helpers.ts.)
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, type Page } from '@playwright/test';
import { ROOT } from './helpers.ts';

const CLI = ['--import', 'tsx', 'src/cli/headless.ts'];

export interface CliResult {
  code: number | null;
  stdout: string;
  stderr: string;
}

export function cli(args: string[]): CliResult {
  const r = spawnSync(process.execPath, [...CLI, ...args], { cwd: ROOT, encoding: 'utf8', timeout: 300_000 });
  if (r.error) throw r.error;
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

/** `npm run headless` with a tiny run; returns the file and its parsed content. */
export function headlessRun(dir: string, name: string, args: string[] = []): { file: string; text: string; run: any } {
  const file = join(dir, `${name}.json`);
  const r = cli([
    '--population',
    '4',
    '--generations',
    '3',
    '--episode-seconds',
    '1',
    '--seed',
    '11',
    '--out',
    file,
    '--quiet',
    ...args,
  ]);
  if (r.code !== 0) throw new Error(`headless run failed (${r.code}):\n${r.stdout}\n${r.stderr}`);
  const text = readFileSync(file, 'utf8');
  return { file, text, run: JSON.parse(text) };
}

export async function importFile(page: Page, file: string): Promise<void> {
  await page.getByTestId('import-run').setInputFiles(file);
  await expect(page.getByTestId('runs-message')).toContainText('Imported');
}

export function runRows(page: Page) {
  return page.getByTestId('run-row');
}

/** Opens the replay of the (first) stored run and shows candidate c of generation g. */
export async function replayCandidate(
  page: Page,
  g: number,
  c: number,
  rowIndex = 0,
): Promise<{ recorded: string; replayed: string; badge: string }> {
  await runRows(page).nth(rowIndex).getByRole('button', { name: 'Replay' }).click();
  await expect(page.getByTestId('replay-view')).toBeVisible();
  await page.getByTestId('replay-generation').selectOption(String(g));
  await page.getByTestId('replay-candidate').selectOption(String(c));
  return readVerdict(page);
}

/** Waits for the re-simulation of the candidate on screen and reads the verdict. */
export async function readVerdict(page: Page): Promise<{ recorded: string; replayed: string; badge: string }> {
  const badge = page.getByTestId('replay-badge');
  await expect(badge).toHaveAttribute('data-state', /reproduced|diverged|error/, { timeout: 120_000 });
  return {
    badge: (await badge.textContent()) ?? '',
    recorded: (await page.getByTestId('recorded-fitness').textContent()) ?? '',
    replayed: (await page.getByTestId('replayed-fitness').textContent()) ?? '',
  };
}
