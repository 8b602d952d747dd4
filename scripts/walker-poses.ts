/**
 * `npx tsx scripts/walker-poses.ts`: writes the shipped walker's recorded motion
 * (src/app/runs/assets/walker-poses.bin, float32 little-endian, and src/app/runs/assets/walker-poses.json) so "Watch a
 * walker" can play it the moment it is clicked, while the page re-simulates the candidate to
 * check it bit for bit. tests/walker-poses.test.ts fails when the files no longer match a
 * re-simulation of examples/walker.json.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { walkerPoses } from './walker-poses-lib.ts';

const run = readFileSync(new URL('../examples/walker.json', import.meta.url), 'utf8');
const { meta, bytes } = await walkerPoses(run);
writeFileSync(new URL('../src/app/runs/assets/walker-poses.bin', import.meta.url), bytes);
writeFileSync(
  new URL('../src/app/runs/assets/walker-poses.json', import.meta.url),
  `${JSON.stringify(meta, null, 2)}\n`,
);
console.log(
  `src/app/runs/assets/walker-poses.bin: ${bytes.byteLength} bytes, generation ${meta.generation} candidate ${meta.candidate}, ${meta.lastFrame + 1} frames`,
);
