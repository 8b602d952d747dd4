// A link's early episode (src/app/share/early-link.ts): the page opened by a walker link starts
// that candidate's recorded episode before it is built; the replay's recording of the same
// candidate gets that episode (one simulation, not two) and says "reproduced bit-for-bit" from
// it; a recording of anything else, and a second one, are simulated as usual; a cut link is
// refused with the same reason as without the early start; other addresses start nothing.
// Real worker threads and Rapier; the pool's calls are counted, not replaced.
import { readFileSync } from 'node:fs';
import { afterAll, describe, expect, it } from 'vitest';
import { parseRunFile } from '../src/core/runfile/index.ts';
import { replayCandidate } from '../src/core/runfile/replay.ts';
import { decodeWalkerLink, encodeWalkerLink, walkerLinkOf, walkerRunFile } from '../src/app/model/walker-link.ts';
import { deflateRaw } from '../src/app/share/deflate.ts';
import { startEarlyLink } from '../src/app/share/early-link.ts';
import { poolSimulator } from '../src/app/model/simulators.ts';
import { playedPoses, samePoses } from '../src/app/model/replay-poses.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import type { SimPool } from '../src/workers/pool.ts';

const pools: SimPool[] = [];
afterAll(() => Promise.all(pools.map((p) => p.close())));

/** A real pool whose evaluate calls are counted. */
function countedPool(): { pool: SimPool; calls: () => number } {
  const pool = createNodePool(2);
  pools.push(pool);
  let n = 0;
  const evaluate = pool.evaluate.bind(pool);
  pool.evaluate = ((...a: Parameters<SimPool['evaluate']>) => {
    n++;
    return evaluate(...a);
  }) as SimPool['evaluate'];
  return { pool, calls: () => n };
}

// The shipped walker's best, as "Copy walker link" makes it.
const run = parseRunFile(readFileSync('examples/walker.json', 'utf8'), 'walker.json');
const { generation: g, candidate: c } = run.best[0];
const base = walkerLinkOf(run, g, c, 'walker');

describe('a link started before the page', () => {
  it('hands the replay the episode it started: one simulation, reproduced bit for bit', async () => {
    const payload = await encodeWalkerLink(base, deflateRaw);
    const { pool, calls } = countedPool();
    const early = startEarlyLink(`?walker=${payload}`, 'http://127.0.0.1/', pool, 2)!;
    expect(early).not.toBeNull();
    expect(early.opening).toBe(true);
    await early.begun;
    await early.settled;
    expect(early.opening).toBe(false);
    expect(calls()).toBe(1);
    // What links.ts opens: the link as read early, as a run file.
    const link = await early.walker(payload)!;
    const linkRun = walkerRunFile(link);
    const sim = poolSimulator(early.evaluator);
    const first = await replayCandidate(linkRun, 0, 0, sim);
    expect(first.verdict.reproduced).toBe(true);
    expect(first.result.stateHash).toBe(run.generations[g].stateHash[c]);
    expect(calls()).toBe(1);
    // The motion the replay played as the episode ran: now the whole recording, as played.
    const motion = (await early.motion)!;
    expect([motion.generation, motion.candidate]).toEqual([0, 0]);
    const played = playedPoses(first.result);
    expect(motion.growing!.done).toBe(true);
    expect(motion.lastFrame).toBe(played.lastFrame);
    expect(samePoses(motion.poses, played.poses)).toBe(true);
    // Asked again (a second selection of it): simulated, the same bits.
    const again = await replayCandidate(linkRun, 0, 0, sim);
    expect(calls()).toBe(2);
    expect(again.result.stateHash).toBe(first.result.stateHash);
    expect(again.result.poses).toEqual(first.result.poses);
    // Its workers are back to the page's count once the episode has ended.
    expect(pool.size).toBe(2);
  });

  it('a cut link is refused with the reason it has without the early start; other addresses start nothing', async () => {
    const payload = (await encodeWalkerLink(base, deflateRaw)).slice(0, -40);
    const { pool, calls } = countedPool();
    const early = startEarlyLink(`?walker=${payload}`, 'http://127.0.0.1/', pool, 2)!;
    const reason = await decodeWalkerLink(payload, deflateRaw).then(
      () => 'read',
      (e: Error) => e.message,
    );
    await expect(early.walker(payload)!).rejects.toThrow(reason);
    await early.settled;
    expect(calls()).toBe(0);
    expect(await early.motion).toBeNull();
    expect(early.walker('another')).toBeNull();
    for (const search of ['', '?watch=walker', '?stored=abc&g=1&c=2', '?fps=10'])
      expect(startEarlyLink(search, 'http://127.0.0.1/', pool, 2)).toBeNull();
  });
});
