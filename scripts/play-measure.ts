/**
 * Play mode, measured in the page (issue 18): a walker's run file is imported into the built
 * page in Chromium (software WebGL, as the e2e tests), its best candidate opened in the replay,
 * and play mode started on it. Then:
 *   - pushes at the page's default (the "From behind" / "From the left" / "From the right"
 *     buttons' force and duration on the pelvis), each try after a reset and at a different time
 *     (so at a different phase of the gait): upright 5 s after the push, or not;
 *   - a flag moved 90 degrees to its side, 3 m away: reached (pelvis inside its radius, upright)
 *     within 15 s of simulated time, or not;
 *   - the drawing rate and how much of real time the walker was simulated at.
 *
 *   npm run build && npx tsx scripts/play-measure.ts [run.json] [--tries 5] [--port 4199]
 *
 * Default run file: examples/walker.json. Needs dist/ (npm run build); serves it with vite preview.
 */
import { spawn } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { chromium, type Page } from '@playwright/test';

const ROOT = resolve(import.meta.dirname, '..');
const args = process.argv.slice(2);
const opt = (name: string, dflt: string) => { const i = args.indexOf(`--${name}`); return i >= 0 ? args[i + 1] : dflt; };
const file = resolve(args.find((a, i) => !a.startsWith('--') && !(i > 0 && args[i - 1].startsWith('--'))) ?? resolve(ROOT, 'examples/walker.json'));
const tries = Number(opt('tries', '5'));
const port = Number(opt('port', '4199'));
if (!existsSync(file)) { console.error(`play-measure: no run file at ${file}`); process.exit(2); }
if (!Number.isInteger(tries) || tries < 1 || tries > 50) { console.error(`play-measure: --tries must be a whole number in 1-50 (got ${opt('tries', '')})`); process.exit(2); }
if (!existsSync(resolve(ROOT, 'dist/index.html'))) { console.error('play-measure: dist/ is missing: run npm run build first'); process.exit(2); }
const text = readFileSync(file, 'utf8');
const run = JSON.parse(text) as { best: Array<{ generation: number; candidate: number }> };
const best = run.best[0];

const P = 'window.__ragdollPlay';

async function main(): Promise<void> {
  const server = spawn('npx', ['vite', 'preview', '--port', String(port), '--strictPort', '--host', '127.0.0.1'], { cwd: ROOT, stdio: ['ignore', 'pipe', 'pipe'] });
  const base = `http://127.0.0.1:${port}/`;
  try {
    for (let i = 0; i < 100; i++) {
      try { if ((await fetch(base)).ok) break; } catch { /* not up yet */ }
      await new Promise((r) => setTimeout(r, 300));
    }
    const browser = await chromium.launch({ executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium', args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
    try {
      const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
      await page.goto(base);
      await openBest(page);
      await page.getByTestId('play-toggle').click();
      await waitPlay(page, `${P}.running && ${P}.time > 0.5`);
      const newtons = await page.getByTestId('play-newtons').inputValue();
      const seconds = await page.getByTestId('play-seconds').inputValue();
      console.log(`${file}: generation ${best.generation}, candidate ${best.candidate}; default push ${newtons} N for ${seconds} s to the pelvis`);
      const rates: Array<{ fps: number; realTime: number }> = [];
      for (const side of ['behind', 'left', 'right'] as const) {
        const outcomes: string[] = [];
        let upright = 0;
        for (let k = 0; k < tries; k++) {
          await reset(page);
          const at = 3 + 0.37 * k;
          await waitPlay(page, `${P}.time >= ${at}`);
          const t = await page.evaluate(`${P}.time`) as number;
          await page.evaluate(`${P}.pushFrom('${side}')`);
          await waitPlay(page, `${P}.time >= ${t + 5} || ${P}.everFallen`);
          const fell = await page.evaluate(`${P}.everFallen`) as boolean;
          if (!fell) upright++;
          outcomes.push(`${t.toFixed(2)} s: ${fell ? 'fell' : 'upright'}`);
          rates.push(await page.evaluate(`({ fps: ${P}.fps, realTime: ${P}.realTime })`) as { fps: number; realTime: number });
        }
        console.log(`push from ${side}: upright in ${upright} of ${tries} (${outcomes.join('; ')})`);
      }
      for (const side of [1, -1]) {
        await reset(page);
        await waitPlay(page, `${P}.time >= 2`);
        const { p, h, t0 } = await page.evaluate(`({ p: ${P}.pelvis, h: ${P}.heading, t0: ${P}.time })`) as { p: { x: number; z: number }; h: { x: number; z: number }; t0: number };
        // Its left is (hz, -hx) (the controller's right is (-hz, hx)).
        const fx = p.x + 3 * side * h.z, fz = p.z - 3 * side * h.x;
        await page.evaluate(`${P}.setFlag(${fx}, ${fz})`);
        await waitPlay(page, `Math.hypot(${P}.pelvis.x - ${fx}, ${P}.pelvis.z - ${fz}) < 0.5 || ${P}.everFallen || ${P}.time > ${t0 + 15}`);
        const r = await page.evaluate(`({ fell: ${P}.everFallen, t: ${P}.time, d: Math.hypot(${P}.pelvis.x - ${fx}, ${P}.pelvis.z - ${fz}) })`) as { fell: boolean; t: number; d: number };
        const reached = !r.fell && r.d < 0.5;
        console.log(`flag moved 90 degrees to its ${side > 0 ? 'left' : 'right'} (3 m): ${reached ? `reached in ${(r.t - t0).toFixed(1)} s` : r.fell ? `fell after ${(r.t - t0).toFixed(1)} s, ${r.d.toFixed(2)} m from it` : `not reached in 15 s (${r.d.toFixed(2)} m from it)`}`);
        rates.push(await page.evaluate(`({ fps: ${P}.fps, realTime: ${P}.realTime })`) as { fps: number; realTime: number });
      }
      const med = (xs: number[]) => xs.slice().sort((a, b) => a - b)[Math.floor(xs.length / 2)];
      const slow = await page.getByTestId('play-slow').isVisible();
      console.log(`drawing: median ${med(rates.map((r) => r.fps)).toFixed(1)} fps (min ${Math.min(...rates.map((r) => r.fps)).toFixed(1)}); simulated at median ${(100 * med(rates.map((r) => r.realTime))).toFixed(0)} % of real time; the page's "cannot keep up" notice ${slow ? 'is shown' : 'is not shown'}`);
    } finally {
      await browser.close();
    }
  } finally {
    server.kill();
  }
}

/** Imports the run file through the page's file input and opens its best candidate in the replay. */
async function openBest(page: Page): Promise<void> {
  await page.getByTestId('import-run').setInputFiles({ name: file.split('/').pop()!, mimeType: 'application/json', buffer: Buffer.from(text) });
  await page.getByTestId('run-row').first().waitFor({ timeout: 60_000 });
  await page.getByTestId('run-row').first().getByRole('button', { name: 'Replay' }).click();
  await page.getByTestId('replay-generation').selectOption(String(best.generation));
  await page.getByTestId('replay-candidate').selectOption(String(best.candidate));
  await page.waitForFunction(`!document.querySelector('[data-testid="play-toggle"]').disabled && document.querySelector('[data-testid="replay-candidate"]').value === '${best.candidate}'`, undefined, { timeout: 180_000 });
}

async function reset(page: Page): Promise<void> {
  const n = await page.evaluate(`${P}.resets`) as number;
  await page.getByTestId('play-reset').click();
  await waitPlay(page, `${P}.resets > ${n} && ${P}.running`);
}

function waitPlay(page: Page, expr: string): Promise<unknown> {
  return page.waitForFunction(expr, undefined, { timeout: 300_000, polling: 50 });
}

main().catch((e) => { console.error(`play-measure: ${e instanceof Error ? e.message : String(e)}`); process.exit(1); });
