// A run started in the page survives a reload mid-run, resumes from the library, completes,
// exports, and the exported file replays bit-for-bit in `npm run headless -- --replay`. The
// resumed run also equals an uninterrupted headless run of the same config and seed.
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test } from '@playwright/test';
import { pauseSettled, tempDir, watchConsole } from './helpers.ts';
import { cli, runRows } from './runs-helpers.ts';

const GENERATIONS = 5;

test('reload mid-run, resume, export, replay in the CLI', async ({ page }, info) => {
  test.setTimeout(300_000);
  const dir = tempDir('resume');
  const errors = watchConsole(page);
  await page.goto('./');
  const fill = async (label: string, value: string) => {
    const f = page.getByLabel(label, { exact: true });
    await f.fill(value);
    await f.blur();
  };
  await fill('Population', '4');
  await fill('Elitism', '1');
  await fill('Generations', String(GENERATIONS));
  await fill('Episode (s)', '1');
  await fill('Seed', '5');
  await fill('Workers', '1');
  await page.getByLabel('1x', { exact: true }).check();
  await page.getByRole('button', { name: 'Evolve', exact: true }).click();

  // The search is not paced by the 1x view: the run is paused once a generation is counted, so
  // the reload lands mid-run however fast the machine.
  const paused = await pauseSettled(page, 1);
  expect(paused).toBeLessThan(GENERATIONS);
  await page.reload();

  // The interrupted run is in the library with what was completed.
  const row = runRows(page).first();
  await expect(runRows(page)).toHaveCount(1);
  await expect(row.getByTestId('run-status')).toHaveText('incomplete');
  const stored = Number(await row.getByTestId('run-generations').textContent());
  expect(stored).toBe(paused);
  await page.locator('.runs-panel').screenshot({ path: info.outputPath('after-reload.png') });

  await row.getByRole('button', { name: 'Resume' }).click();
  await expect(row.getByTestId('run-generations')).toHaveText(String(GENERATIONS), { timeout: 180_000 });
  await expect(runRows(page).first().getByTestId('run-status')).toHaveText('complete');

  const download = page.waitForEvent('download');
  await runRows(page).first().getByRole('button', { name: 'Export' }).click();
  const file = join(dir, 'exported.json');
  await (await download).saveAs(file);
  const exported = JSON.parse(readFileSync(file, 'utf8'));
  expect(exported.generations).toHaveLength(GENERATIONS);
  expect(exported.status).toBe('complete');

  const r = cli(['--replay', file, '--generation', '1', '--candidate', '0']);
  expect(r.stdout + r.stderr).toContain('match: bit-for-bit');
  expect(r.code).toBe(0);

  // Same config and seed, uninterrupted, headless: the same generations.
  const cfg = join(dir, 'config.json');
  writeFileSync(cfg, JSON.stringify({ task: exported.config.task, ga: exported.config.ga, seed: exported.seed }));
  const ref = join(dir, 'reference.json');
  const h = cli(['--config', cfg, '--out', ref, '--quiet']);
  expect(h.code, h.stderr).toBe(0);
  const reference = JSON.parse(readFileSync(ref, 'utf8'));
  expect(exported.generations).toEqual(reference.generations);
  expect(exported.best).toEqual(reference.best);
  expect(errors).toEqual([]);
});
