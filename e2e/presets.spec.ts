// Choosing a task preset fills the form with what `npm run headless -- --task <preset>` runs
// (resolveRunConfig, the CLI's own resolution), and "Reset to preset" puts it back after an edit.
import { expect, test } from '@playwright/test';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { PRESET_NAMES } from '../src/core/task.ts';

test('every task preset sets the task and GA fields to its headless run; Reset to preset restores them', async ({ page }) => {
  await page.goto('./');
  const field = (label: string) => page.getByLabel(label, { exact: true });
  for (const preset of PRESET_NAMES) {
    const c = resolveRunConfig({ task: { preset } });
    await field('Task').selectOption(preset);
    await expect(field('Population'), preset).toHaveValue(String(c.ga.population));
    await expect(field('Generations'), preset).toHaveValue(String(c.ga.generations));
    await expect(field('Episode (s)'), preset).toHaveValue(String(c.task.episodeSeconds));
    await expect(field('Strategy'), preset).toHaveValue(c.ga.strategy);
    if (c.ga.strategy === 'ga') await expect(field('Elitism'), preset).toHaveValue(String(c.ga.elitism));
  }
  const last = PRESET_NAMES[PRESET_NAMES.length - 1];
  const c = resolveRunConfig({ task: { preset: last } });
  await field('Population').fill('7');
  await field('Population').blur();
  await page.getByRole('button', { name: 'Reset to preset' }).click();
  await expect(field('Population')).toHaveValue(String(c.ga.population));
});
