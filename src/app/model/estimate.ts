/**
 * How long a run with the form's settings takes on this machine, said before Evolve: the
 * simulated time it asks for, divided by the simulated seconds per second this browser measured
 * in an earlier run (kept in localStorage by the page), scaled to the chosen worker count. An
 * estimate, and said to be one: an episode that ends at a fall is shorter than its nominal
 * length, a run that reaches its target fitness stops early, and the machine's load varies.
 * Pure (no DOM, no clock): the page passes the measurement in.
 */
import { JUDGE_SECONDS } from '../../core/fitness/gait-report.ts';
import { scenarioTasks } from '../../core/scenario/scenarios.ts';
import type { RunConfig } from '../../core/search/config.ts';
import { strategyOwns } from '../../core/search/registry.ts';
import type { TaskConfig } from '../../core/task.ts';

/** Simulation speed measured in this browser: nominal simulated seconds per wall second, with this many workers. */
export interface Throughput {
  simSecondsPerSecond: number;
  workers: number;
  /** The task preset of the run it was measured in (said with the estimate). */
  preset: string;
}

/** Playback speed of the page: paced generations last at least an episode / speed. */
export type EstimateSpeed = 1 | 2 | 4 | 8 | 'max';

/** Nominal simulated seconds of one candidate: each scenario's episode and the judging second after it. */
export function candidateSeconds(task: TaskConfig): number {
  let s = 0;
  for (const t of scenarioTasks(task)) s += t.episodeSeconds + JUDGE_SECONDS;
  return s;
}

/** Episodes simulated in generation 0 and in each later one (the GA reuses its elites' results, per island). */
export function generationEpisodes(config: RunConfig): { first: number; later: number } {
  const { ga } = config;
  const reused = strategyOwns(ga.strategy, 'elitism') ? ga.elitism * ga.islands.count : 0;
  return { first: ga.population, later: Math.max(0, ga.population - reused) };
}

/** Throughput of a finished measurement: evaluations per second in a run of `task` on `workers` workers. */
export function throughputOf(evalsPerSecond: number, task: TaskConfig, workers: number): Throughput | null {
  if (!(evalsPerSecond > 0) || !Number.isFinite(evalsPerSecond) || !(workers >= 1)) return null;
  return { simSecondsPerSecond: evalsPerSecond * candidateSeconds(task), workers, preset: task.preset };
}

/** A stored measurement, or null when there is none or it is not one (a corrupt entry is ignored, never trusted). */
export function parseThroughput(raw: string | null): Throughput | null {
  if (!raw) return null;
  let v: unknown;
  try {
    v = JSON.parse(raw);
  } catch {
    return null;
  }
  if (!v || typeof v !== 'object') return null;
  const o = v as Record<string, unknown>;
  const s = o.simSecondsPerSecond,
    w = o.workers,
    p = o.preset;
  if (typeof s !== 'number' || !Number.isFinite(s) || s <= 0) return null;
  if (typeof w !== 'number' || !Number.isInteger(w) || w < 1) return null;
  return { simSecondsPerSecond: s, workers: w, preset: typeof p === 'string' ? p.slice(0, 64) : '' };
}

export interface RunEstimate {
  /** Episodes the run simulates if it goes through every generation. */
  episodes: number;
  /** Their nominal simulated seconds. */
  simulatedSeconds: number;
  /** Wall seconds on this machine; null until a throughput has been measured. */
  seconds: number | null;
}

export interface EstimateInputs {
  measured: Throughput | null;
  workers: number;
  speed: EstimateSpeed;
  /** navigator.hardwareConcurrency: workers beyond the cores do not add speed. */
  cores: number;
}

export function estimateRun(config: RunConfig, inputs: EstimateInputs): RunEstimate {
  const G = config.ga.generations;
  const { first, later } = generationEpisodes(config);
  const each = candidateSeconds(config.task);
  const episodes = G > 0 ? first + (G - 1) * later : 0;
  const simulatedSeconds = episodes * each;
  const m = inputs.measured;
  if (!m) return { episodes, simulatedSeconds, seconds: null };
  const cores = Math.max(1, Math.floor(inputs.cores) || 1);
  const rate = (m.simSecondsPerSecond * Math.min(inputs.workers, cores)) / Math.min(m.workers, cores);
  // A paced generation lasts at least its playback; at Max the best is recorded once more to be shown.
  const floor = inputs.speed === 'max' ? 0 : config.task.episodeSeconds / inputs.speed;
  const extra = inputs.speed === 'max' ? each / rate : 0;
  const gen = (n: number) => Math.max((n * each) / rate + extra, floor);
  const seconds = G > 0 ? gen(first) + (G - 1) * gen(later) : 0;
  return { episodes, simulatedSeconds, seconds };
}

/** "about 40 s", "about 4 min", "about 1 h 20 min": an estimate is not given to the second. */
export function roughDuration(seconds: number): string {
  if (seconds < 60) return `about ${Math.max(5, Math.round(seconds / 5) * 5)} s`;
  const min = Math.round(seconds / 60);
  if (min < 60) return `about ${min} min`;
  const h = Math.floor(min / 60),
    rest = min % 60;
  if (h >= 10) return `about ${Math.round(min / 60)} h`;
  return rest === 0 ? `about ${h} h` : `about ${h} h ${rest} min`;
}

const count = (n: number) => String(n).replace(/\B(?=(\d{3})+(?!\d))/g, ',');

/** The line under the form. */
export function estimateText(e: RunEstimate, inputs: Pick<EstimateInputs, 'measured' | 'speed'>): string {
  const work = `${count(e.episodes)} episodes, ${roughDuration(e.simulatedSeconds).replace('about ', '')} of simulated time at most`;
  if (e.seconds === null)
    return `This run: ${work}. An estimated duration appears here once this browser has measured its speed (after the first generation of a run).`;
  const m = inputs.measured!;
  const where = m.preset ? ` in a ${m.preset} run` : '';
  const pace =
    inputs.speed === 'max'
      ? ''
      : ` at ${inputs.speed}x (each generation plays for at least an episode / ${inputs.speed})`;
  return (
    `Estimated duration: ${roughDuration(e.seconds)} on this machine${pace}, for ${work}, at the ${m.simSecondsPerSecond.toFixed(1)} simulated s/s measured${where} with ${m.workers} worker${m.workers === 1 ? '' : 's'}. ` +
    'An estimate: episodes that end at a fall are shorter, and a run that reaches its target stops sooner.'
  );
}
