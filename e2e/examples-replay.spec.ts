// The shipped walkers beyond examples/walker.json (a robust walker, made by
// `npm run headless -- --task robust-walk`, whose fitness spans three scenarios; a reach walker
// that stands at its flag): the best candidate of each, re-simulated in Node (the CLI), in
// Chromium and in Firefox ESR, must give the recorded fitness and one trajectory hash, bit for bit.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test } from '@playwright/test';
import { ROOT } from './helpers.ts';
import { cli, importFile, replayCandidate } from './runs-helpers.ts';
import { FIREFOX, firefoxReplay } from './firefox-helpers.ts';

const EXAMPLES = ['robust-walker.json', 'reach-walker.json'].filter((f) => existsSync(join(ROOT, 'examples', f)));

for (const name of EXAMPLES)
  test(`examples/${name}: its best replays to the same bits in Node, Chromium and Firefox`, async ({
    page,
    baseURL,
  }) => {
    test.setTimeout(600_000);
    const file = join(ROOT, 'examples', name);
    const text = readFileSync(file, 'utf8');
    const run = JSON.parse(text) as {
      best: Array<{ generation: number; candidate: number }>;
      generations: Array<{ fitness: number[] }>;
    };
    const { generation: g, candidate: c } = run.best[0];
    const recorded = run.generations[g].fitness[c].toPrecision(17);

    const r = cli(['--replay', file, '--generation', String(g), '--candidate', String(c)]);
    expect(r.code, r.stdout + r.stderr).toBe(0);
    const m = /recomputed: fitness (\S+) stateHash (\S+)/.exec(r.stdout);
    expect(m).not.toBeNull();
    expect(Number(m![1]).toPrecision(17)).toBe(recorded);

    await page.goto('./');
    await importFile(page, file);
    const chromium = await replayCandidate(page, g, c);
    expect(chromium.badge).toContain('reproduced bit-for-bit');
    expect(chromium.replayed).toBe(recorded);
    expect((await page.getByTestId('replayed-hash').textContent()) ?? '').toBe(m![2]);

    if (!existsSync(FIREFOX)) {
      test.info().annotations.push({ type: 'skipped', description: `Firefox not found at ${FIREFOX}` });
      return;
    }
    const firefox = await firefoxReplay(baseURL!, name, text, g, c);
    expect(firefox.state).toBe('reproduced');
    expect(firefox.replayed).toBe(recorded);
    expect(firefox.hash).toBe(m![2]);
  });
