/**
 * A link's episode, started before the page is built. A page opened by a walker link
 * (`?walker=…`) or a run link (`?run=<url>&g=&c=`) is there to show one candidate, so its worker
 * starts, and that candidate's recorded episode runs, while the main thread is still building the
 * page (the form, the chart, the live view, the runs library): on two cores the worker's start
 * (Rapier's WASM) and the episode then overlap the page's own start instead of following it.
 * The replay (share/links.ts → replay-view.ts) asks for the same candidate later through
 * `evaluator`, which hands it this episode's result instead of simulating it again: the same
 * genome, task and engine build in a worker of the same pool, so the verdict it gives is the
 * one it would have given. Other work of the page (the shipped walker's warm-up episode) waits
 * until the episode has ended, so no second worker starts beside it.
 */
import type { RunFile } from '../../core/runfile/index.ts';
import { parseRunFile } from '../../core/runfile/index.ts';
import { consistencyProblems } from '../../core/runfile/consistency.ts';
import { candidateGenome } from '../../core/runfile/replay.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { EvalRecording } from '../../sim/evaluate.ts';
import { recordOne, type Evaluator } from '../../workers/evaluator.ts';
import { episodeSteps } from '../../core/control/encodings.ts';
import { JUDGE_SECONDS } from '../../core/fitness/gait-report.ts';
import { GrowingMotion } from '../model/growing-motion.ts';
import { parseAddress } from '../model/page-address.ts';
import { playedPoses } from '../model/replay-poses.ts';
import type { KnownMotion } from '../replay/replay-types.ts';
import { decodeWalkerLink, walkerRunFile, type WalkerLink } from '../model/walker-link.ts';
import { fetchRunText } from '../runs/import-run.ts';
import { deflateRaw } from './deflate.ts';

/** A run link's file as read before the page was built. */
export interface EarlyRun {
  text: string;
  /** The run when it reads and is consistent (what the import checks), else null: the import says why. */
  run: RunFile | null;
}

export interface EarlyLink {
  /** The page's pool for replays and the runs library: the link's candidate comes from the episode under way. */
  readonly evaluator: Evaluator;
  /** Settles once the link's episode has ended (or could not start). */
  readonly settled: Promise<void>;
  /** True until then. */
  readonly opening: boolean;
  /**
   * Resolves once the episode is under way in the worker (or could not start), or after
   * BEGIN_WAIT_MS: the page is built after it, so the episode does not wait for the page.
   */
  readonly begun: Promise<void>;
  /** The walker link with this payload, as read (the same decoding, its errors included); null for another. */
  walker(payload: string): Promise<WalkerLink> | null;
  /** The run link's file at `url` (as the address has it), as fetched; null for another. */
  run(url: string): Promise<EarlyRun> | null;
  /**
   * The link's candidate and its motion as the episode records it, frame by frame while it runs
   * (the replay plays it at once: KnownMotion.growing); null when the episode could not start.
   */
  readonly motion: Promise<KnownMotion | null>;
}

interface Episode {
  task: string;
  engine: string;
  genome: Float32Array;
  result: Promise<EvalRecording>;
  motion: KnownMotion;
}

function sameBits(a: Float32Array, b: Float32Array): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (!Object.is(a[i], b[i])) return false;
  return true;
}

/** The longest the page's build waits for a link's episode to be under way (a slow server's run file, ms). */
const BEGIN_WAIT_MS = 1000;

/**
 * Reads the address and, for a walker or run link, starts its candidate's episode on `pool`,
 * on one worker started at once (the pool's other `workers` start after the episode); null for
 * any other address. `href`: the page's address, against which a run link's url is resolved (as
 * share/links.ts does).
 */
export function startEarlyLink(
  search: string,
  href: string,
  pool: Evaluator & { resize(size: number): void },
  workers: number,
): EarlyLink | null {
  const { address } = parseAddress(search);
  let walker: { payload: string; link: Promise<WalkerLink> } | null = null;
  let runLink: { url: string; file: Promise<EarlyRun> } | null = null;
  /** The run and candidate the link opens. */
  let target: Promise<{ run: RunFile; g: number; c: number }>;
  if (address.kind === 'walker') {
    const link = decodeWalkerLink(address.payload, deflateRaw);
    walker = { payload: address.payload, link };
    target = link.then((l) => ({ run: walkerRunFile(l), g: 0, c: 0 }));
  } else if (address.kind === 'run') {
    const { url, g, c } = address;
    const file = (async (): Promise<EarlyRun> => {
      const text = await fetchRunText(new URL(url, href).href);
      try {
        const run = parseRunFile(text, url);
        return { text, run: consistencyProblems(run, { allowUnrebuilt: true }).length ? null : run };
      } catch {
        return { text, run: null };
      }
    })();
    runLink = { url, file };
    target = file.then(({ run }) => {
      if (!run) throw new Error('not a run file the page replays');
      // The replay's defaults (replay-view.ts open()): the last generation, its best.
      const gen = g ?? run.generations.length - 1;
      return { run, g: gen, c: c ?? run.generations[gen]?.stats.bestIndex ?? 0 };
    });
  } else return null;

  let opening = true;
  performance.mark('ragdoll:early-link');
  // One worker (its start, Rapier's WASM, overlaps a run file's download and the page's build); a
  // second starting beside it would only share the cores the episode needs. A walker link's
  // worker starts once the link has been read: a cut one starts none.
  pool.resize(1);
  const warm = () => void pool.warmUp().catch(() => {});
  if (address.kind === 'run') warm();
  else void target.then(warm, () => {});
  const episode: Promise<Episode> = target.then(({ run, g, c }) => {
    const { genome } = candidateGenome(run, g, c);
    performance.mark('ragdoll:early-episode');
    const task = run.config.task;
    // Its frames as they are simulated, so the replay plays before the episode ends; the
    // recording at the end replaces them (the verdict is the whole episode's, never the chunks').
    const m = new GrowingMotion(episodeSteps(task) + Math.round(JUDGE_SECONDS * task.stepHz));
    let first = true;
    const onFrames = (from: number, frames: Float32Array) => {
      if (first) performance.mark('ragdoll:early-first-frames');
      first = false;
      m.add(from, frames);
    };
    const result = recordOne(pool, task, genome.slice(), { engine: run.engine, onFrames });
    result.then(
      (r) => {
        const played = playedPoses(r);
        m.finish(played.poses, played.lastFrame);
      },
      () => {},
    );
    const motion: KnownMotion = {
      generation: g,
      candidate: c,
      get poses() {
        return m.poses;
      },
      get lastFrame() {
        return m.lastFrame;
      },
      growing: m,
    };
    return { task: JSON.stringify(task), engine: run.engine, genome, result, motion };
  });
  const settled = episode
    .then(
      (e) =>
        e.result.then(
          () => {},
          () => {},
        ),
      () => {},
    )
    .then(() => {
      opening = false;
      performance.mark('ragdoll:early-episode-end');
      pool.resize(workers);
    });
  const begun = Promise.race([
    episode.then(
      () => {},
      () => {},
    ),
    new Promise<void>((r) => setTimeout(r, BEGIN_WAIT_MS)),
  ]);
  /** The episode, until a recording of the same candidate takes it. */
  let unclaimed: Promise<Episode | null> = episode.catch(() => null);

  const claim = async (
    task: TaskConfig,
    genome: Float32Array,
    engine: string | undefined,
  ): Promise<EvalRecording | null> => {
    const e = await unclaimed;
    if (!e || e.engine !== engine || !sameBits(e.genome, genome) || e.task !== JSON.stringify(task)) return null;
    unclaimed = Promise.resolve(null);
    return e.result;
  };

  const evaluator: Evaluator = {
    get size() {
      return pool.size;
    },
    evaluate: ((task: TaskConfig, genomes: Float32Array[], opts?: Parameters<Evaluator['evaluate']>[2]) => {
      if (opts && 'record' in opts && opts.record === true && genomes.length === 1) {
        const genome = genomes[0].slice();
        return claim(task, genome, opts.engine).then((r) => {
          if (opts.signal?.aborted) throw Object.assign(new Error('cancelled'), { name: 'AbortError' });
          return r ? [r] : pool.evaluate(task, [genome], opts);
        });
      }
      // Not a replay (the shipped walker's warm-up): after the link's episode, on the worker it warmed.
      return settled.then(() => pool.evaluate(task, genomes, opts));
    }) as Evaluator['evaluate'],
    warmUp: (engine) => settled.then(() => pool.warmUp(engine)),
    close: () => pool.close(),
  };

  return {
    evaluator,
    settled,
    get opening() {
      return opening;
    },
    begun,
    motion: episode.then(
      (e) => e.motion,
      () => null,
    ),
    walker: (payload) => (walker && walker.payload === payload ? walker.link : null),
    run: (url) => (runLink && runLink.url === url ? runLink.file : null),
  };
}
