import { spawnSync } from 'node:child_process';
import { defineConfig } from '@playwright/test';

/**
 * End-to-end tests against the production build (what users get), served by `vite preview`.
 * Browsers come from the system (Playwright cannot download its own here): Chromium from
 * CHROMIUM_PATH or /usr/bin/chromium. WebGL 2 runs on SwiftShader (software) in headless mode.
 * One worker: the machines running this have two cores, and the page itself starts simulation
 * workers.
 */
/**
 * The preview server's port: E2E_PORT, or one the OS reports free right now (asked of a child
 * process, because the config must be read synchronously). A fixed port collides with other
 * runs on a shared machine. It goes into the environment so Playwright's worker processes,
 * which load this file again, use the same one; --strictPort makes a port taken in between fail
 * loudly instead of serving elsewhere.
 */
function freePort(): number {
  const r = spawnSync(
    process.execPath,
    [
      '-e',
      "const s = require('node:net').createServer().listen(0, '127.0.0.1', () => { process.stdout.write(String(s.address().port)); s.close(); })",
    ],
    { encoding: 'utf8' },
  );
  const port = Number(r.stdout);
  if (r.status !== 0 || !Number.isInteger(port) || port <= 0)
    throw new Error(`could not find a free port for the e2e server (set E2E_PORT): ${r.stderr || r.stdout}`);
  return port;
}
process.env.E2E_PORT ||= String(freePort());
const PORT = Number(process.env.E2E_PORT);
if (!Number.isInteger(PORT) || PORT <= 0 || PORT > 65535)
  throw new Error(`E2E_PORT must be a port number (1-65535), got "${process.env.E2E_PORT}"`);
const CHROMIUM = process.env.CHROMIUM_PATH || '/usr/bin/chromium';

export default defineConfig({
  testDir: 'e2e',
  testMatch: '**/*.spec.ts',
  outputDir: 'test-results',
  timeout: 90_000,
  expect: { timeout: 30_000 },
  retries: 0,
  workers: 1,
  fullyParallel: false,
  reporter: [['list']],
  use: {
    baseURL: `http://127.0.0.1:${PORT}/`,
    headless: true,
    browserName: 'chromium',
    viewport: { width: 1280, height: 800 },
    trace: 'off',
    screenshot: 'only-on-failure',
    launchOptions: {
      executablePath: CHROMIUM,
      args: [
        '--no-sandbox',
        '--use-angle=swiftshader',
        '--enable-unsafe-swiftshader',
        '--disable-background-networking',
        '--disable-component-update',
        '--disable-sync',
        '--no-first-run',
      ],
    },
  },
  webServer: {
    command: `npm run build && npx vite preview --port ${PORT} --strictPort --host 127.0.0.1`,
    url: `http://127.0.0.1:${PORT}/`,
    reuseExistingServer: false,
    timeout: 180_000,
    stdout: 'ignore',
    stderr: 'pipe',
  },
});
