/** The walker's recorded motion as the page ships it (see walker-poses.ts). */
import { FRAME_FLOATS } from '../src/core/body/pose.ts';
import { decodeGenome, parseRunFile } from '../src/core/runfile/index.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { playedPoses, type ShippedPosesMeta } from '../src/app/model/replay-poses.ts';

let engine: Engine;

export async function walkerPoses(runText: string): Promise<{ meta: ShippedPosesMeta; bytes: Uint8Array }> {
  const run = parseRunFile(runText, 'walker.json');
  const best = run.best[0];
  if (!best) throw new Error('walker.json has no best candidate');
  engine = await loadEngine(run.engine);
  const r = evaluate(decodeGenome(best.genome), run.config.task, engine, { record: true });
  if (r.fitness !== best.fitness)
    throw new Error(`walker.json: its best re-simulates to ${r.fitness}, not ${best.fitness}`);
  const p = playedPoses(r);
  // Float32Array bytes are the platform's order; every machine this runs on is little-endian, checked here.
  if (new Uint8Array(new Uint16Array([1]).buffer)[0] !== 1)
    throw new Error('big-endian machine: the shipped poses are little-endian');
  return {
    meta: {
      task: run.config.task,
      generation: best.generation,
      candidate: best.candidate,
      stateHash: r.stateHash,
      lastFrame: p.lastFrame,
      judged: p.judged,
      frameFloats: FRAME_FLOATS,
    },
    bytes: new Uint8Array(p.poses.buffer, p.poses.byteOffset, p.poses.byteLength),
  };
}
