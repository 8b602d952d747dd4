/**
 * The walker's recorded motion shipped with the page (src/app/runs/assets/walker-poses.*, played the moment
 * "Watch a walker" is clicked) is examples/walker.json's best candidate re-simulated, float for
 * float. Regenerate with `npx tsx scripts/walker-poses.ts` after an intended change to the walker.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { walkerPoses } from '../scripts/walker-poses-lib.ts';

describe('shipped walker poses', () => {
  it('equal a re-simulation of examples/walker.json, bit for bit', async () => {
    const { meta, bytes } = await walkerPoses(
      readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8'),
    );
    const shipped = readFileSync(new URL('../src/app/runs/assets/walker-poses.bin', import.meta.url));
    expect(
      JSON.parse(readFileSync(new URL('../src/app/runs/assets/walker-poses.json', import.meta.url), 'utf8')),
    ).toEqual(meta);
    expect(shipped.byteLength).toBe(bytes.byteLength);
    expect(Buffer.compare(shipped, Buffer.from(bytes))).toBe(0);
  }, 60_000);
});
