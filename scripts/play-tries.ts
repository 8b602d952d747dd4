/**
 * Play mode's targets (issue 18), tried in the page one by one and printed per try: a walker's run
 * file is imported into a built page in Chromium (software WebGL, as the e2e tests), its best
 * candidate opened in the replay, and play mode started on it. Then:
 *   - pushes with the page's default (the "From behind" / "From the left" / "From the right"
 *     buttons: the force and duration fields' values, on the pelvis), each try after a reset and
 *     at a different time (so a different phase of the gait): upright 5 s after the push, or not;
 *   - a flag moved 90 degrees to its side (left and right in turn), `--flag-distance` m away, each
 *     try after a reset at a different time: reached (pelvis within 0.5 m of it, never fallen)
 *     within 15 s of simulated time, or not;
 *   - drawing: the page's own fps and share of real time, read once a second for 10 s of walking
 *     with nothing else happening, and whether the page says the machine cannot keep up.
 * It changes nothing; a measurement, not a test (the figures depend on the machine and its load).
 *
 *   npx vite build --outDir /tmp/dist && npx tsx scripts/play-tries.ts examples/robust-walker.json --dist /tmp/dist
 *   options: --tries 5  --port 4199  --dist dist  --newtons N (push force; default: the page's)
 *            --flag-distance 3  --only push,flag,fps  --viewport 1280x800
 */
import { spawn } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { chromium, type Page } from '@playwright/test';

const ROOT = resolve(import.meta.dirname, '..');
const args = process.argv.slice(2);
const VALUED = new Set(['tries', 'port', 'dist', 'newtons', 'flag-distance', 'only', 'viewport']);
const opts = new Map<string, string>();
const files: string[] = [];
for (let i = 0; i < args.length; i++) {
  const a = args[i];
  if (a.startsWith('--')) {
    const name = a.slice(2);
    if (!VALUED.has(name)) fail(`unknown option ${a} (known: ${[...VALUED].map((n) => `--${n}`).join(', ')})`);
    if (i + 1 >= args.length) fail(`${a} needs a value`);
    opts.set(name, args[++i]);
  } else files.push(resolve(a));
}
const tries = Number(opts.get('tries') ?? '5');
const port = Number(opts.get('port') ?? '4199');
const dist = resolve(opts.get('dist') ?? resolve(ROOT, 'dist'));
const newtons = opts.has('newtons') ? Number(opts.get('newtons')) : null;
const flagDistance = Number(opts.get('flag-distance') ?? '3');
const viewport = (opts.get('viewport') ?? '1280x800').split('x').map(Number);
if (viewport.length !== 2 || !viewport.every((v) => Number.isInteger(v) && v >= 200 && v <= 4000))
  fail(`--viewport must be WIDTHxHEIGHT, 200-4000 each (got ${opts.get('viewport')})`);
const only = new Set((opts.get('only') ?? 'push,flag,fps').split(','));
if (files.length !== 1) fail(`give one run file (got ${files.length}), e.g. examples/robust-walker.json`);
const file = files[0];
if (!existsSync(file)) fail(`no run file at ${file}`);
if (!Number.isInteger(tries) || tries < 1 || tries > 50)
  fail(`--tries must be a whole number in 1-50 (got ${opts.get('tries')})`);
if (newtons !== null && !(newtons >= 10 && newtons <= 1500))
  fail(`--newtons must be 10-1500 (the page's field's range; got ${opts.get('newtons')})`);
if (!(flagDistance > 0.5 && flagDistance <= 20))
  fail(`--flag-distance must be in (0.5, 20] m (got ${opts.get('flag-distance')})`);
for (const o of only) if (!['push', 'flag', 'fps'].includes(o)) fail(`--only takes push, flag, fps (got ${o})`);
if (!existsSync(resolve(dist, 'index.html')))
  fail(`no built page at ${dist}/index.html: build it (npx vite build --outDir ${dist})`);
const text = readFileSync(file, 'utf8');
const run = JSON.parse(text) as { best: Array<{ generation: number; candidate: number }> };
const best = run.best[0];

const P = 'window.__ragdollPlay';
/** The page's hook, read in one evaluation. */
type State = {
  t: number;
  fallen: boolean;
  p: { x: number; y: number; z: number };
  h: { x: number; z: number };
  fps: number;
  realTime: number;
};
const STATE = `({ t: ${P}.time, fallen: ${P}.everFallen, p: ${P}.pelvis, h: ${P}.heading, fps: ${P}.fps, realTime: ${P}.realTime })`;

function fail(msg: string): never {
  console.error(`play-tries: ${msg}`);
  process.exit(2);
}

async function main(): Promise<void> {
  const server = spawn(
    'npx',
    ['vite', 'preview', '--outDir', dist, '--port', String(port), '--strictPort', '--host', '127.0.0.1'],
    { cwd: ROOT, stdio: ['ignore', 'pipe', 'pipe'] },
  );
  const base = `http://127.0.0.1:${port}/`;
  try {
    let up = false;
    for (let i = 0; i < 200 && !up; i++) {
      try {
        up = (await fetch(base)).ok;
      } catch {
        /* not up yet */
      }
      if (!up) await new Promise((r) => setTimeout(r, 300));
    }
    if (!up) fail(`vite preview did not answer at ${base}`);
    const browser = await chromium.launch({
      executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium',
      args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
    });
    try {
      const page = await browser.newPage({ viewport: { width: viewport[0], height: viewport[1] } });
      await page.goto(base);
      await openBest(page);
      await page.getByTestId('play-toggle').click();
      await waitPlay(page, `${P}.running && ${P}.time > 0.5`);
      if (newtons !== null) await page.getByTestId('play-newtons').fill(String(newtons));
      const n = await page.getByTestId('play-newtons').inputValue();
      const s = await page.getByTestId('play-seconds').inputValue();
      const flag = (await page.evaluate(`${P}.flag`)) as { x: number; z: number };
      console.log(
        `${file}: generation ${best.generation}, candidate ${best.candidate}; push ${n} N for ${s} s to the pelvis; the task's flag at (${flag.x}, ${flag.z})`,
      );
      if (only.has('fps')) await drawing(page);
      if (only.has('push')) for (const side of ['behind', 'left', 'right'] as const) await pushes(page, side);
      if (only.has('flag')) for (const side of ['left', 'right'] as const) await flags(page, side);
    } finally {
      await browser.close();
    }
  } finally {
    server.kill();
  }
}

async function drawing(page: Page): Promise<void> {
  await reset(page);
  const samples: Array<{ fps: number; realTime: number }> = [];
  // The hook's rates are recomputed once a second of wall time: read one per simulated second.
  for (let k = 1; k <= 10; k++) {
    await waitPlay(page, `${P}.time >= ${k + 1}`);
    const st = (await page.evaluate(STATE)) as State;
    samples.push({ fps: st.fps, realTime: st.realTime });
  }
  const slow = await page.getByTestId('play-slow').isVisible();
  const said = await page.getByTestId('play-rate').textContent();
  const size = (await page.evaluate(
    `(() => { const c = document.querySelector('[data-testid="play-canvas"]'); const r = c.getBoundingClientRect(); return Math.round(r.width) + ' x ' + Math.round(r.height) + ' CSS px, drawn at ' + c.width + ' x ' + c.height; })()`,
  )) as string;
  const med = (xs: number[]) => xs.slice().sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  console.log(
    `drawing, 10 simulated seconds of walking, canvas ${size}: fps ${samples.map((r) => r.fps.toFixed(1)).join(' ')} (median ${med(samples.map((r) => r.fps)).toFixed(1)}); real time ${samples.map((r) => (100 * r.realTime).toFixed(0)).join(' ')} % (median ${(100 * med(samples.map((r) => r.realTime))).toFixed(0)} %); the page says "${said}"; its "cannot keep up" notice ${slow ? `is shown: "${await page.getByTestId('play-slow').textContent()}"` : 'is not shown'}`,
  );
}

async function pushes(page: Page, side: 'behind' | 'left' | 'right'): Promise<void> {
  let upright = 0;
  for (let k = 0; k < tries; k++) {
    await reset(page);
    const at = 3 + 0.37 * k;
    await waitPlay(page, `${P}.time >= ${at}`);
    const before = (await page.evaluate(STATE)) as State;
    await page.evaluate(`${P}.pushFrom('${side}')`);
    await waitPlay(page, `${P}.time >= ${before.t + 5} || ${P}.everFallen`);
    const after = (await page.evaluate(STATE)) as State;
    if (!after.fallen) upright++;
    const moved = Math.hypot(after.p.x - before.p.x, after.p.z - before.p.z);
    console.log(
      `  push from ${side}, try ${k + 1}: at ${before.t.toFixed(2)} s, ${after.fallen ? `fell ${(after.t - before.t).toFixed(2)} s after it` : `upright 5 s after it (${moved.toFixed(2)} m walked)`} [${after.fps.toFixed(0)} fps, ${(100 * after.realTime).toFixed(0)} % real time]`,
    );
  }
  console.log(`push from ${side}: upright in ${upright} of ${tries}`);
}

async function flags(page: Page, side: 'left' | 'right'): Promise<void> {
  let reached = 0;
  for (let k = 0; k < tries; k++) {
    await reset(page);
    await waitPlay(page, `${P}.time >= ${2 + 0.37 * k}`);
    const st = (await page.evaluate(STATE)) as State;
    // The walker's left is (hz, -hx) (the controller's right is (-hz, hx)).
    const sg = side === 'left' ? 1 : -1;
    const fx = st.p.x + flagDistance * sg * st.h.z,
      fz = st.p.z - flagDistance * sg * st.h.x;
    await page.evaluate(`${P}.setFlag(${fx}, ${fz})`);
    const near = `Math.hypot(${P}.pelvis.x - ${fx}, ${P}.pelvis.z - ${fz}) < 0.5`;
    await waitPlay(page, `${near} || ${P}.everFallen || ${P}.time > ${st.t + 15}`);
    const r = (await page.evaluate(
      `({ ...${STATE}, d: Math.hypot(${P}.pelvis.x - ${fx}, ${P}.pelvis.z - ${fz}) })`,
    )) as State & { d: number };
    const ok = !r.fallen && r.d < 0.5;
    if (ok) reached++;
    const dt = (r.t - st.t).toFixed(1);
    console.log(
      `  flag ${flagDistance} m to its ${side}, try ${k + 1} (moved at ${st.t.toFixed(2)} s): ${ok ? `reached in ${dt} s` : r.fallen ? `fell after ${dt} s, ${r.d.toFixed(2)} m from it` : `not reached in 15 s (${r.d.toFixed(2)} m from it)`}`,
    );
  }
  console.log(`flag to its ${side}: reached within 15 s in ${reached} of ${tries}`);
}

/** Imports the run file through the page's file input and opens its best candidate in the replay. */
async function openBest(page: Page): Promise<void> {
  await page
    .getByTestId('import-run')
    .setInputFiles({ name: file.split('/').pop()!, mimeType: 'application/json', buffer: Buffer.from(text) });
  await page.getByTestId('run-row').first().waitFor({ timeout: 60_000 });
  await page.getByTestId('run-row').first().getByRole('button', { name: 'Replay' }).click();
  await page.getByTestId('replay-generation').selectOption(String(best.generation));
  await page.getByTestId('replay-candidate').selectOption(String(best.candidate));
  await page.waitForFunction(
    `!document.querySelector('[data-testid="play-toggle"]').disabled && document.querySelector('[data-testid="replay-candidate"]').value === '${best.candidate}'`,
    undefined,
    { timeout: 300_000 },
  );
}

async function reset(page: Page): Promise<void> {
  const n = (await page.evaluate(`${P}.resets`)) as number;
  await page.getByTestId('play-reset').click();
  await waitPlay(page, `${P}.resets > ${n} && ${P}.running && !${P}.everFallen`);
}

function waitPlay(page: Page, expr: string): Promise<unknown> {
  return page.waitForFunction(expr, undefined, { timeout: 600_000, polling: 50 });
}

main().catch((e) => {
  console.error(`play-tries: ${e instanceof Error ? e.message : String(e)}`);
  process.exit(1);
});
