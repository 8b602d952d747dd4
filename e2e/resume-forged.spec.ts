// The page's resume trusts nothing a stored run says that can be recomputed: before it breeds
// from a run kept in IndexedDB it simulates again the elites and best genomes it would breed
// from, and refuses a run whose values were forged consistently (a fitness raised with its term,
// stats and best list recomputed by the project's own functions, so the import's consistency
// checks all pass). The refusal names the field; the stored run stays as it was. The same run
// unforged resumes and completes, equal to the headless run of its config and seed.
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test } from '@playwright/test';
import { mergeBest } from '../src/core/runfile/best.ts';
import { parseRunFile, rebuildGeneration, serializeRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { generationStats } from '../src/core/search/stats.ts';
import { tempDir, watchConsole } from './helpers.ts';
import { cli, importFile, runRows } from './runs-helpers.ts';

const GENERATIONS = 3;

test('resume re-simulates what it breeds from: a forged stored run is refused by name, the genuine one continues', async ({
  page,
}) => {
  test.setTimeout(300_000);
  const dir = tempDir('resume-forged');
  const made = join(dir, 'made.json');
  const r = cli([
    '--population',
    '4',
    '--generations',
    '1',
    '--episode-seconds',
    '1',
    '--seed',
    '11',
    '--out',
    made,
    '--quiet',
  ]);
  expect(r.code, r.stderr).toBe(0);
  // One generation of three, stopped: a run the page offers to resume.
  const genuine = parseRunFile(readFileSync(made, 'utf8'), made);
  genuine.config.ga.generations = GENERATIONS;
  genuine.status = 'stopped';
  genuine.stopReason = 'aborted';
  const genuineFile = join(dir, 'genuine.json');
  writeFileSync(genuineFile, serializeRunFile(genuine));

  // Candidate 0's fitness raised, with its term, the stats and the best list recomputed.
  const forged: RunFile = parseRunFile(readFileSync(genuineFile, 'utf8'), genuineFile);
  const g = forged.generations[0];
  const [term] = Object.keys(g.terms);
  const truth = g.fitness[0];
  g.fitness[0] = 0.97;
  g.terms[term][0] = 0.97;
  g.stats = generationStats(g.fitness, (i) => ({ [term]: g.terms[term][i] }) as never);
  forged.best = mergeBest(
    [],
    g,
    rebuildGeneration(forged, 0).map((c) => c.genome),
  );
  const forgedFile = join(dir, 'forged.json');
  const forgedText = serializeRunFile(forged);
  writeFileSync(forgedFile, forgedText);
  expect(truth).not.toBe(0.97);

  const errors = watchConsole(page);
  await page.goto('./');
  await importFile(page, forgedFile);
  await expect(runRows(page)).toHaveCount(1);
  // From IndexedDB, not from the page's memory of the import.
  await page.reload();
  const row = runRows(page).first();
  await expect(row.getByTestId('run-status')).toHaveText('stopped');
  await row.getByRole('button', { name: 'Resume' }).click();
  const refusal = page.locator('.message-error').filter({ hasText: 'does not reproduce' });
  await expect(refusal).toHaveCount(1, { timeout: 180_000 });
  await expect(refusal).toContainText(
    /The run failed: generations\[0\]\.fitness\[0\]: the run would breed from this result, and it does not reproduce \(fitness 0\.97 in the file, [0-9.e-]+ simulated/,
  );
  await expect.poll(() => page.evaluate(() => window.__ragdoll?.state), { timeout: 60_000 }).toBe('idle');
  // Nothing was bred from it: still one generation, still resumable, byte for byte the imported file.
  await expect(row.getByTestId('run-generations')).toHaveText('1');
  await expect(row.getByTestId('run-status')).toHaveText('stopped');
  const download = page.waitForEvent('download');
  await row.getByRole('button', { name: 'Export' }).click();
  const out = join(dir, 'exported.json');
  await (await download).saveAs(out);
  expect(readFileSync(out, 'utf8')).toBe(forgedText);
  await row.getByRole('button', { name: 'Delete' }).click();
  await row.getByRole('button', { name: 'Yes, delete' }).click();
  await expect(runRows(page)).toHaveCount(0);

  // The genuine run, stored and resumed the same way, continues to its end.
  await importFile(page, genuineFile);
  await page.reload();
  const row2 = runRows(page).first();
  await row2.getByRole('button', { name: 'Resume' }).click();
  await expect(row2.getByTestId('run-generations')).toHaveText(String(GENERATIONS), { timeout: 180_000 });
  await expect(row2.getByTestId('run-status')).toHaveText('complete');
  await expect(page.locator('.message-error')).toHaveCount(0);

  // Equal to the headless run of the same config and seed, uninterrupted.
  const done = page.waitForEvent('download');
  await row2.getByRole('button', { name: 'Export' }).click();
  const resumedFile = join(dir, 'resumed.json');
  await (await done).saveAs(resumedFile);
  const resumed = JSON.parse(readFileSync(resumedFile, 'utf8'));
  const cfg = join(dir, 'config.json');
  writeFileSync(cfg, JSON.stringify({ task: resumed.config.task, ga: resumed.config.ga, seed: resumed.seed }));
  const ref = join(dir, 'reference.json');
  const h = cli(['--config', cfg, '--out', ref, '--quiet']);
  expect(h.code, h.stderr).toBe(0);
  const reference = JSON.parse(readFileSync(ref, 'utf8'));
  expect(resumed.generations).toEqual(reference.generations);
  expect(resumed.best).toEqual(reference.best);
  expect(errors).toEqual([]);
});
