// Picture and video export from the replay: "Save picture" downloads a PNG the size of the 3D
// view's drawing buffer; "Record video" a non-empty WebM that the browser plays, as long as the
// replay at its speed (its duration read back by a <video>), named for what it shows. In Chromium
// (SwiftShader WebGL) and Firefox ESR where it has WebGL. The video's first frame goes to SHOTS_DIR.
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { watchConsole } from './helpers.ts';
import { FIREFOX, launchFirefox } from './firefox-helpers.ts';
import { readVerdict } from './runs-helpers.ts';
import { pngSize, READ_VIDEO } from './media-helpers.ts';

const SHOTS = process.env.SHOTS_DIR || 'e2e/artifacts';
const walker = JSON.parse(readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8'));
/** The walker's replay: its episode and the judging second after it (the playback shows both). */
const REPLAY_SECONDS = walker.config.task.episodeSeconds + 1;

/** The exported files, caught in the page (what the download link hands to the browser). */
const CATCH_DOWNLOADS = () => {
  const w = window as unknown as { __downloads: { name: string; b64: Promise<string> }[] };
  w.__downloads = [];
  const click = HTMLAnchorElement.prototype.click;
  HTMLAnchorElement.prototype.click = function (this: HTMLAnchorElement) {
    if (this.download && this.href.startsWith('blob:')) {
      const b64 = fetch(this.href)
        .then((r) => r.arrayBuffer())
        .then((buf) => {
          let s = '';
          const u = new Uint8Array(buf);
          for (let i = 0; i < u.length; i += 8192) s += String.fromCharCode(...u.subarray(i, i + 8192));
          return btoa(s);
        });
      w.__downloads.push({ name: this.download, b64 });
      return;
    }
    click.call(this);
  };
};

test('Chromium: a PNG of the frame on screen and a WebM of the replay at its speed, playable, of its length', async ({
  page,
}) => {
  test.setTimeout(240_000);
  mkdirSync(SHOTS, { recursive: true });
  const errors = watchConsole(page);
  await page.goto('./?watch=walker');
  expect((await readVerdict(page)).badge).toContain('reproduced bit-for-bit');
  const { generation: g, candidate: c } = walker.best[0];

  const [still] = await Promise.all([page.waitForEvent('download'), page.getByTestId('save-picture').click()]);
  expect(still.suggestedFilename()).toMatch(new RegExp(`^watch-a-walker-gen${g}-cand${c}-t\\d+\\.\\d\\ds\\.png$`));
  const png = readFileSync(await still.path());
  const buffer = await page.evaluate(() => {
    const cv = document.querySelector<HTMLCanvasElement>(
      '[data-testid="replay-view"] .replay-stage canvas:not([hidden])',
    )!;
    return { width: cv.width, height: cv.height };
  });
  expect(pngSize(png)).toEqual(buffer);
  await expect(page.getByTestId('link-notice')).toContainText(`(${buffer.width} × ${buffer.height})`);

  // At 1x: the video lasts the replay (its episode and the judging second), recorded in about that time.
  const started = Date.now();
  const [video] = await Promise.all([
    page.waitForEvent('download', { timeout: 120_000 }),
    page.getByTestId('record-video').click(),
  ]);
  const took = (Date.now() - started) / 1000;
  expect(video.suggestedFilename()).toBe(`watch-a-walker-gen${g}-cand${c}-1x.webm`);
  const webm = readFileSync(await video.path());
  expect(webm.length).toBeGreaterThan(10_000);
  // EBML's magic number: a Matroska / WebM file.
  expect(webm.subarray(0, 4).toString('hex')).toBe('1a45dfa3');
  const read = await page.evaluate(READ_VIDEO, webm.toString('base64'));
  const expected = REPLAY_SECONDS;
  console.log(
    `WebM at 1x: ${read.duration.toFixed(2)} s for a ${expected} s replay, recorded in ${took.toFixed(1)} s, ${webm.length} bytes, ${read.width} x ${read.height}`,
  );
  expect(read.duration).toBeGreaterThan(expected * 0.85);
  expect(read.duration).toBeLessThan(expected * 1.5);
  expect([read.width, read.height]).toEqual([buffer.width, buffer.height]);
  writeFileSync(`${SHOTS}/video-first-frame.png`, Buffer.from(read.firstFrame.split(',')[1], 'base64'));
  await expect(page.getByTestId('record-video')).toHaveText('Record video');
  expect(errors).toEqual([]);
});

test('Firefox ESR: the same WebM and PNG where it has WebGL', async ({ baseURL }) => {
  test.skip(!existsSync(FIREFOX), `Firefox not found at ${FIREFOX} (install firefox-esr, or set FIREFOX_PATH)`);
  test.setTimeout(300_000);
  const browser = await launchFirefox();
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1280, height: 800 });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(`${baseURL}?watch=walker`, { waitUntil: 'load' });
    await page.waitForFunction(
      () =>
        /reproduced|diverged|error/.test(
          document.querySelector<HTMLElement>('[data-testid="replay-badge"]')?.dataset.state ?? '',
        ),
      { timeout: 240_000, polling: 200 },
    );
    const hasGl = await page.evaluate(() => !document.querySelector('[data-testid="replay-no-webgl"]'));
    test.skip(!hasGl, 'this Firefox has no WebGL here: nothing is drawn, so there is nothing to record');
    await page.evaluate(CATCH_DOWNLOADS);
    await page.click('[data-testid="save-picture"]');
    await page.select('select[aria-label="Playback speed"]', '4');
    await page.click('[data-testid="record-video"]');
    await page.waitForFunction(() => (window as unknown as { __downloads: unknown[] }).__downloads.length === 2, {
      timeout: 120_000,
      polling: 200,
    });
    const files = await page.evaluate(async () =>
      Promise.all(
        (window as unknown as { __downloads: { name: string; b64: Promise<string> }[] }).__downloads.map(async (d) => ({
          name: d.name,
          b64: await d.b64,
        })),
      ),
    );
    expect(files[0].name).toMatch(/\.png$/);
    const buffer = await page.evaluate(() => {
      const cv = document.querySelector<HTMLCanvasElement>(
        '[data-testid="replay-view"] .replay-stage canvas:not([hidden])',
      )!;
      return { width: cv.width, height: cv.height };
    });
    expect(pngSize(Buffer.from(files[0].b64, 'base64'))).toEqual(buffer);
    expect(files[1].name).toMatch(/-4x\.webm$/);
    const webm = Buffer.from(files[1].b64, 'base64');
    expect(webm.length).toBeGreaterThan(10_000);
    const read = (await page.evaluate(READ_VIDEO, files[1].b64)) as Awaited<ReturnType<typeof READ_VIDEO>>;
    const expected = REPLAY_SECONDS / 4;
    console.log(`Firefox WebM at 4x: ${read.duration.toFixed(2)} s for a ${expected} s replay, ${webm.length} bytes`);
    expect(read.duration).toBeGreaterThan(expected * 0.85);
    expect(read.duration).toBeLessThan(expected * 1.5);
    expect(errors).toEqual([]);
  } finally {
    await browser.close();
  }
});
