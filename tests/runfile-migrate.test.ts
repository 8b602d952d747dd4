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
import { parseRunFile, validateRunFile } from '../src/core/runfile/index.ts';
import { initPhysics } from '../src/sim/engines.ts';
import { EXAMPLES_DIR } from './fixtures/examples.ts';
import { inProcess } from './replay-small-run.ts';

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
    await initPhysics();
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
});
