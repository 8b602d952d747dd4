// Walker links: every shipped walker's best (and a candidate that is not its generation's best)
// goes into a link and back to a run file whose generation 0, candidate 0 rebuilds to the same
// genome, bit for bit, with the same recorded fitness and hash; a re-simulation in Node gives
// them again ("reproduced bit-for-bit" from the link alone). Bad links are refused with a reason.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseRunFile, rebuildGeneration, type RunFile } from '../src/core/runfile/index.ts';
import { candidateGenome, replayCandidate } from '../src/core/runfile/replay.ts';
import {
  decodeWalkerLink,
  encodeWalkerLink,
  MAX_WALKER_LINK,
  walkerLinkOf,
  walkerLinkWithGenome,
  walkerRunFile,
  WalkerLinkError,
} from '../src/app/model/walker-link.ts';
import { deflateRaw } from '../src/app/share/deflate.ts';
import { encodeGenome } from '../src/core/runfile/codec.ts';
import { inProcess } from './replay-small-run.ts';

const read = (f: string): RunFile => parseRunFile(readFileSync(`examples/${f}`, 'utf8'), f);
const SHIPPED = ['walker.json', 'robust-walker.json', 'course-capture.json', 'course-walker.json', 'reach-walker.json'];

describe('walker links', () => {
  for (const file of SHIPPED) {
    it(`${file}: its best through a link and back is the same genome, task, engine and record`, async () => {
      const run = read(file);
      const { generation: g, candidate: c } = run.best[0];
      const value = await encodeWalkerLink(walkerLinkOf(run, g, c, file), deflateRaw);
      expect(value).toMatch(/^1\.[A-Za-z0-9_-]+$/);
      expect(value.length).toBeLessThan(MAX_WALKER_LINK);
      const back = walkerRunFile(await decodeWalkerLink(value, deflateRaw));
      expect(back.config.task).toEqual(run.config.task);
      expect(back.engine).toBe(run.engine);
      const genome = rebuildGeneration(back, 0)[0].genome;
      expect(encodeGenome(genome)).toBe(run.best[0].genome);
      const rec = back.generations[0];
      expect(rec.fitness[0]).toBe(run.generations[g].fitness[c]);
      expect(rec.stateHash[0]).toBe(run.generations[g].stateHash[c]);
      expect(candidateGenome(back, 0, 0).genomeSource).toBe('rebuilt');
    });
  }

  it("re-simulates from the link alone to the recorded fitness and trajectory hash (walker.json's best)", async () => {
    const run = read('walker.json');
    const { generation: g, candidate: c } = run.best[0];
    const back = walkerRunFile(
      await decodeWalkerLink(await encodeWalkerLink(walkerLinkOf(run, g, c, 'w'), deflateRaw), deflateRaw),
    );
    const o = await replayCandidate(back, 0, 0, inProcess);
    expect(o.verdict.label).toBe('reproduced bit-for-bit');
    expect(o.genomeSource).toBe('rebuilt');
    expect(o.result.stateHash).toBe(run.generations[g].stateHash[c]);
  });

  it("a candidate that is not its generation's best: from its rebuilt genome, with its own record", async () => {
    const run = read('walker.json');
    const g = 1,
      c = run.generations[1].stats.bestIndex === 3 ? 4 : 3;
    const genome = encodeGenome(rebuildGeneration(run, g)[c].genome);
    const back = walkerRunFile(
      await decodeWalkerLink(
        await encodeWalkerLink(walkerLinkWithGenome(run, g, c, 'x', genome), deflateRaw),
        deflateRaw,
      ),
    );
    expect(back.generations[0].fitness[0]).toBe(run.generations[g].fitness[c]);
    expect(encodeGenome(rebuildGeneration(back, 0)[0].genome)).toBe(genome);
    // Only kept genomes make a link without the log's rebuild.
    expect(() => walkerLinkOf(run, g, c, 'x')).toThrow(/kept verbatim/);
  });

  it('refuses, saying why: cut, changed, another version, a bad task, a wrong genome length, too long', async () => {
    const run = read('walker.json');
    const link = walkerLinkOf(run, run.best[0].generation, run.best[0].candidate, 'w');
    const value = await encodeWalkerLink(link, deflateRaw);
    await expect(decodeWalkerLink(value.slice(0, value.length / 2), deflateRaw)).rejects.toThrow(/cut or changed/);
    await expect(decodeWalkerLink('hello', deflateRaw)).rejects.toThrow(/not a walker link/);
    await expect(decodeWalkerLink(`9${value.slice(1)}`, deflateRaw)).rejects.toThrow(/newer than this page reads/);
    await expect(decodeWalkerLink('1.a+b', deflateRaw)).rejects.toThrow(WalkerLinkError);
    const badTask = await encodeWalkerLink({ ...link, task: { ...(link.task as object), stepHz: -1 } }, deflateRaw);
    await expect(decodeWalkerLink(badTask, deflateRaw).then(walkerRunFile)).rejects.toThrow(/walker\.task\.stepHz/);
    const short = await encodeWalkerLink({ ...link, genome: 'AAAAAA==' }, deflateRaw);
    await expect(decodeWalkerLink(short, deflateRaw).then(walkerRunFile)).rejects.toThrow(/genome|floats/);
    const extra = await encodeWalkerLink({ ...link, result: { ...link.result, fitness: -1 } }, deflateRaw);
    await expect(decodeWalkerLink(extra, deflateRaw)).rejects.toThrow(/walker\.result\.fitness/);
    // Incompressible noise in the name makes it too long for a link: refused when made.
    let noise = '';
    for (let i = 0, x = 1; i < 9000; i++) noise += String.fromCharCode(33 + ((x = (x * 48271) % 2147483647) % 90));
    await expect(encodeWalkerLink({ ...link, name: noise } as never, deflateRaw)).rejects.toThrow(
      /more than the 8,000/,
    );
  });
});
