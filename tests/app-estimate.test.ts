// The estimated duration shown under the form (src/app/model/estimate.ts): the episodes a run
// asks for, their simulated time, and the wall time at a measured throughput.
import { describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/search/config.ts';
import {
  candidateSeconds,
  estimateRun,
  estimateText,
  generationEpisodes,
  parseThroughput,
  roughDuration,
  throughputOf,
} from '../src/app/model/estimate.ts';

const small = resolveRunConfig({
  task: { preset: 'walk', episodeSeconds: 4 },
  ga: { population: 10, generations: 3, elitism: 2 },
});

describe('the work a run asks for', () => {
  it('a candidate is its episode and the judging second, per scenario', () => {
    expect(candidateSeconds(small.task)).toBe(4 + 1);
    const robust = resolveRunConfig({ task: { preset: 'robust-walk' } }).task;
    const scenarioSeconds = robust.scenarios!.map((s) => (s.episodeSeconds ?? robust.episodeSeconds) + 1);
    // Two pushed scenarios, uphill, bumps (core/presets.ts).
    expect(scenarioSeconds).toHaveLength(4);
    expect(candidateSeconds(robust)).toBe(scenarioSeconds.reduce((a, b) => a + b, 0));
  });
  it('the GA reuses its elites after the first generation, per island; CMA-ES simulates everyone', () => {
    expect(generationEpisodes(small)).toEqual({ first: 10, later: 8 });
    // Four islands of 8, each keeping its elites.
    const islands = resolveRunConfig({ task: { preset: 'reach' }, ga: { population: 32, islands: { count: 4 } } });
    expect(islands.ga.islands.count).toBe(4);
    expect(islands.ga.elitism).toBe(2);
    expect(generationEpisodes(islands)).toEqual({ first: 32, later: 32 - 2 * 4 });
    const reach = resolveRunConfig({ task: { preset: 'reach' } });
    expect(generationEpisodes(reach)).toEqual({ first: 16, later: 16 - reach.ga.elitism });
    const cma = resolveRunConfig({
      task: { preset: 'walk' },
      ga: { strategy: 'cma-es', population: 12, generations: 5 },
    });
    expect(generationEpisodes(cma)).toEqual({ first: 12, later: 12 });
  });
});

describe('estimateRun', () => {
  it('gives no time before a measurement, only the work', () => {
    const e = estimateRun(small, { measured: null, workers: 2, speed: 'max', cores: 2 });
    expect(e).toEqual({ episodes: 10 + 2 * 8, simulatedSeconds: (10 + 2 * 8) * 5, seconds: null });
    expect(estimateText(e, { measured: null, speed: 'max' })).toContain('once this browser has measured its speed');
  });
  it('divides the simulated time by the measured rate, scaled to the workers up to the cores', () => {
    const measured = { simSecondsPerSecond: 65, workers: 1, preset: 'walk' };
    // 2 workers on 2 cores: twice the rate measured on one; at Max the best of each generation is recorded once more.
    const e = estimateRun(small, { measured, workers: 2, speed: 'max', cores: 2 });
    expect(e.seconds).toBe((10 * 5 + 5) / 130 + 2 * ((8 * 5 + 5) / 130));
    // 4 workers on 2 cores are no faster than 2.
    expect(estimateRun(small, { measured, workers: 4, speed: 'max', cores: 2 }).seconds).toBe(e.seconds);
    // 1x: a generation lasts at least its 4 s playback.
    expect(estimateRun(small, { measured, workers: 2, speed: 1, cores: 2 }).seconds).toBe(3 * 4);
    // A slow machine is slower than the playback: the simulations set the pace.
    const slow = { ...measured, simSecondsPerSecond: 5 };
    expect(estimateRun(small, { measured: slow, workers: 1, speed: 8, cores: 2 }).seconds).toBe(10 + 2 * 8);
  });
  it('says it is an estimate, where it was measured, and the pace', () => {
    const measured = { simSecondsPerSecond: 65, workers: 1, preset: 'walk' };
    const inputs = { measured, workers: 1, speed: 2 as const, cores: 2 };
    const text = estimateText(estimateRun(small, inputs), inputs);
    expect(text).toMatch(/^Estimated duration: about \d+ s on this machine at 2x/);
    expect(text).toContain('65.0 simulated s/s measured in a walk run with 1 worker');
    expect(text).toContain('An estimate');
  });
});

describe('measurements', () => {
  it('a throughput from evaluations per second, none from no measurement', () => {
    expect(throughputOf(13, small.task, 2)).toEqual({ simSecondsPerSecond: 65, workers: 2, preset: 'walk' });
    expect(throughputOf(0, small.task, 2)).toBeNull();
    expect(throughputOf(Number.NaN, small.task, 2)).toBeNull();
  });
  it('a stored one is read back, and anything else is ignored', () => {
    const t = { simSecondsPerSecond: 65, workers: 2, preset: 'walk' };
    expect(parseThroughput(JSON.stringify(t))).toEqual(t);
    for (const bad of [
      null,
      '',
      'not json',
      '[]',
      '{"simSecondsPerSecond":-1,"workers":2}',
      '{"simSecondsPerSecond":5,"workers":0.5}',
      '{"simSecondsPerSecond":"5","workers":1}',
    ]) {
      expect(parseThroughput(bad), String(bad)).toBeNull();
    }
  });
  it('durations are rounded as an estimate should be', () => {
    expect(roughDuration(2)).toBe('about 5 s');
    expect(roughDuration(42)).toBe('about 40 s');
    expect(roughDuration(250)).toBe('about 4 min');
    expect(roughDuration(3600 + 20 * 60)).toBe('about 1 h 20 min');
    expect(roughDuration(7200)).toBe('about 2 h');
    expect(roughDuration(12 * 3600 + 1000)).toBe('about 12 h');
  });
});
