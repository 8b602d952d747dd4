// The read-outs agree from the first generation on: sampled ten times a second while a paced run
// starts (each sample read in one go, so it is one state of the page), the status line's
// "generation i/N" is the Generations counter, and the selected candidate's "final" fitness in the
// box over the view never exceeds the Best fitness counter (which shows a figure as soon as the box
// shows one).
import { expect, test } from '@playwright/test';
import { startRun, watchConsole } from './helpers.ts';

interface Sample {
  counter: string;
  best: string;
  line: string;
  final: string | null;
}

test('status line, counters and the candidate box agree from the first generation', async ({ page }) => {
  test.setTimeout(240_000);
  const errors = watchConsole(page);
  await page.goto('./');
  await page.evaluate(() => {
    const w = window as unknown as { samples: Sample[] };
    w.samples = [];
    const text = (sel: string) => document.querySelector(sel)?.textContent?.trim() ?? '';
    setInterval(() => {
      const box = document.getElementById('selected-info')!;
      const rows = box.hidden ? [] : Array.from(box.querySelectorAll('table:not(.gait) tr'));
      const last = rows[rows.length - 1];
      w.samples.push({
        counter: text('[data-testid="generation"]'),
        best: text('[data-testid="best-fitness"]'),
        line: text('#status-line'),
        final: last ? (last.lastElementChild?.textContent?.trim() ?? null) : null,
      });
    }, 100);
  });
  // A run that cannot end first, however fast the machine; sampled until three generations are
  // counted, more than ten samples taken and the box has shown a final (not a time or a count of
  // generations, which a fast machine passes before the rest).
  await startRun(page, { population: 6, elitism: 1, generations: 100_000, episodeSeconds: 1, workers: 1, speed: '4x' });
  await expect
    .poll(
      () =>
        page.evaluate(() => {
          const s = (window as unknown as { samples: Sample[] }).samples;
          return (
            s.length > 10 && Number(s[s.length - 1].counter) >= 3 && s.some((x) => x.final !== null && x.final !== '—')
          );
        }),
      { timeout: 120_000 },
    )
    .toBe(true);
  // Read before Stop: a stopped run's box and Best fitness are another story.
  const samples = await page.evaluate(() => (window as unknown as { samples: Sample[] }).samples);
  await page.getByRole('button', { name: 'Stop', exact: true }).click();
  expect(samples.length).toBeGreaterThan(10);
  const bad: string[] = [];
  let boxSeen = 0;
  for (const s of samples) {
    const m = /generation (\d+)\/(\d+)/.exec(s.line);
    if (m && m[1] !== s.counter) bad.push(`status "${s.line}" vs counter ${s.counter}`);
    if (s.final !== null && s.final !== '—') {
      boxSeen++;
      if (!Number.isFinite(Number(s.best)))
        bad.push(`box final ${s.final} while Best fitness is "${s.best}" (counter ${s.counter})`);
      else if (Number(s.final) > Number(s.best))
        bad.push(`box final ${s.final} > Best fitness ${s.best} (counter ${s.counter})`);
    }
  }
  expect(boxSeen).toBeGreaterThan(0);
  expect([...new Set(bad)]).toEqual([]);
  expect(errors).toEqual([]);
});
