/**
 * `npx tsx bench/page.ts [walker|rate|first-walker|link] [--runs N] [--seeds 1,2,3] [--no-build] [--root DIR] [--base DIR]`: the page's first-minute figures in headless
 * Chromium (software WebGL), on the production build served by `vite preview`, as a user gets it.
 * - walker: "Watch a walker" on a fresh page (a new browser context each time: empty IndexedDB),
 *   and again after Evolve, 20 s, Stop: ms from the click to the first walker frame drawn and to
 *   the bit-for-bit verdict on screen. Median of N (default 5). Targets: <= 1000 ms and <= 8000 ms.
 * - rate: evaluations per second of the default run at Max with the 3D view on (adaptive frame
 *   rate) and hidden (the page's "hide the 3D view" toggle), 30 s each after a 5 s warm-up, N tries
 *   of each interleaved. Target: the median on >= 70 % of the median hidden.
 * - first-walker: the default run (Evolve with the form as a new visitor finds it, but the seed)
 *   on seeds 1, 2 and 3 (--seeds), N tries each (default 3): seconds from the click to the first
 *   completed generation whose best meets every walk goal (the walk preset's gaitWalk is 1 only
 *   then), taken in the page; at most 180 s a try. Target: median <= 120 s per seed.
 * - link: a walker link (Copy walker link) and a run link (`?run=<a run file elsewhere>&g=&c=`)
 *   opened in a fresh browser context, N tries each interleaved: ms from the navigation's start to
 *   the first frame of the candidate's motion drawn (it plays as its episode runs) and to the
 *   bit-for-bit verdict (the episode's end), with the page's marks. Target: the candidate
 *   replaying within 2 s (median of the first frame). `--base DIR`: another checkout's build,
 *   each try run on both in turns.
 * Each try is printed with the 1-minute load average, then the medians.
 * Timestamps are taken in the page (performance.now() at the click, at the first frame, at the
 * badge change), so polling from here adds nothing to them.
 */
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { createServer } from 'node:net';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { readFileSync } from 'node:fs';
import { chromium, type Browser, type Page } from '@playwright/test';
import { median } from './stats.ts';

// --root DIR: build and serve another checkout (an older commit, to compare with this one under the same load).
const rootAt = process.argv.indexOf('--root');
const ROOT = rootAt > 0 ? process.argv[rootAt + 1] : new URL('..', import.meta.url).pathname;
const CHROMIUM = process.env.CHROMIUM_PATH || '/usr/bin/chromium';
const ARGS = [
  '--no-sandbox',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
];

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const s = createServer().listen(0, '127.0.0.1', () => {
      const a = s.address();
      s.close(() => (typeof a === 'object' && a ? resolve(a.port) : reject(new Error('no free port'))));
    });
  });
}

// --base DIR (link): another checkout served beside this one, its tries interleaved with this one's (the same load on both).
const baseAt = process.argv.indexOf('--base');
const BASE = baseAt > 0 ? process.argv[baseAt + 1] : null;

/** The build this bench serves: a folder of its own, so an e2e build of dist/ meanwhile cannot replace the chunks the open page loads. */
const outDir = (root: string) => join(tmpdir(), root === ROOT ? 'ragdoll-bench-page' : 'ragdoll-bench-page-base');

async function serve(root = ROOT): Promise<{ url: string; proc: ChildProcess }> {
  const OUT = outDir(root);
  if (!process.argv.includes('--no-build')) {
    const b = spawnSync('npx', ['vite', 'build', '--logLevel', 'error', '--outDir', OUT, '--emptyOutDir'], {
      cwd: root,
      encoding: 'utf8',
    });
    if (b.status !== 0) throw new Error(`vite build failed: ${b.stderr || b.stdout}`);
  }
  const port = await freePort();
  const args = ['vite', 'preview', '--outDir', OUT, '--port', String(port), '--strictPort', '--host', '127.0.0.1'];
  const proc = spawn('npx', args, {
    cwd: root,
    stdio: 'ignore',
    detached: true,
  });
  const url = `http://127.0.0.1:${port}/`;
  for (let i = 0; i < 100; i++) {
    try {
      if ((await fetch(url)).ok) return { url, proc };
    } catch {
      /* not up yet */
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  process.kill(-proc.pid!);
  throw new Error(`vite preview did not answer at ${url}`);
}

interface WatchRow {
  /** ms from the click to the first walker frame drawn, and to that frame on screen (see watch()). */
  frameMs: number;
  shownMs: number;
  verdictMs: number;
  posesMs: number | null;
  workerMs: number | null;
  badge: string;
  load: number;
  /** The page's ragdoll:* marks after the click (ms since it), the main thread's long tasks between the click and the first frame (ms each), live-view frames drawn meanwhile. */
  marks: string;
  longTasks: number[];
  liveFrames: number;
}

/**
 * Clicks "Watch a walker" and returns ms to the first walker frame and to the verdict (page
 * clock), and, to tell where the time went, when the shipped poses and the simulation worker's
 * script had arrived (resource timing; null when they were already there before the click).
 */
async function watch(page: Page): Promise<WatchRow> {
  await page.evaluate(() => {
    const w = window as unknown as { __t: Record<string, number> };
    w.__t = {};
    const lt: Array<{ start: number; duration: number }> = [];
    (w as unknown as { __lt: typeof lt }).__lt = lt;
    try {
      new PerformanceObserver((l) => {
        for (const e of l.getEntries()) lt.push({ start: e.startTime, duration: e.duration });
      }).observe({ type: 'longtask', buffered: false });
    } catch {
      /* no long-task timing in this browser */
    }
    // Every animation frame after the click: [frame time, when its callbacks ran] (see watch()).
    const ticks: Array<[number, number]> = [];
    const f = w as unknown as { __ticks: typeof ticks; __tick: FrameRequestCallback };
    f.__ticks = ticks;
    // A property, not a named const: tsx would wrap a named function in a helper the page does not have.
    f.__tick = (ts) => {
      ticks.push([ts, performance.now()]);
      if (ticks.length < 5000) requestAnimationFrame(f.__tick);
    };
    document.getElementById('watch-walker')!.addEventListener(
      'click',
      () => {
        w.__t.click = performance.now();
        w.__t.liveFrames = window.__ragdoll?.frames ?? 0;
        requestAnimationFrame(f.__tick);
      },
      { capture: true, once: true },
    );
    new MutationObserver((_, obs) => {
      if (!document.querySelector('.replay-canvas[data-pose-frame-at]')) return;
      w.__t.liveFramesAtFrame = window.__ragdoll?.frames ?? 0;
      obs.disconnect();
    }).observe(document.body, { subtree: true, attributes: true, attributeFilter: ['data-pose-frame-at'] });
    new MutationObserver(() => {
      const b = document.querySelector<HTMLElement>('[data-testid="replay-badge"]');
      if (b && /reproduced|diverged|error/.test(b.dataset.state ?? '') && !w.__t.verdict)
        w.__t.verdict = performance.now();
    }).observe(document.body, { subtree: true, attributes: true, attributeFilter: ['data-state'], childList: true });
  });
  const load = loadavg()[0];
  await page.getByTestId('watch-walker').click();
  await page.waitForFunction(() => (window as unknown as { __t: Record<string, number> }).__t.verdict, null, {
    timeout: 120_000,
    polling: 200,
  });
  await page.waitForFunction(() => document.querySelector<HTMLElement>('.replay-canvas')?.dataset.poseFrameAt, null, {
    timeout: 120_000,
    polling: 200,
  });
  // Two more animation frames after it (see watch()).
  await page.waitForFunction(
    () => {
      const frame = Number(document.querySelector<HTMLElement>('.replay-canvas')!.dataset.poseFrameAt);
      return (
        (window as unknown as { __ticks: Array<[number, number]> }).__ticks.filter(([, at]) => at > frame).length >= 3
      );
    },
    null,
    { timeout: 120_000, polling: 200 },
  );
  // No named functions inside evaluate(): tsx would wrap them in a helper the page does not have.
  const t = await page.evaluate(
    (parts) => {
      const [poses, worker] = parts.map(
        (part) =>
          performance
            .getEntriesByType('resource')
            .filter((e) => e.name.includes(part))
            .map((e) => (e as PerformanceResourceTiming).responseEnd)
            .pop() ?? null,
      );
      const { click, verdict, liveFrames, liveFramesAtFrame } = (
        window as unknown as { __t: { click: number; verdict: number; liveFrames: number; liveFramesAtFrame: number } }
      ).__t;
      const frame = Number(document.querySelector<HTMLElement>('.replay-canvas')!.dataset.poseFrameAt);
      const marks = performance
        .getEntriesByType('mark')
        .filter((m) => m.name.startsWith('ragdoll:') && m.startTime >= click)
        .map((m) => `${m.name.slice(8)} ${Math.round(m.startTime - click)}`)
        .join(', ');
      const lt = (window as unknown as { __lt: Array<{ start: number; duration: number }> }).__lt;
      const longTasks = lt
        .filter((e) => e.start + e.duration >= click && e.start <= frame)
        .map((e) => Math.round(e.duration));
      // On screen: a frame drawn in one animation frame is swapped while the next one waits, so
      // it is shown when the second animation frame after its own begins (the browser begins none
      // while a swap is pending); drawing is not showing on a software rasteriser.
      const ticks = (window as unknown as { __ticks: Array<[number, number]> }).__ticks;
      // Its own animation frame: the last that began (frame time) before it was drawn.
      const own =
        ticks
          .filter(([ts]) => ts <= frame)
          .map(([ts]) => ts)
          .pop() ?? -Infinity;
      const later = ticks.filter(([ts]) => ts > own);
      const shown = later.length >= 2 ? later[1][1] : NaN;
      return {
        click,
        verdict,
        frame,
        shown,
        poses,
        worker,
        marks,
        longTasks,
        liveFrames: liveFramesAtFrame - liveFrames,
      };
    },
    ['walker-poses', 'sim-worker'],
  );
  const badge = (await page.getByTestId('replay-badge').textContent()) ?? '';
  const since = (x: number | null) => (x === null || x < t.click ? null : x - t.click);
  return {
    frameMs: t.frame - t.click,
    shownMs: t.shown - t.click,
    verdictMs: t.verdict - t.click,
    posesMs: since(t.poses),
    workerMs: since(t.worker),
    badge,
    load,
    marks: t.marks,
    longTasks: t.longTasks,
    liveFrames: t.liveFrames,
  };
}

async function fresh(browser: Browser, url: string): Promise<Page> {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const page = await ctx.newPage();
  await page.goto(url);
  await page.getByRole('button', { name: 'Evolve', exact: true }).waitFor();
  return page;
}

const ms = (x: number | null) => (x === null ? 'before' : `${Math.round(x)}`);

async function walkerRows(browser: Browser, url: string, runs: number): Promise<void> {
  for (const afterEvolve of only === 'fresh' ? [false] : only === 'after' ? [true] : [false, true]) {
    const what = afterEvolve ? 'after Evolve, 20 s, Stop' : 'fresh page';
    const rows: WatchRow[] = [];
    for (let i = 0; i < runs; i++) {
      const page = await fresh(browser, url);
      if (afterEvolve) {
        await page.getByRole('button', { name: 'Evolve', exact: true }).click();
        await page.waitForTimeout(20_000);
        await page.getByRole('button', { name: 'Stop', exact: true }).click();
      }
      const r = await watch(page);
      rows.push(r);
      console.log(
        `  ${what}, try ${i + 1}: first frame drawn ${Math.round(r.frameMs)} ms, shown ${Math.round(r.shownMs)} ms, verdict ${Math.round(r.verdictMs)} ms (poses arrived ${ms(r.posesMs)}, worker script ${ms(r.workerMs)}), ${r.badge.includes('reproduced') ? 'reproduced' : r.badge}, load ${r.load.toFixed(1)}`,
      );
      console.log(
        `    marks: ${r.marks || 'none'}; long tasks before the frame: ${r.longTasks.join(', ') || 'none'} ms; live frames drawn meanwhile: ${r.liveFrames}`,
      );
      await page.context().close();
    }
    const f = rows.map((r) => Math.round(r.frameMs)),
      sh = rows.map((r) => Math.round(r.shownMs)),
      v = rows.map((r) => Math.round(r.verdictMs));
    console.log(
      `${what}: first frame drawn ${f.join(', ')} ms (median ${median(f)}); shown ${sh.join(', ')} ms (median ${median(sh)}); verdict ${v.join(', ')} ms (median ${median(v)}); load ${rows.map((r) => r.load.toFixed(1)).join(', ')}`,
    );
  }
}

/** Evaluations per second of the default run at Max, 30 s after a 5 s warm-up, the view on (adaptive) or hidden. */
async function rate(
  browser: Browser,
  url: string,
  hidden: boolean,
): Promise<{ rate: number; fps: number; load: number }> {
  const page = await fresh(browser, url);
  await page.getByLabel('Max', { exact: true }).check();
  if (hidden) await page.getByTestId('hide-view').check();
  await page.getByRole('button', { name: 'Evolve', exact: true }).click();
  await page.waitForFunction(() => window.__ragdoll?.state === 'running');
  await page.waitForTimeout(5_000);
  const read = () =>
    page.evaluate(() => ({ n: window.__ragdoll!.evaluations, frames: window.__ragdoll!.frames, t: performance.now() }));
  const a = await read();
  await page.waitForTimeout(30_000);
  const b = await read();
  const load = loadavg()[0];
  await page.context().close();
  const s = (b.t - a.t) / 1000;
  return { rate: (b.n - a.n) / s, fps: (b.frames - a.frames) / s, load };
}

async function rateRows(browser: Browser, url: string, runs: number): Promise<void> {
  const on: number[] = [],
    off: number[] = [];
  // Interleaved, so a change in the machine's load falls on both alike.
  for (let i = 0; i < runs; i++) {
    for (const hidden of [false, true]) {
      const r = await rate(browser, url, hidden);
      (hidden ? off : on).push(r.rate);
      console.log(
        `  try ${i + 1}, view ${hidden ? 'hidden' : 'on (adaptive)'}: ${r.rate.toFixed(2)} evaluations/s, ${r.fps.toFixed(2)} frames/s drawn, load ${r.load.toFixed(1)}`,
      );
    }
  }
  const mOn = median(on),
    mOff = median(off);
  console.log(
    `view on: ${on.map((x) => x.toFixed(2)).join(', ')} (median ${mOn.toFixed(2)}); hidden: ${off.map((x) => x.toFixed(2)).join(', ')} (median ${mOff.toFixed(2)}); on/hidden ${((100 * mOn) / mOff).toFixed(0)} % (target >= 70 %)`,
  );
}

/** The longest a first-walker try waits (s). */
const FIRST_WALKER_CAP = 180;

/**
 * Evolve at the defaults but `seed` on a fresh page: seconds (page clock) from the click to the
 * first completed generation whose best meets every walk goal, and its generation; null when
 * none did within FIRST_WALKER_CAP (then the best reached and the generations done).
 */
async function firstWalker(
  browser: Browser,
  url: string,
  seed: number,
): Promise<{ seconds: number | null; generation: number; best: number; load: number; speed: string }> {
  const page = await fresh(browser, url);
  const field = page.getByLabel('Seed', { exact: true });
  await field.fill(String(seed));
  await field.blur();
  await page.waitForFunction(() => !document.querySelector<HTMLButtonElement>('#evolve')?.disabled);
  await page.evaluate(() => {
    const w = window as unknown as { __first: { at: number; walker: number | null } };
    w.__first = { at: 0, walker: null };
    document.getElementById('evolve')!.addEventListener('click', () => (w.__first.at = performance.now()), {
      capture: true,
      once: true,
    });
    const poll = setInterval(() => {
      const recs = window.__ragdoll?.records ?? [];
      if (recs.some((r) => r.stats.best >= 1)) {
        w.__first.walker = performance.now();
        clearInterval(poll);
      }
    }, 100);
  });
  await page.getByRole('button', { name: 'Evolve', exact: true }).click();
  await page
    .waitForFunction(
      () => (window as unknown as { __first: { walker: number | null } }).__first.walker !== null,
      null,
      {
        timeout: FIRST_WALKER_CAP * 1000,
        polling: 500,
      },
    )
    .catch(() => {});
  const r = await page.evaluate(() => {
    const f = (window as unknown as { __first: { at: number; walker: number | null } }).__first;
    const recs = window.__ragdoll!.records;
    const hit = recs.findIndex((x) => x.stats.best >= 1);
    return {
      seconds: f.walker === null ? null : (f.walker - f.at) / 1000,
      generation: hit >= 0 ? hit : recs.length,
      best: Math.max(0, ...recs.map((x) => x.stats.best)),
      speed: String(window.__ragdoll!.speed),
    };
  });
  const load = loadavg()[0];
  await page.context().close();
  return { ...r, load };
}

async function firstWalkerRows(browser: Browser, url: string, runs: number, seeds: number[]): Promise<void> {
  const per = new Map<number, number[]>();
  // Round-robin over the seeds, so a change in the machine's load falls on all of them alike.
  for (let i = 0; i < runs; i++) {
    for (const seed of seeds) {
      const r = await firstWalker(browser, url, seed);
      const t = r.seconds ?? Infinity;
      per.set(seed, [...(per.get(seed) ?? []), t]);
      console.log(
        `  seed ${seed}, try ${i + 1} (speed ${r.speed}): ${r.seconds === null ? `no walker within ${FIRST_WALKER_CAP} s (best ${r.best.toFixed(4)} after ${r.generation} generations)` : `a walker at ${r.seconds.toFixed(1)} s, generation ${r.generation}`}, load ${r.load.toFixed(1)}`,
      );
    }
  }
  for (const [seed, ts] of per)
    console.log(
      `seed ${seed}: ${ts.map((t) => (Number.isFinite(t) ? t.toFixed(1) : `>${FIRST_WALKER_CAP}`)).join(', ')} s (median ${Number.isFinite(median(ts)) ? median(ts).toFixed(1) : `>${FIRST_WALKER_CAP}`} s; target <= 120 s)`,
    );
}

/** What a link opened in a fresh browser context gave: ms (page clock, from the navigation's start) to each step. */
interface LinkRow {
  frameMs: number;
  verdictMs: number;
  /** Wall ms from goto() in Node to the verdict seen here (polled every 50 ms). */
  wallMs: number;
  badge: string;
  marks: string;
  load: number;
}

/**
 * Opens `link` in a new browser context (empty IndexedDB, no cache: as a person the link was
 * sent to) and times, in the page's clock from the navigation's start, the first replay frame
 * drawn and the bit-for-bit verdict; `route` serves a run file at a foreign address first.
 */
async function openLink(browser: Browser, link: string, route?: { url: string; body: string }): Promise<LinkRow> {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  if (route)
    await ctx.route(route.url, (r) =>
      r.fulfill({
        status: 200,
        body: route.body,
        headers: { 'content-type': 'application/json', 'access-control-allow-origin': '*' },
      }),
    );
  await ctx.addInitScript(() => {
    const w = window as unknown as { __link: Record<string, number> };
    w.__link = {};
    new MutationObserver(() => {
      const b = document.querySelector<HTMLElement>('[data-testid="replay-badge"]');
      if (b && /reproduced|diverged|error/.test(b.dataset.state ?? '') && !w.__link.verdict)
        w.__link.verdict = performance.now();
      const c = document.querySelector<HTMLElement>('.replay-canvas[data-pose-frame-at]');
      if (c && !w.__link.frame) w.__link.frame = Number(c.dataset.poseFrameAt);
    }).observe(document, {
      subtree: true,
      childList: true,
      attributes: true,
      attributeFilter: ['data-state', 'data-pose-frame-at'],
    });
  });
  const page = await ctx.newPage();
  const load = loadavg()[0];
  const t0 = Date.now();
  await page.goto(link, { waitUntil: 'commit' });
  await page.waitForFunction(() => (window as unknown as { __link: Record<string, number> }).__link?.verdict, null, {
    timeout: 180_000,
    polling: 50,
  });
  const wallMs = Date.now() - t0;
  // The first frame can come after the verdict (the motion is loaded with it): wait for it too.
  await page
    .waitForFunction(() => (window as unknown as { __link: Record<string, number> }).__link.frame, null, {
      timeout: 30_000,
      polling: 50,
    })
    .catch(() => {});
  const t = await page.evaluate(() => {
    const l = (window as unknown as { __link: Record<string, number> }).__link;
    const res = performance
      .getEntriesByType('resource')
      .filter((e) => /sim-worker|index-|\.wasm/.test(e.name))
      .map(
        (e) => `${e.name.split('/').pop()!.slice(0, 24)} ${Math.round((e as PerformanceResourceTiming).responseEnd)}`,
      );
    const marks = performance
      .getEntriesByType('mark')
      .filter((m) => m.name.startsWith('ragdoll:'))
      .map((m) => `${m.name.slice(8)} ${Math.round(m.startTime)}`);
    const nav = performance.getEntriesByType('navigation')[0] as PerformanceNavigationTiming | undefined;
    return {
      frame: l.frame ?? NaN,
      verdict: l.verdict,
      marks: [
        `domContentLoaded ${Math.round(nav?.domContentLoadedEventEnd ?? NaN)}`,
        ...res.map((r) => `loaded ${r}`),
        ...marks,
      ].join(', '),
    };
  });
  const badge = (await page.getByTestId('replay-badge').textContent()) ?? '';
  await ctx.close();
  return { frameMs: t.frame, verdictMs: t.verdict, wallMs, badge, marks: t.marks, load };
}

/**
 * link: a walker link copied from the replay (Copy walker link) and a run link (a run file at
 * another address, with its generation and candidate), each opened `runs` times in a fresh
 * context, interleaved. Target: the verdict within 2 s (median).
 */
async function linkRows(browser: Browser, url: string, runs: number, baseUrl: string | null): Promise<void> {
  const src = await fresh(browser, `${url}?watch=walker`);
  await src.getByTestId('replay-badge').and(src.locator('[data-state="reproduced"]')).waitFor({ timeout: 120_000 });
  await src.getByTestId('copy-walker-link').click();
  const walkerSearch = new URL(await src.getByTestId('share-link').inputValue()).search;
  await src.context().close();
  const body = readFileSync(join(ROOT, 'examples/walker.json'), 'utf8');
  const best = (JSON.parse(body) as { best: Array<{ generation: number; candidate: number }> }).best[0];
  const runUrl = 'https://runs.example.org/walker.json';
  const runSearch = `?run=${encodeURIComponent(runUrl)}&g=${best.generation}&c=${best.candidate}`;
  // With --base: each try on this build, then on the base build, under the same load.
  const builds = baseUrl
    ? ([
        ['this', url],
        ['base', baseUrl],
      ] as const)
    : ([['this', url]] as const);
  const rows = new Map<string, LinkRow[]>();
  for (let i = 0; i < runs; i++) {
    for (const kind of ['walker', 'run'] as const) {
      for (const [label, at] of builds) {
        const r =
          kind === 'walker'
            ? await openLink(browser, `${at}${walkerSearch}`)
            : await openLink(browser, `${at}${runSearch}`, { url: runUrl, body });
        const key = `${kind} link${baseUrl ? ` (${label})` : ''}`;
        rows.set(key, [...(rows.get(key) ?? []), r]);
        console.log(
          `  ${key}, try ${i + 1}: first frame drawn ${Math.round(r.frameMs)} ms, verdict ${Math.round(r.verdictMs)} ms (wall ${r.wallMs} ms), ${r.badge.includes('reproduced') ? 'reproduced' : r.badge}, load ${r.load.toFixed(1)}`,
        );
        console.log(`    ${r.marks}`);
      }
    }
  }
  for (const [key, rs] of rows) {
    const f = rs.map((r) => Math.round(r.frameMs)),
      v = rs.map((r) => Math.round(r.verdictMs)),
      w = rs.map((r) => r.wallMs);
    console.log(
      `${key} in a fresh context: first frame ${f.join(', ')} ms (median ${median(f)}; target <= 2000); verdict ${v.join(', ')} ms (median ${median(v)}); wall ${w.join(', ')} ms (median ${median(w)}); load ${rs.map((r) => r.load.toFixed(1)).join(', ')}`,
    );
  }
}

const what = process.argv[2] ?? 'walker';
const seedsAt = process.argv.indexOf('--seeds');
const seeds = seedsAt > 0 ? process.argv[seedsAt + 1].split(',').map(Number) : [1, 2, 3];
const runsAt = process.argv.indexOf('--runs');
const runs = runsAt > 0 ? Number(process.argv[runsAt + 1]) : 5;
// --only fresh|after: one of the walker's two series.
const onlyAt = process.argv.indexOf('--only');
const only = onlyAt > 0 ? process.argv[onlyAt + 1] : null;
const { url, proc } = await serve();
const base = what === 'link' && BASE ? await serve(BASE) : null;
const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
try {
  console.log(
    `load average before: ${loadavg()
      .map((x) => x.toFixed(2))
      .join(' ')}`,
  );
  if (what === 'walker') await walkerRows(browser, url, runs);
  else if (what === 'rate') await rateRows(browser, url, runs);
  else if (what === 'link') await linkRows(browser, url, runs, base?.url ?? null);
  else if (what === 'first-walker') await firstWalkerRows(browser, url, runsAt > 0 ? runs : 3, seeds);
  else throw new Error(`unknown section "${what}" (walker, rate, first-walker, link)`);
  console.log(
    `load average after: ${loadavg()
      .map((x) => x.toFixed(2))
      .join(' ')}`,
  );
} finally {
  await browser.close();
  process.kill(-proc.pid!);
  if (base) process.kill(-base.proc.pid!);
}
