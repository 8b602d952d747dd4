// A task with scenarios in the replay (src/app/scenario): a tiny headless robust-walk run (three
// 2 s scenarios: a push, a slope, bumps), imported; the scenarios panel lists each one's ground,
// pushes and recorded fitness; picking one re-simulates that scenario alone and finds the fitness
// and trajectory hash of the candidate's own evaluation; Play then plays that scenario live.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test } from '@playwright/test';
import { tempDir, watchConsole } from './helpers.ts';
import { headlessRun, importFile, readVerdict, replayCandidate } from './runs-helpers.ts';

test('the replay shows a candidate scenario by scenario, re-simulates the one picked, and plays it live', async ({
  page,
}) => {
  test.setTimeout(300_000);
  const errors = watchConsole(page);
  const dir = tempDir('scenarios');
  const config = join(dir, 'config.json');
  writeFileSync(
    config,
    JSON.stringify({
      task: {
        preset: 'robust-walk',
        scenarios: [
          {
            name: 'pushed',
            episodeSeconds: 2,
            pushes: [{ at: 0.5, part: 'pelvis', force: { x: 0, y: 0, z: 250 }, seconds: 0.2 }],
          },
          { name: 'uphill', episodeSeconds: 2, ground: { kind: 'slope', degrees: 5 } },
          { name: 'bumps', episodeSeconds: 2, ground: { kind: 'bumps', amplitude: 0.03, wavelength: 0.8, seed: 1 } },
        ],
        scenarioGate: 0,
      },
    }),
  );
  const { file, run } = headlessRun(dir, 'robust', ['--config', config, '--generations', '1', '--elitism', '1']);
  const best = run.generations[0].stats.bestIndex as number;
  await page.goto('./');
  await importFile(page, file);
  const v = await replayCandidate(page, 0, best);
  expect(v.badge).toContain('reproduced bit-for-bit');

  const rows = page.getByTestId('replay-scenarios').locator('tbody tr');
  await expect(rows).toHaveCount(3);
  const fit = run.generations[0].scenarioFitness as Record<string, number[]>;
  await expect(rows.nth(0)).toContainText('pushed');
  await expect(rows.nth(1)).toContainText('slope 5° uphill');
  await expect(rows.nth(2)).toContainText('bumps 3.0 cm');
  await expect(rows.nth(2).locator('td').nth(3)).toHaveText(fit.bumps[best].toFixed(4));
  await expect(page.getByTestId('replay-pushes')).toContainText('0.50 s · pelvis · 250 N');

  await page.getByTestId('replay-scenario').selectOption('2');
  const note = page.getByTestId('replay-scenario-note');
  await expect(note).toContainText('Playing scenario "bumps"', { timeout: 120_000 });
  await expect(note).toContainText("the same fitness and trajectory hash as in the candidate's evaluation");
  await expect(note).toContainText(`recorded ${fit.bumps[best].toPrecision(17)}, equal`);
  await expect(page.getByTestId('replay-pushes')).toHaveText('none');
  await readVerdict(page);

  await page.getByTestId('play-toggle').click();
  await page.waitForFunction(() => window.__ragdollPlay?.open && window.__ragdollPlay.running, undefined, {
    timeout: 60_000,
  });
  await expect(page.getByTestId('play-scenario')).toHaveValue('2');
  await page.keyboard.press('Escape');
  await expect(page.getByTestId('play-view')).toBeHidden();
  await expect(page.getByTestId('replay-badge')).toContainText('reproduced bit-for-bit');
  expect(errors).toEqual([]);
});
