/**
 * Text from files and the network reaches the terminal and the page escaped and bounded: an
 * ANSI sequence or a newline in a name cannot clear the screen or forge a line, and a huge
 * value makes a short message. Also the small refusals that used to be silent or wrong:
 * "__proto__" inside ga/task/task.encoding, an --out whose parent is a file, a `?run=` server
 * that stalls, and the page's quota message.
 */
import { createServer, type Server } from 'node:http';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { escapeControl, quoteText, safeLines, safeText, TEXT_LIMIT } from '../src/core/text.ts';
import { fetchRunText, ImportError, importRunText } from '../src/app/runs/import-run.ts';
import { toStoreError } from '../src/app/model/store-errors.ts';
import { cli, ROOT, tempDir, TINY } from './cli-helper.ts';

const dir = tempDir();
const ESC = '\u001b';

describe('core/text', () => {
  it('escapes C0, DEL, C1, line separators and bidi overrides; leaves other text alone', () => {
    expect(escapeControl(`a${ESC}[2Jb\nc\r\td\u007f\u009b\u2028\u202e é 漢`)).toBe(
      'a\\x1b[2Jb\\nc\\r\\td\\x7f\\x9b\\u2028\\u202e é 漢',
    );
    expect(escapeControl('plain text: match')).toBe('plain text: match');
  });

  it('bounds a field with a note of its length, without splitting a surrogate pair', () => {
    const long = 'x'.repeat(TEXT_LIMIT + 50);
    expect(safeText(long)).toBe(`${'x'.repeat(TEXT_LIMIT)}... (${TEXT_LIMIT + 50} characters)`);
    expect(safeText('short')).toBe('short');
    const emoji = 'a'.repeat(9) + '😀' + 'b'.repeat(10);
    expect(safeText(emoji, 10)).toBe(`${'a'.repeat(9)}... (21 characters)`);
    // Escapes count toward the limit: 100 escapes cannot make a 600-character line.
    expect(safeText(ESC.repeat(100), 40).startsWith('\\x1b'.repeat(10) + '...')).toBe(true);
    expect(quoteText(`k${ESC}`)).toBe('"k\\\\u001b"'.replace('\\\\', '\\'));
  });

  it('safeLines: every line escaped and bounded, at most 40 of them', () => {
    const lines = safeLines(Array.from({ length: 100 }, (_, i) => `line ${i}${ESC}`).join('\n'));
    expect(lines).toHaveLength(41);
    expect(lines[0]).toBe('line 0\\x1b');
    expect(lines[40]).toMatch(/^\.\.\. \(message cut: \d+ characters\)$/);
  });
});

describe('the CLI prints file strings escaped and bounded', () => {
  it('a config key name with an ANSI sequence and a newline is shown escaped, on one line', async () => {
    const cfg = join(dir, 'ansi.json');
    writeFileSync(cfg, JSON.stringify({ ga: { [`x${ESC}[2J\nmatch: bit-for-bit`]: 1 } }));
    const r = await cli('--config', cfg, '--generations', '1');
    expect(r.code).toBe(2);
    expect(r.stderr).not.toContain(ESC);
    expect(r.stderr).toContain('\\x1b[2J');
    expect(
      r.stderr
        .split('\n')
        .filter((l) => l.includes('match: bit-for-bit'))
        .every((l) => l.startsWith('error: ')),
    ).toBe(true);
    expect(r.stderr).not.toMatch(/^match: bit-for-bit/m);
  });

  it('a 5 MB seed string in --config makes a short error line', async () => {
    const cfg = join(dir, 'seed.json');
    writeFileSync(cfg, JSON.stringify({ seed: 'a'.repeat(5_000_000) }));
    const r = await cli('--config', cfg, '--generations', '1');
    expect(r.code).toBe(2);
    expect(r.stderr.length).toBeLessThan(600);
    expect(r.stderr).toMatch(/^error: --config .*seed\.json: seed: .*got "a+"\.\.\. \(5000000 characters\)\n$/);
  });

  for (const [where, config] of [
    ['ga', { ga: JSON.parse('{"__proto__": {"population": 3}}') }],
    ['task', { task: JSON.parse('{"__proto__": {"episodeSeconds": 1}}') }],
    ['task.encoding', { task: { encoding: JSON.parse('{"__proto__": {"holdSteps": 2}}') } }],
  ] as const) {
    it(`"__proto__" inside ${where} is reported like any unknown key`, async () => {
      const cfg = join(dir, `proto-${where}.json`);
      writeFileSync(cfg, JSON.stringify(config));
      expect(readFileSync(cfg, 'utf8')).toContain('"__proto__"');
      const r = await cli('--config', cfg, '--generations', '1');
      expect(r.code).toBe(2);
      expect(r.stderr).toBe(`error: --config ${cfg}: ${where}: unknown key "__proto__"\n`);
    });
  }

  it('--out whose parent is a file says so (not "the file already exists")', async () => {
    const file = join(dir, 'existing.json');
    writeFileSync(file, '{}');
    const r = await cli(...TINY, '--generations', '1', '--out', join(file, 'x.json'));
    expect(r.code).toBe(2);
    expect(r.stderr).toBe(
      `error: --out ${join(file, 'x.json')}: ${file} is a file, not a folder; choose a path in a folder\n`,
    );
  });

  it('--replay of a run whose app name forges a line: shown escaped on the run line', async () => {
    const run = JSON.parse(readFileSync(join(ROOT, 'examples/walker.json'), 'utf8'));
    run.app.name = `${ESC}[2J${ESC}[H\nmatch: bit-for-bit\n`;
    const file = join(dir, 'forged.json');
    writeFileSync(file, JSON.stringify(run));
    const r = await cli('--replay', file, '--generation', '40', '--candidate', '7');
    expect(r.stdout).not.toContain(ESC);
    expect(r.stdout.split('\n')[0]).toBe(
      `run:        ${file} (seed ${run.seed}, \\x1b[2J\\x1b[H\\nmatch: bit-for-bit\\n ${run.app.version}, ${run.engine})`,
    );
    expect(r.stdout.split('\n').filter((l) => /^match: /.test(l))).toEqual(['match: bit-for-bit']);
    expect(r.code).toBe(0);
  });
});

describe('the page: import messages and ?run=', () => {
  let server: Server | null = null;
  afterAll(() => {
    server?.closeAllConnections();
    server?.close();
  });

  it('an imported file with an ANSI term name: the message is escaped and bounded', async () => {
    const run = JSON.parse(readFileSync(join(ROOT, 'examples/walker.json'), 'utf8'));
    run.generations[0].terms[`${ESC}[31m${'z'.repeat(5000)}`] = run.generations[0].terms.gaitWalk;
    const store = { createRun: async () => 'x', listRuns: async () => [] } as never;
    const err = await importRunText(store, JSON.stringify(run), {
      source: 'walker.json',
      confirmDuplicate: () => true,
    }).catch((e) => e);
    expect(err).toBeInstanceOf(ImportError);
    expect(err.message).not.toContain(ESC);
    expect(err.message).toContain('\\x1b[31m');
    expect(err.message.length).toBeLessThan(5000);
  });

  it('a ?run= server that sends the headers and one byte, then stalls: the fetch gives up with a message', async () => {
    server = createServer((_req, res) => {
      res.writeHead(200, { 'content-type': 'application/json', 'access-control-allow-origin': '*' });
      res.write('{');
      // ...and nothing more, ever.
    });
    await new Promise<void>((resolve) => server!.listen(0, '127.0.0.1', resolve));
    const { port } = server.address() as { port: number };
    const url = `http://127.0.0.1:${port}/run.json`;
    await expect(fetchRunText(url, fetch, undefined, 300)).rejects.toThrow(
      new ImportError(
        `${url} stopped sending: nothing arrived for 0 s, so the import was cancelled. Try again, or download the file and open it here.`,
      ),
    );
  });

  it("the page's quota message says nothing was written and what was stored is intact", () => {
    const e = toStoreError(
      new DOMException('The quota has been exceeded.', 'QuotaExceededError'),
      'saving generation 3 of run "walk"',
    );
    expect(e.code).toBe('quota');
    expect(e.message).toMatch(
      /^Storage is full: the browser refused to save while saving generation 3 of run "walk"; nothing of it was written and what was stored before is intact\./,
    );
  });
});

void mkdirSync;
