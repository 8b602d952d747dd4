// The engine build is data: runs name theirs, and replay, resume and the pool load it again.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { DEFAULT_ENGINE_PACKAGE, ENGINE_BUILDS, enginePackage, loadEngine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { resolveTask } from '../src/core/task.ts';
import { randomGenome } from '../src/core/control/encodings.ts';
import { Rng } from '../src/core/util/rng.ts';
import { replayCandidate } from '../src/core/runfile/replay.ts';
import { createNodePool } from '../src/workers/node-pool.ts';
import { poolSimulator } from '../src/app/model/simulators.ts';
import type { RunFile } from '../src/core/runfile/index.ts';
import { inProcess, smallRun } from './replay-small-run.ts';

const DET = '@dimforge/rapier3d-deterministic-compat';
const task = resolveTask({ preset: 'walk', episodeSeconds: 1 });
const genome = randomGenome(task, Rng.from(5, 'engine-builds'));

describe('engine builds', () => {
  let detRun: RunFile;
  beforeAll(async () => {
    detRun = await smallRun({ engine: DET, generations: 2 });
  });
  const pool = createNodePool(1);
  afterAll(() => pool.close());

  it('new runs use the Rapier SIMD build; every build is known and loads', async () => {
    expect(DEFAULT_ENGINE_PACKAGE).toBe('@dimforge/rapier3d-simd-compat');
    for (const b of ENGINE_BUILDS) {
      const { id } = await loadEngine(b.package);
      // A version as semver spells it, build metadata allowed.
      expect(id).toMatch(new RegExp(`^${b.package}@\\d+\\.\\d+\\.\\d+(\\+[0-9a-z.+-]+)?$`));
      expect(enginePackage(id)).toBe(b.package);
    }
  });

  it('each build simulates the same episode the same way every time, and the builds differ', async () => {
    const hashes: string[] = [];
    for (const b of ENGINE_BUILDS) {
      const engine = await loadEngine(b.package);
      const a = evaluate(genome, task, engine),
        c = evaluate(genome, task, engine);
      expect(c).toEqual(a);
      hashes.push(a.stateHash);
    }
    // Different builds are different functions: a run must name the one it was made with.
    expect(new Set(hashes).size).toBe(ENGINE_BUILDS.length);
  });

  it('refuses unknown builds and versions it does not have, naming them', async () => {
    await expect(loadEngine('@example/physics@1.0.0')).rejects.toThrow(
      /unknown engine build "@example\/physics@1\.0\.0" \(known: @dimforge\/rapier3d-simd-compat, @dimforge\/rapier3d-deterministic-compat\)/,
    );
    await expect(loadEngine(`${DET}@0.0.1`)).rejects.toThrow(
      /engine @dimforge\/rapier3d-deterministic-compat@0\.0\.1 is not installed/,
    );
  });

  it('a run made with the deterministic build replays bit for bit with it, in-process and in a worker', async () => {
    expect(detRun.engine.startsWith(`${DET}@`)).toBe(true);
    // The default build loaded first: replay must load the run's build by itself.
    await loadEngine();
    for (const sim of [inProcess, poolSimulator(pool)]) {
      const o = await replayCandidate(detRun, 1, 2, sim);
      expect(o.verdict.reproduced).toBe(true);
    }
  });

  it('the same record replayed on the other build diverges (the build is part of the result)', async () => {
    const other: RunFile = { ...detRun, engine: (await loadEngine(DEFAULT_ENGINE_PACKAGE)).id };
    const o = await replayCandidate(other, 1, 2, inProcess);
    expect(o.verdict.hashEqual).toBe(false);
  });

  it('a call that names a build runs on it; one that names none, on the build new runs use', async () => {
    const local = evaluate(genome, task, await loadEngine(DET));
    const [engine] = await pool.warmUp(detRun.engine);
    expect(engine).toBe(detRun.engine);
    const [remote] = await pool.evaluate(task, [genome], { engine: detRun.engine });
    expect(remote).toEqual(local);
    const [simd] = await pool.evaluate(task, [genome]);
    expect(simd.stateHash).not.toBe(local.stateHash);
  });
});
