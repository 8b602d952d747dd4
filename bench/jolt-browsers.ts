/**
 * The Jolt lab's determinism across JS engines: bench/jolt-episode.ts bundled once (esbuild) and
 * run in Node, headless Chromium (Playwright) and Firefox ESR (puppeteer-core over WebDriver
 * BiDi), each on the page's main thread and in a module worker, from a static server on
 * 127.0.0.1; the final-state hashes must agree bit for bit.
 *
 *   npx tsx bench/jolt-browsers.ts [--seconds 10] [--seeds 1,2,3]
 */
import { createServer } from 'node:http';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { AddressInfo } from 'node:net';
import { build } from 'esbuild';
import { chromium } from '@playwright/test';
import puppeteer from 'puppeteer-core';
import { SOLVERS, joltHashes } from './jolt-episode.ts';

const argOf = (name: string, dflt: string): string => {
  const i = process.argv.indexOf(`--${name}`);
  return i < 0 ? dflt : process.argv[i + 1];
};
const seconds = Number(argOf('seconds', '10'));
const seeds = argOf('seeds', '1,2,3').split(',').map(Number);
if (!(seconds > 0) || seeds.some((s) => !Number.isInteger(s))) throw new Error('bench/jolt-browsers.ts: --seconds needs a positive number and --seeds integers separated by commas');

const dir = mkdtempSync(join(tmpdir(), 'jolt-browsers-'));
await build({ entryPoints: [new URL('./jolt-episode.ts', import.meta.url).pathname], bundle: true, format: 'esm', platform: 'browser', outfile: join(dir, 'episode.js'), logLevel: 'error' });
writeFileSync(join(dir, 'index.html'), '<!doctype html><title>jolt</title>');
writeFileSync(join(dir, 'worker.js'), "import { joltHashes } from '/episode.js';\nonmessage = async (e) => postMessage(await joltHashes(e.data.seeds, e.data.seconds));\n");
const server = createServer((req, res) => {
  const file = req.url === '/episode.js' ? 'episode.js' : req.url === '/worker.js' ? 'worker.js' : 'index.html';
  res.writeHead(200, { 'content-type': file.endsWith('.js') ? 'text/javascript' : 'text/html' });
  res.end(readFileSync(join(dir, file)));
});
await new Promise<void>((ok) => server.listen(0, '127.0.0.1', ok));
const base = `http://127.0.0.1:${(server.address() as AddressInfo).port}/`;
const inPage = `import('/episode.js').then((m) => m.joltHashes(${JSON.stringify(seeds)}, ${seconds}))`;
// The same in a module worker: the answer is the worker's message.
const inWorker = `new Promise((ok, fail) => { const w = new Worker('/worker.js', { type: 'module' }); w.onmessage = (e) => { ok(e.data); w.terminate(); }; w.onerror = (e) => fail(new Error(e.message || 'worker error')); w.postMessage({ seeds: ${JSON.stringify(seeds)}, seconds: ${seconds} }); })`;

try {
  const results: Array<[string, string[][]]> = [['Node ' + process.version, await joltHashes(seeds, seconds)]];
  const cr = await chromium.launch({ executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium', args: ['--no-sandbox'] });
  try {
    const page = await cr.newPage();
    await page.goto(base);
    results.push([`Chromium ${cr.version()}`, await page.evaluate(inPage) as string[][]]);
    results.push([`Chromium worker`, await page.evaluate(inWorker) as string[][]]);
  } finally { await cr.close(); }
  const ff = await puppeteer.launch({ browser: 'firefox', executablePath: process.env.FIREFOX_PATH || '/usr/bin/firefox-esr', headless: true, protocol: 'webDriverBiDi' });
  try {
    const page = await ff.newPage();
    await page.goto(base);
    results.push([`Firefox ${await ff.version()}`, await page.evaluate(inPage) as string[][]]);
    results.push([`Firefox worker`, await page.evaluate(inWorker) as string[][]]);
  } finally { await ff.close(); }

  console.log(`Jolt SIMD det final-state hashes, ${seconds} s episodes, seeds ${seeds.join(', ')}:`);
  let same = true;
  SOLVERS.forEach(([label], k) => {
    console.log(`  ${label}`);
    for (const [where, h] of results) {
      const ok = h[k].every((x, i) => x === results[0][1][k][i]);
      same &&= ok;
      console.log(`    ${where.padEnd(28)} ${h[k].join(' ')}  ${ok ? 'same as Node' : 'DIFFERS'}`);
    }
  });
  console.log(same ? 'bit-identical in every engine' : 'NOT bit-identical');
  if (!same) process.exitCode = 1;
} finally {
  server.close();
}
