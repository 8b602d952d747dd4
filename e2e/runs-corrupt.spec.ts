// Bad files are refused with a visible message naming the problem, and the stored runs stay
// exactly as they were (also after a reload).
import { writeFileSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test } from '@playwright/test';
import { tempDir } from './helpers.ts';
import { headlessRun, importFile, runRows } from './runs-helpers.ts';

test('a corrupt file is refused and the stored runs are intact', async ({ page }, info) => {
  test.setTimeout(180_000);
  const dir = tempDir('corrupt');
  const good = headlessRun(dir, 'good');
  const truncated = join(dir, 'truncated.json');
  writeFileSync(truncated, good.text.slice(0, Math.floor(good.text.length * 0.6)));
  const future = join(dir, 'future.json');
  const newer = JSON.parse(good.text).version + 1;
  writeFileSync(future, good.text.replace(`"version":${newer - 1}`, `"version":${newer}`));
  const lying = join(dir, 'lying.json');
  const bad = JSON.parse(good.text);
  bad.generations[2].fitness[0] = 'high';
  writeFileSync(lying, JSON.stringify(bad));

  await page.goto('./');
  await importFile(page, good.file);
  await expect(runRows(page)).toHaveCount(1);

  const message = page.getByTestId('runs-message');
  const input = page.getByTestId('import-run');
  await input.setInputFiles(truncated);
  await expect(message).toBeVisible();
  await expect(message).toContainText('Import refused');
  await expect(message).toContainText('truncated.json');
  await expect(message).toContainText('the file looks truncated');
  await page.locator('.runs-panel').screenshot({ path: info.outputPath('refused.png') });

  await input.setInputFiles(future);
  await expect(message).toContainText('future.json');
  await expect(message).toContainText(`version ${newer} is newer`);

  await input.setInputFiles(lying);
  await expect(message).toContainText('generations[2].fitness[0]');

  await expect(runRows(page)).toHaveCount(1);
  await page.reload();
  await expect(runRows(page)).toHaveCount(1);
  const row = runRows(page).first();
  await expect(row.getByTestId('run-generations')).toHaveText('3');

  // The stored run is byte for byte the file that was imported.
  const download = page.waitForEvent('download');
  await row.getByRole('button', { name: 'Export' }).click();
  const out = join(dir, 'exported.json');
  await (await download).saveAs(out);
  expect(readFileSync(out, 'utf8')).toBe(good.text);
});
