/** The farm's wire format without Redis: exact numbers, validation of jobs and results, URLs. */
import { describe, expect, it } from 'vitest';
import { parseRedisUrl } from '../src/farm/connection.ts';
import {
  encodeResult,
  fromWire,
  jobId,
  packGenomes,
  parseJobData,
  parseJobResult,
  PROTOCOL,
  toWire,
  unpackGenomes,
} from '../src/farm/protocol.ts';
import type { EvalResult } from '../src/sim/evaluate.ts';
import { emptyGaitReport } from '../src/core/fitness/gait-report.ts';

const result = (fitness: number, reach: number, steps: number): EvalResult => ({
  fitness,
  terms: { reach } as EvalResult['terms'],
  steps,
  stateHash: '0123456789abcdef',
  flags: { nonFinite: false, outOfArena: true },
  gait: emptyGaitReport(),
});

describe('farm protocol', () => {
  it('carries NaN, ±Infinity and -0 exactly through JSON', () => {
    for (const x of [NaN, Infinity, -Infinity, -0, 0.1 + 0.2, 5e-324])
      expect(Object.is(fromWire(JSON.parse(JSON.stringify(toWire(x)))), x)).toBe(true);
    // A result keeps every finite value exactly, -0 included.
    const sent = [result(0.1 + 0.2, 5e-324, 60), result(-0, -0, 0)];
    const wire = JSON.parse(
      JSON.stringify({ v: PROTOCOL, chunkHash: 'aaaaaaaaaaaaaaaa', worker: 'h:1', results: sent.map(encodeResult) }),
    );
    const got = parseJobResult(wire, { count: 2, chunkHash: 'aaaaaaaaaaaaaaaa' }, 'job x').results;
    for (let i = 0; i < sent.length; i++) {
      expect(Object.is(got[i].fitness, sent[i].fitness)).toBe(true);
      expect(Object.is(got[i].terms.reach, sent[i].terms.reach)).toBe(true);
      expect(Object.is(got[i].steps, sent[i].steps)).toBe(true);
      expect(got[i].flags).toEqual(sent[i].flags);
    }
  });

  it('refuses a result for other genomes, of the wrong count, or with a bad field, naming the worker', () => {
    const ok = {
      v: PROTOCOL,
      chunkHash: 'aaaaaaaaaaaaaaaa',
      worker: 'h:1',
      results: [encodeResult(result(0.5, 0.5, 60))],
    };
    expect(() => parseJobResult(ok, { count: 1, chunkHash: 'bbbbbbbbbbbbbbbb' }, 'job x')).toThrow(
      /job x: malformed result from h:1: it is for genomes hashing to aaaaaaaaaaaaaaaa/,
    );
    expect(() => parseJobResult(ok, { count: 2, chunkHash: 'aaaaaaaaaaaaaaaa' }, 'job x')).toThrow(
      /from h:1: 1 results for 2 genomes/,
    );
    const bad = { ...ok, results: [{ ...ok.results[0], fitness: 'lots' }] };
    expect(() => parseJobResult(bad, { count: 1, chunkHash: 'aaaaaaaaaaaaaaaa' }, 'job x')).toThrow(
      /job x: malformed result from h:1: result\.results\[0\]\.fitness/,
    );
  });

  it("bounds every number as the local evaluator makes it: finite fitness >= 0, finite terms with the task's names, whole steps within the episode", () => {
    const bounds = { count: 1, chunkHash: 'aaaaaaaaaaaaaaaa', terms: ['reach'], maxSteps: 60 };
    const wire = (r: EvalResult) =>
      JSON.parse(
        JSON.stringify({
          v: PROTOCOL,
          chunkHash: 'aaaaaaaaaaaaaaaa',
          worker: 'w\u001b[2J:1',
          results: [encodeResult(r)],
        }),
      );
    expect(parseJobResult(wire(result(0.5, 0.5, 60)), bounds, 'job x').results[0].fitness).toBe(0.5);
    expect(() => parseJobResult(wire(result(-5, 0.5, 60)), bounds, 'job x')).toThrow(
      'job x: malformed result from w\\x1b[2J:1: results[0].fitness: -5 is not a finite number >= 0',
    );
    expect(() => parseJobResult(wire(result(NaN, 0.5, 60)), bounds, 'job x')).toThrow(
      /results\[0\]\.fitness: NaN is not a finite number/,
    );
    expect(() => parseJobResult(wire(result(Infinity, 0.5, 60)), bounds, 'job x')).toThrow(
      /results\[0\]\.fitness: Infinity/,
    );
    expect(() => parseJobResult(wire(result(0.5, Infinity, 60)), bounds, 'job x')).toThrow(
      /results\[0\]\.terms\.reach: Infinity is not finite/,
    );
    expect(() => parseJobResult(wire(result(0.5, 0.5, 61)), bounds, 'job x')).toThrow(
      /results\[0\]\.steps: 61 is not a whole number of steps from 0 to 60/,
    );
    expect(() => parseJobResult(wire(result(0.5, 0.5, 1.5)), bounds, 'job x')).toThrow(/results\[0\]\.steps: 1\.5/);
    expect(() =>
      parseJobResult(wire(result(0.5, 0.5, 60)), { ...bounds, terms: ['reach', 'headHeight'] }, 'job x'),
    ).toThrow(/results\[0\]\.terms: has reach, the task's terms are reach, headHeight/);
  });

  it('validates job data field by field', () => {
    const job = {
      v: PROTOCOL,
      run: 'abc',
      island: 0,
      generation: 2,
      start: 4,
      count: 2,
      floats: 10,
      total: 6,
      chunkHash: 'aaaaaaaaaaaaaaaa',
      task: {},
      taskHash: 'bbbbbbbbbbbbbbbb',
      app: 'a@1',
      engine: 'e@1',
    };
    expect(parseJobData(job).count).toBe(2);
    expect(() => parseJobData({ ...job, count: -1 })).toThrow(/job\.count/);
    expect(() => parseJobData({ ...job, start: 5 })).toThrow(/start \+ count exceeds total/);
    expect(() => parseJobData({ ...job, run: '../../etc' })).toThrow(/job\.run/);
    expect(() => parseJobData({ ...job, extra: 1 })).toThrow(/extra/);
    expect(() => parseJobData('rm -rf /')).toThrow(/job/);
    // Protocol 3: a job may name one scenario of its task (at most 8 scenarios: 0-7); its id says which.
    expect(parseJobData({ ...job, scenario: 2 }).scenario).toBe(2);
    expect(parseJobData(job).scenario).toBeUndefined();
    expect(() => parseJobData({ ...job, scenario: 8 })).toThrow(/job\.scenario/);
    expect(() => parseJobData({ ...job, scenario: 1.5 })).toThrow(/job\.scenario/);
    expect(() => parseJobData({ ...job, v: PROTOCOL - 1 })).toThrow(/job\.v/);
    expect([jobId('abc', 0, 2, 4, 2), jobId('abc', 0, 2, 4, 1, 0), jobId('abc', 0, 2, 4, 1, 2)]).toEqual([
      'abc-0-2-4-2',
      'abc-0-2-4-1-s0',
      'abc-0-2-4-1-s2',
    ]);
  });

  it('packs genomes by bit pattern (NaN payloads and -0 survive)', () => {
    const g = new Float32Array([1, -0, 0.5, 0]);
    new Uint32Array(g.buffer)[3] = 0x7fc00123;
    const back = unpackGenomes(packGenomes([g, g], 4));
    expect(Array.from(new Uint32Array(back.buffer))).toEqual([
      ...new Uint32Array(g.buffer),
      ...new Uint32Array(g.buffer),
    ]);
    expect(() => packGenomes([g], 5)).toThrow(/genome 0 has 4 floats; this task needs 5/);
  });

  it('reads redis:// and rediss:// URLs, with passwords kept out of messages', () => {
    const plain = parseRedisUrl('redis://10.0.0.5', {});
    expect(plain.options).toMatchObject({ host: '10.0.0.5', port: 6379, db: 0, password: undefined, tls: undefined });
    const tls = parseRedisUrl('rediss://farm:s%40cret@redis.lab:7000/2', {});
    expect(tls.options).toMatchObject({
      host: 'redis.lab',
      port: 7000,
      db: 2,
      username: 'farm',
      password: 's@cret',
      tls: { servername: 'redis.lab' },
    });
    expect(tls.display).toBe('rediss://farm:***@redis.lab:7000/2');
    expect(parseRedisUrl('redis://h:1', { RAGDOLL_REDIS_PASSWORD: 'pw' }).options.password).toBe('pw');
    expect(() => parseRedisUrl('http://h:1', {})).toThrow(/not a Redis URL scheme/);
    expect(() => parseRedisUrl('localhost:6379', {})).toThrow(/not a Redis URL scheme|not a URL/);
  });
});
