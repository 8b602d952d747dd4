/**
 * Bad usage and bad input: exit code 2, a message naming the flag or field, and no input file
 * touched (same bytes afterwards, no .tmp left beside it).
 */
import { existsSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { defaultGaConfig } from '../src/core/search/config.ts';
import { defaultTask } from '../src/core/task.ts';
import { RUN_VERSION } from '../src/core/runfile/index.ts';
import { cli, tempDir, TINY } from './cli-helper.ts';

const dir = tempDir();
const good = join(dir, 'good.json');
let goodText: string;

/** Writes `text` to a fresh file, runs the CLI on it, and checks the file kept its bytes. */
async function onFile(name: string, text: string, args: (f: string) => string[]) {
  const file = join(dir, name);
  writeFileSync(file, text);
  const before = readFileSync(file);
  const r = await cli(...args(file));
  expect(readFileSync(file).equals(before)).toBe(true);
  expect(readdirSync(dirname(file)).filter((f) => f.endsWith('.tmp'))).toEqual([]);
  return r;
}

const resume = (f: string) => ['--resume', f, '--generations', '3'];
const replay = (f: string) => ['--replay', f, '--generation', '0', '--candidate', '0'];

describe('headless CLI errors', () => {
  beforeAll(async () => {
    const r = await cli(...TINY, '--generations', '1', '--workers', '1', '--out', good, '--quiet');
    expect(r.code).toBe(0);
    goodText = readFileSync(good, 'utf8');
  });

  it('an unknown flag exits 2 naming it', async () => {
    const r = await cli('--popsize', '4');
    expect(r.code).toBe(2);
    expect(r.stderr).toContain('error: unknown flag --popsize (see --help)');
  });

  it('a negative population exits 2 naming the flag and the field', async () => {
    for (const args of [['--population', '-3'], ['--population=-3']]) {
      const r = await cli(...args, '--out', join(dir, 'never.json'));
      expect(r.code).toBe(2);
      expect(r.stderr).toMatch(/error: --population: ga\.population: .*2/);
      expect(existsSync(join(dir, 'never.json'))).toBe(false);
    }
  });

  it('a value that is not a number, a missing value and a bad preset exit 2 naming the flag', async () => {
    expect((await cli('--sigma', 'big')).stderr).toContain('error: --sigma: expected a number, got "big"');
    expect((await cli('--out')).stderr).toContain('error: --out needs a value');
    const preset = await cli('--task', 'fly');
    expect(preset.code).toBe(2);
    expect(preset.stderr).toMatch(/error: --task: task\.preset: unknown preset "fly"/);
  });

  it('--config values are validated and named; flags override them', async () => {
    const cfg = join(dir, 'cfg.json');
    writeFileSync(cfg, JSON.stringify({ ga: { population: 1 } }));
    const bad = await cli('--config', cfg);
    expect(bad.code).toBe(2);
    expect(bad.stderr).toContain(`error: --config ${cfg}: ga.population:`);
    const out = join(dir, 'from-config.json');
    const ok = await cli('--config', cfg, ...TINY, '--generations', '1', '--workers', '1', '--out', out);
    expect(ok.code).toBe(0);
    expect(JSON.parse(readFileSync(out, 'utf8')).config.ga.population).toBe(4);
    writeFileSync(cfg, '{"ga": ');
    expect((await cli('--config', cfg)).stderr).toContain(`error: --config ${cfg}: not valid JSON`);
  });

  it('--out refuses to overwrite an existing file', async () => {
    const before = readFileSync(good);
    const r = await cli(...TINY, '--generations', '1', '--out', good);
    expect(r.code).toBe(2);
    expect(r.stderr).toContain(`error: --out ${good}: the file already exists`);
    expect(readFileSync(good).equals(before)).toBe(true);
  });

  for (const [name, args] of [
    ['--resume', resume],
    ['--replay', replay],
  ] as const) {
    it(`${name}: corrupt JSON exits 2 naming the file, which is left as it was`, async () => {
      const r = await onFile(`corrupt${name}.json`, '{"format": "ragdoll-ga-run", oops}', args);
      expect(r.code).toBe(2);
      expect(r.stderr).toMatch(
        new RegExp(`error: ${name}: .*corrupt${name}\\.json: not valid JSON at line 1 column \\d+`),
      );
    });

    it(`${name}: a truncated run file exits 2 saying so, and is left as it was`, async () => {
      const r = await onFile(`truncated${name}.json`, goodText.slice(0, Math.floor(goodText.length * 0.6)), args);
      expect(r.code).toBe(2);
      expect(r.stderr).toMatch(/truncated/);
    });

    it(`${name}: a schema problem exits 2 naming the field path`, async () => {
      const run = JSON.parse(goodText);
      run.generations[0].fitness[1] = 'high';
      const r = await onFile(`schema${name}.json`, JSON.stringify(run), args);
      expect(r.code).toBe(2);
      expect(r.stderr).toMatch(/generations\[0\]\.fitness\[1\]/);
    });

    it(`${name}: a file from a newer format version is refused clearly`, async () => {
      const run = JSON.parse(goodText);
      run.version = RUN_VERSION + 1;
      const r = await onFile(`newer${name}.json`, JSON.stringify(run), args);
      expect(r.code).toBe(2);
      expect(r.stderr).toContain(`version ${RUN_VERSION + 1} is newer`);
    });

    it(`${name}: a missing file exits 2 naming it`, async () => {
      const r = await cli(...args(join(dir, 'missing.json')));
      expect(r.code).toBe(2);
      expect(r.stderr).toContain(`error: ${name} ${join(dir, 'missing.json')}: cannot read the file (ENOENT)`);
    });
  }

  it('--resume refuses a log whose genomes do not rebuild (wrong seed), leaving the file as it was', async () => {
    const run = JSON.parse(goodText);
    run.seed += 1;
    const r = await onFile('wrong-seed.json', JSON.stringify(run), resume);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/generations\[0\].*genomeHash|rebuilt genomes hash/);
  });

  it('--replay out-of-range generation or candidate exits 2 naming the flag', async () => {
    const g = await cli('--replay', good, '--generation', '5', '--candidate', '0');
    expect(g.code).toBe(2);
    expect(g.stderr).toContain('error: --generation 5:');
    expect(g.stderr).toContain('generation 5 does not exist: this run has generations 0 to 0');
    const c = await cli('--replay', good, '--generation', '0', '--candidate', '4');
    expect(c.code).toBe(2);
    expect(c.stderr).toContain('error: --candidate 4: candidate 4 does not exist: generation 0 has candidates 0 to 3');
    const missing = await cli('--replay', good, '--generation', '0');
    expect(missing.code).toBe(2);
    expect(missing.stderr).toContain('error: --replay needs --candidate');
    expect(readFileSync(good, 'utf8')).toBe(goodText);
  });

  it('flags that do not apply to --resume are refused', async () => {
    const r = await cli('--resume', good, '--population', '8');
    expect(r.code).toBe(2);
    expect(r.stderr).toContain('error: --population cannot be used with --resume');
    expect(readFileSync(good, 'utf8')).toBe(goodText);
  });

  it('--help lists every flag with its default taken from the core', async () => {
    const r = await cli('--help');
    expect(r.code).toBe(0);
    const line = (flag: string) =>
      r.stdout.split('\n').find((l) => l.trimStart().startsWith(`--${flag} `) || l.trim() === `--${flag}`) ?? '';
    const ga = defaultGaConfig(),
      task = defaultTask();
    expect(line('population')).toContain(`(default: ${ga.population})`);
    expect(line('generations')).toContain(`(default: ${ga.generations})`);
    expect(line('mutation-rate')).toContain(`(default: ${ga.mutation.rate})`);
    expect(line('episode-seconds')).toContain(`(default: ${task.episodeSeconds})`);
    expect(line('task')).toContain(`(default: ${task.preset})`);
    for (const f of [
      'encoding',
      'seed',
      'workers',
      'out',
      'config',
      'elitism',
      'selection',
      'tournament-size',
      'crossover',
      'crossover-rate',
      'mutation',
      'sigma',
      'target-fitness',
      'stagnation',
      'quiet',
      'resume',
      'replay',
      'generation',
      'candidate',
    ]) {
      expect(line(f)).toMatch(/\(default: /);
    }
  });

  it('no stray temp files were left in the test directory', () => {
    expect(readdirSync(dir).filter((f) => f.endsWith('.tmp'))).toEqual([]);
  });
});
