/**
 * Run files that pass the schema but contradict their own log: each tampering is found and
 * named (consistencyProblems), and the CLI's loader refuses it in one line with exit 2 before
 * anything runs. Consistent runs of every strategy and stop rule pass, so the checks cannot be
 * satisfied by refusing everything: examples/walker.json (real physics) and runs driven by the
 * deterministic fake evaluator (GA, islands, CMA-ES, a target stop, a run split by an abort).
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { consistencyProblems } from '../src/core/runfile/consistency.ts';
import { newRunFile, parseRunFile, serializeRunFile, type RunFile } from '../src/core/runfile/index.ts';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { runEvolution } from '../src/core/search/driver.ts';
import { generationStats } from '../src/core/search/stats.ts';
import type { GenerationRecord } from '../src/core/search/types.ts';
import { cli, ROOT, tempDir } from './cli-helper.ts';
import { fakeEvaluator } from './fixtures/ga-fake.ts';

const WALKER = join(ROOT, 'examples/walker.json');
const walkerText = readFileSync(WALKER, 'utf8');
const walker = (): RunFile => parseRunFile(walkerText, WALKER);
const meta = { engine: 'test-engine', createdAt: '2024-01-01T00:00:00.000Z' };
const dir = tempDir();

async function fakeRun(ga: object, seed = 7): Promise<RunFile> {
  const config = resolveRunConfig({ task: { episodeSeconds: 1 }, ga: { population: 8, generations: 6, ...ga } });
  return runEvolution({ run: newRunFile(config, seed, meta), evaluate: fakeEvaluator() });
}

/** The record's stats made consistent again after its fitness values were edited. */
function restat(rec: GenerationRecord): void {
  rec.stats = generationStats(
    rec.fitness,
    (i) => Object.fromEntries(Object.entries(rec.terms).map(([n, v]) => [n, v[i]])) as never,
  );
}

/** A copy through the file format, so every check sees exactly what a loader would. */
function reload(run: RunFile): RunFile {
  return parseRunFile(serializeRunFile(run), 'test');
}

function problemsOf(edit: (run: RunFile) => void, base: () => RunFile = walker): string[] {
  const run = base();
  edit(run);
  return consistencyProblems(reload(run));
}

describe('consistent runs pass', () => {
  it('examples/walker.json (a real run: GA, target stop)', () => {
    expect(consistencyProblems(walker())).toEqual([]);
  });

  it('fake-evaluated runs: GA, 2 islands, CMA-ES, a target stop, stagnation, and a run aborted and resumed', async () => {
    const runs = [
      await fakeRun({ elitism: 2 }),
      await fakeRun({ elitism: 2, islands: { count: 2, migrateEvery: 1, migrants: 1 } }),
      await fakeRun({ strategy: 'cma-es', elitism: 0 }),
      await fakeRun({ elitism: 1, generations: 40, stop: { targetFitness: 0.52, stagnation: null } }),
      await fakeRun({ elitism: 1, generations: 40, stop: { targetFitness: null, stagnation: 2 } }),
    ];
    expect(runs.map((r) => r.stopReason)).toEqual([
      'generations',
      'generations',
      'generations',
      'target',
      'stagnation',
    ]);
    const ctl = new AbortController();
    const config = resolveRunConfig({ task: { episodeSeconds: 1 }, ga: { population: 8, generations: 6, elitism: 2 } });
    const part = newRunFile(config, 11, meta);
    await runEvolution({
      run: part,
      evaluate: fakeEvaluator(),
      signal: ctl.signal,
      onGeneration: (rec) => {
        if (rec.index === 2) ctl.abort();
      },
    }).catch(() => {});
    expect(part.status).toBe('stopped');
    runs.push(reload(part));
    const resumed = reload(part);
    await runEvolution({ run: resumed, evaluate: fakeEvaluator() });
    runs.push(resumed);
    for (const r of runs) expect(consistencyProblems(reload(r))).toEqual([]);
  });
});

describe('each inconsistency is found and its field named', () => {
  it('an elite whose result differs from its source (fitness, terms and stats kept consistent with each other)', async () => {
    const base = await fakeRun({ elitism: 2 });
    const p = problemsOf(
      (run) => {
        const rec = run.generations[3];
        rec.fitness[0] = rec.fitness[0] / 2;
        rec.terms.reach[0] = rec.fitness[0];
        restat(rec);
      },
      () => structuredClone(base),
    );
    expect(p[0]).toMatch(
      /^generations\[3\]\.fitness\[0\]: elite 0 is an unchanged copy .* differs from its source's \(fitness /,
    );
  });

  it("an elite's stateHash", () => {
    expect(
      problemsOf((run) => {
        run.generations[5].stateHash[1] = '0123456789abcdef';
      })[0],
    ).toMatch(/^generations\[5\]\.fitness\[1\]: elite 1 .*\(stateHash\)/);
  });

  it("best[0].genome swapped with best[1]'s", () => {
    expect(
      problemsOf((run) => {
        [run.best[0].genome, run.best[1].genome] = [run.best[1].genome, run.best[0].genome];
      }),
    ).toEqual(['best[0].genome: differs from the genome the log rebuilds for generation 40, candidate 7']);
  });

  it('a best list that is not the best, has a duplicate, or is empty', () => {
    expect(
      problemsOf((run) => {
        run.best.splice(0, 1);
      })[0],
    ).toMatch(/^best: not the run's best distinct genomes: the log gives \[generation 40 candidate 7 /);
    expect(
      problemsOf((run) => {
        run.best[2] = { ...run.best[1] };
      })[0],
    ).toMatch(/^best: not the run's best distinct genomes/);
    expect(
      problemsOf((run) => {
        run.best = [];
      }),
    ).toContain('best: empty, but 41 generations are recorded');
  });

  it('stats contradicting fitness', () => {
    expect(
      problemsOf((run) => {
        run.generations[7].stats.mean += 0.01;
      })[0],
    ).toMatch(/^generations\[7\]\.stats\.mean: .* does not agree with the generation's fitness values/);
    expect(
      problemsOf((run) => {
        run.generations[7].stats.bestIndex = (run.generations[7].stats.bestIndex + 1) % 32;
      })[0],
    ).toMatch(/^generations\[7\]\.stats\.bestIndex/);
  });

  it('terms not matching fitness', () => {
    expect(
      problemsOf((run) => {
        run.generations[9].terms.gaitWalk[4] += 0.125;
      })[0],
    ).toMatch(/^generations\[9\]\.terms: candidate 4's terms give fitness/);
  });

  it('complete with too few generations; running with a stop reason; complete with a reason the log does not give', () => {
    expect(
      problemsOf((run) => {
        run.config.ga.stop.targetFitness = null;
        run.stopReason = 'generations';
      })[0],
    ).toBe('status: "complete" (stop: generations) with 41 of 200 generations recorded');
    expect(
      problemsOf((run) => {
        run.status = 'running';
      }),
    ).toContain('stopReason: "target", but a running run has none (status "running")');
    expect(
      problemsOf((run) => {
        run.status = 'running';
        run.stopReason = null;
      }),
    ).toContain(
      'status: "running", but the recorded fitness values meet the stop criterion (target): the run is complete',
    );
    expect(
      problemsOf((run) => {
        run.stopReason = 'stagnation';
      }),
    ).toContain('stopReason: the file says "stagnation", the recorded fitness values give "target"');
  });

  it('evaluated and reused swapped', () => {
    expect(
      problemsOf((run) => {
        const g = run.generations[2];
        [g.evaluated, g.reused] = [g.reused, g.evaluated];
      })[0],
    ).toBe(
      'generations[2].reused: 28, but the generation has 4 elites (reused, not simulated) and 28 simulated (evaluated 4)',
    );
  });

  it('a tampered bestGait of a generation whose best is an elite', () => {
    expect(
      problemsOf((run) => {
        run.generations[1].bestGait!.steps += 1;
      }),
    ).toContain(
      "generations[1].bestGait: the best candidate is an elite, and its gait report differs from its source's",
    );
  });
});

describe('the CLI refuses an inconsistent file in one line, exit 2', () => {
  function tampered(name: string, edit: (x: Record<string, any>) => void): string {
    const x = JSON.parse(walkerText);
    edit(x);
    const file = join(dir, name);
    writeFileSync(file, JSON.stringify(x));
    return file;
  }

  it('--replay of swapped best genomes, --resume of an edited elite', async () => {
    const swapped = tampered('swapped.json', (x) => {
      [x.best[0].genome, x.best[1].genome] = [x.best[1].genome, x.best[0].genome];
    });
    const r = await cli('--replay', swapped, '--generation', '40', '--candidate', '7');
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr).toBe(
      `error: --replay ${swapped}: best[0].genome: differs from the genome the log rebuilds for generation 40, candidate 7\n`,
    );
    const elite = tampered('elite.json', (x) => {
      x.generations[5].stateHash[1] = '0123456789abcdef';
      x.config.ga.generations = 200;
    });
    const s = await cli('--resume', elite);
    expect(s.code).toBe(2);
    expect(s.stderr).toMatch(
      new RegExp(`^error: --resume ${elite}: generations\\[5\\]\\.fitness\\[1\\]: elite 1 [^\\n]*\\n$`),
    );
  });

  it("--replay of a generation's best whose recorded bestGait was edited: MISMATCH naming the gait report, exit 1", async () => {
    const file = tampered('gait.json', (x) => {
      x.generations[40].bestGait.distance += 1;
    });
    const r = await cli('--replay', file, '--generation', '40', '--candidate', '7');
    expect(r.stdout).toMatch(
      /^MISMATCH: gait report \(generations\[40\]\.bestGait: distance recorded [\d.]+, recomputed [\d.]+\)$/m,
    );
    expect(r.code).toBe(1);
  });

  it('--resume of a run made by another app version is refused, naming the app field', async () => {
    const other = tampered('other-version.json', (x) => {
      x.app.version = '0.0.9';
      x.status = 'stopped';
      x.stopReason = 'aborted';
      x.config.ga.stop.targetFitness = null;
      x.config.ga.generations = 200;
    });
    const r = await cli('--resume', other);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(
      /^error: --resume .*other-version\.json: app: the run was made by ragdoll-ga 0\.0\.9, this is ragdoll-ga \S+; results of two versions must not mix/,
    );
  });
});
