/**
 * A `?run=` server that never stalls but never finishes (a byte every little while) is given up
 * on after the overall limit, with a message saying so; before the fix only a total silence
 * (the stall check) ended an import. Real fetch against a real local HTTP server.
 */
import { createServer, type Server } from 'node:http';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { fetchRunText, ImportError } from '../src/app/runs/import-run.ts';

let server: Server;
let url = '';

beforeAll(async () => {
  server = createServer((_req, res) => {
    res.writeHead(200, { 'content-type': 'application/json' });
    res.write('{');
    // A byte every 100 ms, forever: the stall check (nothing for 500 ms) never fires.
    const drip = setInterval(() => res.write(' '), 100);
    res.on('close', () => clearInterval(drip));
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  url = `http://127.0.0.1:${(server.address() as { port: number }).port}/slow.json`;
});

afterAll(async () => {
  server.closeAllConnections();
  await new Promise<void>((resolve) => server.close(() => resolve()));
});

describe('?run= fetch limits', () => {
  it('a server dripping bytes is given up on after the overall limit, by name', async () => {
    const p = fetchRunText(url, fetch, undefined, 500, 1500);
    await expect(p).rejects.toThrow(ImportError);
    await expect(p).rejects.toThrow(
      `${url} was still arriving after 2 s (the server sends it very slowly), so the import was cancelled. Try again, or download the file and open it here.`,
    );
  });

  it('a whole file within the limits still arrives', async () => {
    const quick = createServer((_req, res) => res.end('{"ok":true}'));
    await new Promise<void>((resolve) => quick.listen(0, '127.0.0.1', resolve));
    const port = (quick.address() as { port: number }).port;
    expect(await fetchRunText(`http://127.0.0.1:${port}/r.json`, fetch, undefined, 500, 1500)).toBe('{"ok":true}');
    quick.closeAllConnections();
    await new Promise<void>((resolve) => quick.close(() => resolve()));
  });
});
