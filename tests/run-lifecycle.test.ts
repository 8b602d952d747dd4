/**
 * One run lifecycle for the CLI and the page: the driver hands the run to a RunSink (begin, each
 * generation, end however it ends) and prepareResume decides whether a stored run can go on here.
 */
import { describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/search/config.ts';
import { runEvolution } from '../src/core/search/driver.ts';
import { newRunFile, prepareResume, ResumeError, type RunFile, type RunSink } from '../src/core/runfile/index.ts';
import { fakeEvaluator } from './fixtures/ga-fake.ts';

const meta = { engine: 'test-engine', createdAt: '2024-01-01T00:00:00.000Z' };
const config = (generations: number) =>
  resolveRunConfig({ task: { episodeSeconds: 1 }, ga: { population: 6, generations, elitism: 1 } });

function loggingSink(log: string[], failBegin = false): RunSink {
  return {
    async begin(run) {
      log.push(`begin ${run.generations.length}`);
      if (failBegin) throw new Error('refused');
    },
    async generation(record, run) {
      log.push(`generation ${record.index} ${run.status}`);
    },
    async end(run) {
      log.push(`end ${run.status} ${run.stopReason}`);
    },
  };
}

async function stoppedRun(done: number, of: number): Promise<RunFile> {
  const run = newRunFile(config(done), 3, meta);
  await runEvolution({ run, evaluate: fakeEvaluator([]) });
  return {
    ...run,
    status: 'stopped',
    stopReason: 'aborted',
    config: { ...run.config, ga: { ...run.config.ga, generations: of } },
  };
}

describe('the driver and its RunSink', () => {
  it('begins, hands over every generation before onGeneration, and ends once', async () => {
    const log: string[] = [];
    await runEvolution({
      run: newRunFile(config(2), 1, meta),
      evaluate: fakeEvaluator([]),
      sink: loggingSink(log),
      onGeneration: (r) => {
        log.push(`shown ${r.index}`);
      },
    });
    expect(log).toEqual([
      'begin 0',
      'generation 0 running',
      'shown 0',
      'generation 1 complete',
      'shown 1',
      'end complete generations',
    ]);
  });

  it('ends a failed run too, with how it ended', async () => {
    const log: string[] = [];
    const failing = async () => {
      throw new Error('workers gone');
    };
    await expect(
      runEvolution({ run: newRunFile(config(2), 1, meta), evaluate: failing, sink: loggingSink(log) }),
    ).rejects.toThrow('workers gone');
    expect(log).toEqual(['begin 0', 'end stopped error']);
  });

  it('a sink that refuses to begin stops the run before anything is evolved (and is not ended)', async () => {
    const log: string[] = [],
      evaluated: Float32Array[][] = [];
    await expect(
      runEvolution({
        run: newRunFile(config(2), 1, meta),
        evaluate: fakeEvaluator(evaluated),
        sink: loggingSink(log, true),
      }),
    ).rejects.toThrow('refused');
    expect(log).toEqual(['begin 0']);
    expect(evaluated).toEqual([]);
  });
});

describe('prepareResume', () => {
  it('continues a stopped run of this engine, extended on request, without touching the stored copy', async () => {
    const stored = await stoppedRun(2, 4);
    expect(prepareResume(stored, 'test-engine')).toEqual(stored);
    const longer = prepareResume(stored, 'test-engine', { generations: 6 });
    expect(longer.config.ga.generations).toBe(6);
    expect(stored.config.ga.generations).toBe(4);
  });

  it('refuses, naming the problem: another engine, nothing left to do, fewer generations, a log that does not rebuild', async () => {
    const stored = await stoppedRun(2, 4);
    const problem = (run: RunFile, engine = 'test-engine', generations?: number) => {
      try {
        prepareResume(run, engine, { generations });
        return null;
      } catch (e) {
        expect(e).toBeInstanceOf(ResumeError);
        return [(e as ResumeError).problem, (e as Error).message];
      }
    };
    expect(problem(stored, 'other-engine')).toEqual([
      'engine',
      'the run was made with test-engine, this build has other-engine; its results could not be continued bit for bit',
    ]);
    expect(
      problem({
        ...stored,
        status: 'complete',
        stopReason: 'generations',
        config: { ...stored.config, ga: { ...stored.config.ga, generations: 2 } },
      }),
    ).toEqual(['complete', 'the run is already complete (2 of 2 generations, stop: generations)']);
    expect(problem(stored, 'test-engine', 1)).toEqual(['generations', 'the run already has 2 generations']);
    expect(problem({ ...stored, seed: 4 })?.[0]).toBe('mismatch');
  });
});
