/**
 * "Watch a walker": a run file that ships with the page (examples/walker.json, made by
 * `npm run headless`), replayed at its best candidate, so a visitor sees what evolution found
 * before running anything; beside it the other shipped walkers (SHIPPED_RUNS: pushed and uphill,
 * through a course on the capture controller, which stands at its last flag for good and is what
 * play mode opens, stopping at a flag), each a link and an address (?watch=robust). Its replay is a real re-simulation checked against the file's record,
 * like any imported run; the candidate's recorded motion ships too (assets/walker-poses.*, see
 * scripts/walker-poses.ts), so the walker moves the moment it is asked for while the check runs.
 * The run is also stored in the runs library (once), in the background. The walker's files are
 * fetched while the page is idle, before anyone asks (WalkerFiles.prefetch).
 */
import { FRAME_FLOATS } from '../../core/body/pose.ts';
import { decodeGenome, parseRunFile, type RunFile } from '../../core/runfile/index.ts';
import type { Evaluator } from '../../workers/evaluator.ts';
import type { ShippedPosesMeta } from '../model/replay-poses.ts';
import type { KnownMotion } from '../replay/replay-view.ts';
import type { RunStore } from '../store/run-store.ts';
import { parseTask, type TaskConfig } from '../../core/task.ts';
import { fetchRunText, importRunText } from './import-run.ts';
import walkerUrl from '../../../examples/walker.json?url';
import robustUrl from '../../../examples/robust-walker.json?url';
import courseUrl from '../../../examples/course-capture.json?url';
import reachUrl from '../../../examples/reach-walker.json?url';
import posesUrl from './assets/walker-poses.bin?url';
import posesMeta from './assets/walker-poses.json';

export const WALKER_NAME = 'Watch a walker';

/**
 * The shipped runs, by the key of their link (id "watch-<key>") and address (?watch=<key>); the
 * name is the link's text and the run's name in the library. Only the walker ships its motion.
 */
export const SHIPPED_RUNS = {
  walker: { name: WALKER_NAME, file: 'walker.json', url: walkerUrl },
  robust: { name: 'Watch a robust walker', file: 'robust-walker.json', url: robustUrl },
  course: { name: 'Watch a course', file: 'course-capture.json', url: courseUrl },
  reach: { name: 'Watch a stop at the flag', file: 'reach-walker.json', url: reachUrl },
} as const;
export type ShippedRunKey = keyof typeof SHIPPED_RUNS;
export const SHIPPED_RUN_KEYS = Object.keys(SHIPPED_RUNS) as ShippedRunKey[];

/** The shipped run a ?watch= value names, or null (absent or unknown: the page opens as usual). */
export function shippedRunKey(value: string | null): ShippedRunKey | null {
  return value !== null && Object.hasOwn(SHIPPED_RUNS, value) ? (value as ShippedRunKey) : null;
}

export interface Walker {
  text: string;
  run: RunFile;
  generation: number;
  candidate: number;
}

/** The walker's recorded motion, shipped beside the page: playable before the run file is read. */
export interface ShippedMotion {
  task: TaskConfig;
  poses: Float32Array;
  lastFrame: number;
  meta: ShippedPosesMeta;
}

/** Fetches and reads a shipped run (default: the walker), at its best candidate. */
export async function loadWalkerRun(fetchFn: typeof fetch = fetch, key: ShippedRunKey = 'walker'): Promise<Walker> {
  const { url, file } = SHIPPED_RUNS[key];
  const text = await fetchRunText(url, fetchFn);
  const run = parseRunFile(text, file);
  const best = run.best[0];
  if (!best) throw new Error(`the shipped run ${file} has no best candidate`);
  return { text, run, generation: best.generation, candidate: best.candidate };
}

/** Fetches the shipped motion; null when it cannot be had or is not whole frames (the replay then waits for its re-simulation). */
export async function loadWalkerMotion(fetchFn: typeof fetch = fetch): Promise<ShippedMotion | null> {
  const meta = posesMeta as unknown as ShippedPosesMeta;
  try {
    const res = await fetchFn(posesUrl);
    if (!res.ok || meta.frameFloats !== FRAME_FLOATS) return null;
    const bytes = await res.arrayBuffer();
    if (bytes.byteLength !== (meta.lastFrame + 1) * FRAME_FLOATS * 4) return null;
    return { task: parseTask(meta.task), poses: new Float32Array(bytes), lastFrame: meta.lastFrame, meta };
  } catch {
    return null;
  }
}

/**
 * The walker's two files, fetched and read once per page (mountRuns holds one of these): at an
 * idle moment after the page has loaded (prefetch), so a click finds them here instead of
 * waiting for the network and the run file's validation on a busy main thread. A failed fetch is
 * forgotten, so the next click tries again (and reports what went wrong).
 */
export class WalkerFiles {
  private files: { run: Promise<Walker>; motion: Promise<ShippedMotion | null> } | null = null;

  constructor(private readonly fetchFn: typeof fetch = (...a) => fetch(...a)) {}

  get(): { run: Promise<Walker>; motion: Promise<ShippedMotion | null> } {
    if (this.files) return this.files;
    const files = { run: loadWalkerRun(this.fetchFn, 'walker'), motion: loadWalkerMotion(this.fetchFn) };
    this.files = files;
    const forget = () => {
      if (this.files === files) this.files = null;
    };
    files.run.catch(forget);
    void files.motion.then((m) => {
      if (!m) forget();
    });
    return files;
  }

  /**
   * Fetches the files when the page is idle (or 3 s after the page asks, at the latest), then
   * hands the run to `ready` (warmEngine: the first episode a fresh engine runs is its slowest).
   */
  prefetch(
    win: Pick<Window, 'setTimeout'> & Partial<Pick<Window, 'requestIdleCallback'>> = window,
    ready: (w: Walker) => void = () => {},
  ): void {
    const go = () => {
      this.get().run.then(ready, () => {});
    };
    if (win.requestIdleCallback) win.requestIdleCallback(go, { timeout: 3000 });
    else win.setTimeout(go, 1000);
  }
}

/** Simulated seconds of the walker's task that warmEngine runs. */
export const WARM_SECONDS = 1;

/**
 * Simulates the walker's best for its task's first WARM_SECONDS in one of the page's workers and
 * throws the result away, so the engine's code is compiled to its fast tier before the check asks
 * for it: a fresh worker took 2.2 s for the first 60 steps (under load), then 2.9 s for all 600 of
 * the next episode. Results cannot depend on it (every evaluation builds a fresh world).
 */
export function warmEngine(pool: Evaluator, w: Walker): Promise<void> {
  const best = w.run.best[0];
  if (!best) return Promise.resolve();
  const task = { ...w.run.config.task, episodeSeconds: Math.min(WARM_SECONDS, w.run.config.task.episodeSeconds) };
  return pool.evaluate(task, [decodeGenome(best.genome)], { engine: w.run.engine }).then(
    () => {},
    () => {},
  );
}

/** The shipped motion as the replay's known motion, if it is exactly what it claims: this run's candidate, task and recorded hash. */
export function knownMotion(w: Walker, m: ShippedMotion | null): KnownMotion | null {
  if (!m || m.meta.generation !== w.generation || m.meta.candidate !== w.candidate) return null;
  if (w.run.generations[w.generation]?.stateHash[w.candidate] !== m.meta.stateHash) return null;
  if (JSON.stringify(w.run.config.task) !== JSON.stringify(m.task)) return null;
  return { generation: w.generation, candidate: w.candidate, poses: m.poses, lastFrame: m.lastFrame };
}

/** Stores a shipped run (default: the walker) unless the library already has it; its id there. `parsed`: its text as loadWalkerRun read it. */
export async function storeWalker(
  store: RunStore,
  text: string,
  key: ShippedRunKey = 'walker',
  parsed?: RunFile,
): Promise<string> {
  const { file, name } = SHIPPED_RUNS[key];
  const outcome = await importRunText(store, text, { source: file, name, confirmDuplicate: () => false, parsed });
  return outcome.kind === 'imported' ? outcome.id : outcome.duplicateOf[0].id;
}
