/**
 * Which results the farm re-simulates before a generation is returned (trust.ts keptResults):
 * the results that become the next generation's elites, and those that enter the run's best
 * list; nothing else (every extra check is simulation time). Pure: a run made by the driver.
 */
import { describe, expect, it } from 'vitest';
import { keptResults } from '../src/farm/trust.ts';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { newRunFile, type RunFile } from '../src/core/runfile/index.ts';

function runOf(population: number, elitism: number, islands = 1): RunFile {
  const config = resolveRunConfig({
    task: { preset: 'reach', episodeSeconds: 1, encoding: { name: 'torque' } },
    ga: { population, generations: 5, elitism, islands: { count: islands, migrateEvery: 5, migrants: 1 } },
  });
  return newRunFile(config, 1, { engine: 'x', createdAt: '2026-01-01T00:00:00.000Z' });
}

/** A recorded generation with these fitness values (only what keptResults reads). */
function withGeneration(run: RunFile, fitness: number[]): RunFile {
  run.generations.push({ fitness } as RunFile['generations'][number]);
  return run;
}

describe('kept results', () => {
  it('generation 0: the best `elitism` and the best list (3) are kept, nothing else', () => {
    const run = runOf(8, 2);
    expect(keptResults(run, 0, [0.1, 0.5, 0.2, 0.9, 0.0, 0.3, 0.8, 0.05])).toEqual([1, 3, 6]);
    // Ties go to the lower position, as the driver sorts.
    expect(keptResults(run, 0, [0.5, 0.5, 0.5, 0.5, 0, 0, 0, 0])).toEqual([0, 1, 2]);
  });

  it('later: a child is kept only if it ranks among the elites (who win ties) or beats the best list', () => {
    const run = withGeneration(runOf(8, 2), [0.6, 0.4, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]);
    run.best = [
      { generation: 0, candidate: 0, fitness: 0.6, genome: '' },
      { generation: 0, candidate: 1, fitness: 0.4, genome: '' },
      { generation: 0, candidate: 2, fitness: 0.1, genome: '' },
    ];
    // Generation 1's elites are 0.6 and 0.4; six children were simulated.
    expect(keptResults(run, 1, [0.1, 0.05, 0.1, 0.0, 0.1, 0.1])).toEqual([]);
    // 0.7 is a new elite and best; 0.4 ties the elite 0.4 and the list's 0.4, which stay; 0.2 is below both.
    expect(keptResults(run, 1, [0.4, 0.05, 0.2, 0.0, 0.1, 0.7])).toEqual([5]);
    // 0.45 displaces the elite 0.4 (and enters the list); 0.2 beats the list's last (0.1) but 0.6, 0.45 and 0.4 are ahead.
    expect(keptResults(run, 1, [0.45, 0.2, 0.0, 0.0, 0.0, 0.0])).toEqual([0]);
    // Three children above the list's last (0.1): only the best of them enters, after 0.6 and 0.4.
    expect(keptResults(run, 1, [0.3, 0.35, 0.32, 0.0, 0.0, 0.0])).toEqual([1]);
  });

  it('islands: each island keeps its own elites (and its migrants), the best list is the run’s', () => {
    const run = runOf(8, 1, 2);
    expect(keptResults(run, 0, [0.1, 0.2, 0.3, 0.4, 0.9, 0.0, 0.0, 0.0])).toEqual([2, 3, 4]);
  });
});
