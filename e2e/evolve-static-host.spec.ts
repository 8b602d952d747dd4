// `npm run build` gives a dist/ that works from any static host and any base path, with no
// special headers: served here by a bare file server under a deep sub-path (as GitHub Pages
// serves a project site), the page loads, starts its Web Workers and completes a generation.
import { createServer, type Server } from 'node:http';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { extname, join, normalize } from 'node:path';
import { expect, test } from '@playwright/test';
import { ROOT, startRun, waitIdle, watchConsole } from './helpers.ts';

const DIST = join(ROOT, 'dist');
const BASE = '/some/project/path/';
const TYPES: Record<string, string> = {
  '.html': 'text/html',
  '.js': 'text/javascript',
  '.css': 'text/css',
  '.svg': 'image/svg+xml',
  '.json': 'application/json',
  '.png': 'image/png',
};

function serveDist(): Promise<{ server: Server; url: string }> {
  const server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    if (!path.startsWith(BASE)) {
      res.writeHead(404).end();
      return;
    }
    let file = normalize(join(DIST, path.slice(BASE.length)));
    if (!file.startsWith(DIST)) {
      res.writeHead(403).end();
      return;
    }
    if (existsSync(file) && statSync(file).isDirectory()) file = join(file, 'index.html');
    if (!existsSync(file)) {
      res.writeHead(404).end();
      return;
    }
    // Only a content type: no COOP/COEP or any other header the page might rely on.
    res.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream' }).end(readFileSync(file));
  });
  return new Promise((resolve) =>
    server.listen(0, '127.0.0.1', () => {
      const a = server.address();
      resolve({ server, url: `http://127.0.0.1:${typeof a === 'object' && a ? a.port : 0}${BASE}` });
    }),
  );
}

test('the production build runs from a sub-path of a plain static file server', async ({ page }) => {
  // The webServer step of the config has just run `npm run build`.
  expect(existsSync(join(DIST, 'index.html'))).toBe(true);
  const { server, url } = await serveDist();
  try {
    const errors = watchConsole(page);
    const failed: string[] = [];
    page.on('requestfailed', (r) => failed.push(r.url()));
    page.on('response', (r) => {
      if (r.status() >= 400) failed.push(`${r.status()} ${r.url()}`);
    });
    await page.goto(url);
    expect(await page.evaluate(() => crossOriginIsolated)).toBe(false);
    await startRun(page, { population: 4, elitism: 1, generations: 1, episodeSeconds: 1, workers: 1, speed: 'Max' });
    await waitIdle(page);
    await expect(page.getByTestId('generation')).toHaveText('1');
    expect(failed).toEqual([]);
    expect(errors).toEqual([]);
  } finally {
    server.close();
  }
});
