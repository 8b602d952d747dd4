/**
 * Older run files whose task's encoding carries another encoding's settings (possible before each
 * encoding had a schema of its own) load through runfile/migrate.ts and replay to the same bits;
 * the stored object is left as it was, and a setting no encoding has is still refused by name.
 */
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { WALK_GAIT } from '../src/core/control/gait.ts';
import { migrateRunFile } from '../src/core/runfile/migrate.ts';
import { replayCandidate } from '../src/core/runfile/replay.ts';
import { RunFileSchema } from '../src/core/runfile/schema.ts';
import { parseRunFile, RUN_VERSION, serializeRunFile, validateRunFile } from '../src/core/runfile/index.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { EXAMPLES_DIR } from './fixtures/examples.ts';
import { inProcess } from './replay-small-run.ts';

let engine: Engine;

type Json = { version: number; config: { task: { encoding: Record<string, unknown> } } };
const walkerText = readFileSync(new URL('walker.json', EXAMPLES_DIR), 'utf8');
/** examples/walker.json (version 4, the balance encoding) with a gait block and a misplaced setting beside its own. */
function withForeignSettings(): Json {
  const json = JSON.parse(walkerText) as Json;
  json.config.task.encoding.gait = { ...WALK_GAIT };
  return json;
}

describe('run file migration', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });

  it('the current schema refuses the old shape; the migrated file loads with the encoding as stored otherwise', () => {
    const old = withForeignSettings();
    expect(RunFileSchema.safeParse(old).success).toBe(false);
    const run = validateRunFile(old, 'old.json');
    expect(run.config.task.encoding).toEqual(parseRunFile(walkerText).config.task.encoding);
    expect(run.config.task.encoding).not.toHaveProperty('gait');
    // The stored object is untouched.
    expect(old.config.task.encoding.gait).toEqual(WALK_GAIT);
  });

  it("the migrated run's best replays bit for bit", async () => {
    const run = parseRunFile(JSON.stringify(withForeignSettings()), 'old.json');
    const best = run.best[0];
    const o = await replayCandidate(run, best.generation, best.candidate, inProcess);
    expect(o.verdict.reproduced).toBe(true);
    expect(o.result.fitness).toBe(run.generations[best.generation].fitness[best.candidate]);
  });

  it("an encoding's own settings and a setting no encoding has are left for the schema", () => {
    const gait = JSON.parse(walkerText) as Json;
    gait.config.task.encoding = { ...gait.config.task.encoding, name: 'gait', gait: { ...WALK_GAIT } };
    expect((migrateRunFile(gait) as Json).config.task.encoding.gait).toEqual(WALK_GAIT);
    expect(migrateRunFile(gait)).toBe(gait);
    const typo = JSON.parse(walkerText) as Json;
    typo.config.task.encoding.standRadus = 0.3;
    expect(() => parseRunFile(JSON.stringify(typo), 'typo.json')).toThrow(
      /config\.task\.encoding: Unrecognized key: "standRadus"/,
    );
  });

  describe('version 6', () => {
    const reachText = readFileSync(new URL('reach-walker.json', EXAMPLES_DIR), 'utf8');
    /** examples/reach-walker.json (version 5) with a refusal as version 5 recorded it: no kind. */
    function v5WithRefusal(): Record<string, unknown> {
      const json = JSON.parse(reachText) as Record<string, unknown>;
      expect(json.version).toBe(5);
      json.refusedWorkers = [
        { worker: 'lab-7:4242', generation: 2, island: 0, index: 3, reason: 'its result differs' },
      ];
      return json;
    }

    it('a version 5 refusal reads as kind "differs"; the stored object is untouched', () => {
      const old = v5WithRefusal();
      expect(RunFileSchema.safeParse(old).success).toBe(false);
      const run = validateRunFile(old, 'old.json');
      expect(run.version).toBe(RUN_VERSION);
      expect(run.refusedWorkers).toEqual([
        { worker: 'lab-7:4242', kind: 'differs', generation: 2, island: 0, index: 3, reason: 'its result differs' },
      ]);
      expect((old.refusedWorkers as object[])[0]).not.toHaveProperty('kind');
      // A version 6 file must say the kind: the rewrite is for older files only.
      expect(() => validateRunFile({ ...old, version: 6 }, 'new.json')).toThrow(
        /refusedWorkers\[0\]\.kind: Invalid option/,
      );
    });

    it("the migrated version 5 run's best replays bit for bit", async () => {
      const run = validateRunFile(v5WithRefusal(), 'old.json');
      const best = run.best[0];
      const o = await replayCandidate(run, best.generation, best.candidate, inProcess);
      expect(o.verdict.reproduced).toBe(true);
      expect(o.result.fitness).toBe(run.generations[best.generation].fitness[best.candidate]);
    });

    it('refusals of every kind, generations redone and parents round-trip; parents out of range are refused by path', () => {
      const run = parseRunFile(reachText, 'reach.json');
      const P = run.config.ga.population;
      run.refusedWorkers = [
        { worker: 'a:1', kind: 'incompatible', generation: 0, reason: 'ragdoll-ga@0.0.9' },
        { worker: 'b:2', kind: 'differs', generation: 3, island: 0, index: 5, reason: 'fitness differs' },
      ];
      run.redone = [{ worker: 'b:2', from: 1, through: 3 }];
      run.generations[1].parents = Array.from({ length: P }, (_, i) => (i === 0 ? [0] : [i - 1, i]));
      const back = parseRunFile(serializeRunFile(run), 'v6.json');
      expect(back.refusedWorkers).toEqual(run.refusedWorkers);
      expect(back.redone).toEqual(run.redone);
      expect(back.generations[1].parents).toEqual(run.generations[1].parents);
      expect(back.generations[2].parents).toBeUndefined();

      const bad = JSON.parse(serializeRunFile(run)) as { generations: { parents?: number[][] }[] };
      bad.generations[1].parents![4] = [2, P];
      expect(() => validateRunFile(bad, 'bad.json')).toThrow(
        `bad.json: generations[1].parents[4][1]: ${P} is not a candidate of the previous generation (population ${P})`,
      );
      bad.generations[1].parents = [[0]];
      expect(() => validateRunFile(bad, 'bad.json')).toThrow(/generations\[1\]\.parents: has 1 entries/);
      bad.generations[1].parents = undefined;
      bad.generations[0].parents = Array.from({ length: P }, () => [1]);
      expect(() => validateRunFile(bad, 'bad.json')).toThrow(/generations\[0\]\.parents\[0\]: generation 0 has no/);
    });

    it('an older reader refuses a version 6 file by its version', () => {
      // What a version 5 reader says to a version 6 file (its checkHeader with RUN_VERSION 5).
      const json = JSON.parse(serializeRunFile(parseRunFile(reachText))) as { version: number };
      expect(json.version).toBe(6);
      json.version = RUN_VERSION + 1;
      expect(() => validateRunFile(json, 'f.json')).toThrow(
        `version ${RUN_VERSION + 1} is newer than this app supports`,
      );
    });
  });
});
