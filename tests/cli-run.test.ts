/**
 * `npm run headless` end to end in child processes: a tiny run, resume (split run == whole
 * run, whatever the worker count), interrupt with SIGINT then resume, and replay bit for bit.
 */
import { existsSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { parseRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { cli, startCli, tempDir, TINY } from './cli-helper.ts';

const dir = tempDir();
const whole = join(dir, 'whole.json');
let wholeRun: RunFile;

function load(file: string): RunFile {
  return parseRunFile(readFileSync(file, 'utf8'), file);
}

/** What must be identical between two runs of the same config and seed. */
function log(run: RunFile, upTo = run.generations.length) {
  return run.generations
    .slice(0, upTo)
    .map((g) => ({ fitness: g.fitness, stateHash: g.stateHash, genomeHash: g.genomeHash, elite: g.elite }));
}

describe('headless CLI', () => {
  beforeAll(async () => {
    const r = await cli(...TINY, '--generations', '2', '--workers', '2', '--out', whole);
    expect(r.stderr).toMatch(/generation 2\/2/);
    expect(r.code).toBe(0);
    wholeRun = load(whole);
  });

  it('a tiny run writes a complete, valid run file and prints its path', () => {
    expect(wholeRun.status).toBe('complete');
    expect(wholeRun.stopReason).toBe('generations');
    expect(wholeRun.generations.map((g) => g.index)).toEqual([0, 1]);
    expect(wholeRun.generations[1].reused).toBe(1); // default elitism (at most a quarter of the population): elites are not re-simulated
    expect(wholeRun.config.ga.population).toBe(4);
    expect(wholeRun.config.task.episodeSeconds).toBe(1);
    expect(wholeRun.seed).toBe(1234);
    expect(readdirSync(dir).filter((f) => f.endsWith('.tmp'))).toEqual([]);
  });

  it('--resume continues a 1-generation run to exactly the uninterrupted 2-generation run (1 worker vs 2)', async () => {
    const split = join(dir, 'split.json');
    const a = await cli(...TINY, '--generations', '1', '--workers', '1', '--out', split);
    expect(a.code).toBe(0);
    expect(load(split).generations).toHaveLength(1);
    const b = await cli('--resume', split, '--generations', '2', '--workers', '1');
    expect(b.stderr).toMatch(/resuming .*split\.json after generation 1 of 2/);
    expect(b.code).toBe(0);
    const resumed = load(split);
    expect(resumed.status).toBe('complete');
    expect(log(resumed)).toEqual(log(wholeRun));
    expect(resumed.best).toEqual(wholeRun.best);
  });

  it('SIGINT stops cleanly (exit 130, status stopped, file valid) and --resume carries on identically', async () => {
    const file = join(dir, 'interrupted.json');
    const run = startCli([...TINY, '--generations', '200', '--workers', '2', '--out', file]);
    // Interrupt once the first generation is on disk (its progress line comes after the write).
    await new Promise<void>((resolve, reject) => {
      // Give up (instead of polling forever) if the child exits before reaching generation 1.
      run.child.once('exit', (code) =>
        reject(new Error(`the CLI exited with ${code} before generation 1:\n${run.stderrText()}`)),
      );
      const check = () => (/generation 1\//.test(run.stderrText()) ? resolve() : setTimeout(check, 20));
      check();
    });
    run.child.kill('SIGINT');
    const r = await run.done;
    expect(r.code).toBe(130);
    expect(r.stdout).toMatch(/resume: npm run headless -- --resume /);
    const stopped = load(file);
    expect(stopped.status).toBe('stopped');
    expect(stopped.stopReason).toBe('aborted');
    const n = stopped.generations.length;
    expect(n).toBeGreaterThanOrEqual(1);
    expect(n).toBeLessThan(200);

    const more = await cli('--resume', file, '--generations', String(n + 1), '--workers', '1');
    expect(more.code).toBe(0);
    const reference = join(dir, 'reference.json');
    expect((await cli(...TINY, '--generations', String(n + 1), '--workers', '2', '--out', reference)).code).toBe(0);
    expect(log(load(file))).toEqual(log(load(reference)));
  });

  it('--replay rebuilds and re-simulates a bred candidate and an elite bit for bit', async () => {
    for (const candidate of ['3', '0']) {
      const r = await cli('--replay', whole, '--generation', '1', '--candidate', candidate);
      expect(r.stdout).toMatch(/match: bit-for-bit/);
      expect(r.code).toBe(0);
      const g = wholeRun.generations[1];
      expect(r.stdout).toContain(
        `recorded:   fitness ${g.fitness[Number(candidate)]} stateHash ${g.stateHash[Number(candidate)]}`,
      );
      expect(r.stdout).toContain(
        `recomputed: fitness ${g.fitness[Number(candidate)]} stateHash ${g.stateHash[Number(candidate)]}`,
      );
    }
  });

  it('--replay reports MISMATCH with exit 1 when the recorded hash differs', async () => {
    const tampered = join(dir, 'tampered.json');
    const run = JSON.parse(readFileSync(whole, 'utf8'));
    const h: string = run.generations[1].stateHash[3];
    run.generations[1].stateHash[3] = (h[0] === '0' ? '1' : '0') + h.slice(1);
    writeFileSync(tampered, JSON.stringify(run));
    const r = await cli('--replay', tampered, '--generation', '1', '--candidate', '3');
    expect(r.stdout).toMatch(/MISMATCH: trajectory hash differs/);
    expect(r.code).toBe(1);
  });

  it('--resume of a complete run is refused (exit 2) and leaves the file as it was', async () => {
    const before = readFileSync(whole);
    const r = await cli('--resume', whole);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/already complete \(2 of 2 generations, stop: generations\); pass --generations N/);
    expect(readFileSync(whole).equals(before)).toBe(true);
    expect(readdirSync(dirname(whole)).filter((f) => f.endsWith('.tmp'))).toEqual([]);
  });

  it('--strategy cma-es: a run split by --resume equals the whole run, and --replay matches bit for bit', async () => {
    const cmaWhole = join(dir, 'cma-whole.json'),
      cmaSplit = join(dir, 'cma-split.json');
    expect(
      (await cli(...TINY, '--strategy', 'cma-es', '--generations', '2', '--workers', '2', '--out', cmaWhole)).code,
    ).toBe(0);
    expect(
      (await cli(...TINY, '--strategy', 'cma-es', '--generations', '1', '--workers', '1', '--out', cmaSplit)).code,
    ).toBe(0);
    expect((await cli('--resume', cmaSplit, '--generations', '2', '--workers', '1')).code).toBe(0);
    const a = load(cmaWhole),
      b = load(cmaSplit);
    expect(a.config.ga.strategy).toBe('cma-es');
    expect(a.generations.map((g) => g.reused)).toEqual([0, 0]);
    expect(log(b)).toEqual(log(a));
    const r = await cli('--replay', cmaWhole, '--generation', '1', '--candidate', '2');
    expect(r.stdout).toMatch(/match: bit-for-bit/);
    expect(r.code).toBe(0);
  });

  it('--engine: the run names the chosen build, a split run equals the whole run (1 worker vs 2), --replay matches', async () => {
    const DET = '@dimforge/rapier3d-deterministic-compat';
    const jWhole = join(dir, 'det-whole.json'),
      jSplit = join(dir, 'det-split.json');
    expect((await cli(...TINY, '--engine', DET, '--generations', '2', '--workers', '2', '--out', jWhole)).code).toBe(0);
    expect((await cli(...TINY, '--engine', DET, '--generations', '1', '--workers', '1', '--out', jSplit)).code).toBe(0);
    expect((await cli('--resume', jSplit, '--generations', '2', '--workers', '1')).code).toBe(0);
    const a = load(jWhole),
      b = load(jSplit);
    expect(a.engine.startsWith(`${DET}@`)).toBe(true);
    expect(log(b)).toEqual(log(a));
    // Same genomes, other engine: other trajectories.
    expect(a.generations[0].stateHash).not.toEqual(wholeRun.generations[0].stateHash);
    const r = await cli('--replay', jWhole, '--generation', '1', '--candidate', '2');
    expect(r.stdout).toMatch(/match: bit-for-bit/);
    expect(r.code).toBe(0);
  });
});
