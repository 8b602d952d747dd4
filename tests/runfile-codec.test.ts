import { describe, expect, it } from 'vitest';
import { base64ToBytes, bytesToBase64, decodeGenome, encodeGenome } from '../src/core/runfile/codec.ts';
import { RunFileError } from '../src/core/runfile/types.ts';
import { Rng } from '../src/core/util/rng.ts';

describe('genome codec', () => {
  it('writes little-endian float32 bytes as standard base64', () => {
    // 1.0f = 0x3f800000 -> bytes 00 00 80 3f; -2.0f = 0xc0000000 -> 00 00 00 c0
    expect(encodeGenome(new Float32Array([1]))).toBe('AACAPw==');
    expect(encodeGenome(new Float32Array([1, -2]))).toBe('AACAPwAAAMA=');
    expect(encodeGenome(new Float32Array(0))).toBe('');
  });

  it('matches Node Buffer base64 for every padding length', () => {
    const rng = Rng.from(1, 'test');
    for (let n = 0; n < 40; n++) {
      const bytes = Uint8Array.from({ length: n }, () => rng.int(256));
      const ref = Buffer.from(bytes).toString('base64');
      expect(bytesToBase64(bytes)).toBe(ref);
      expect(Array.from(base64ToBytes(ref))).toEqual(Array.from(bytes));
    }
  });

  it('round-trips every bit pattern, including -0, subnormals, NaN payloads', () => {
    const g = new Float32Array(5000);
    const bits = new Uint32Array(g.buffer);
    const rng = Rng.from(2, 'test');
    for (let i = 0; i < bits.length; i++) bits[i] = rng.u32();
    bits[0] = 0x80000000;
    bits[1] = 0x00000001;
    bits[2] = 0x7fc00001;
    bits[3] = 0xffffffff;
    const back = decodeGenome(encodeGenome(g));
    expect(Array.from(new Uint32Array(back.buffer))).toEqual(Array.from(bits));
  });

  it('encodes a subarray view by its own elements', () => {
    const g = new Float32Array([9, 1, -2, 9]);
    expect(encodeGenome(g.subarray(1, 3))).toBe('AACAPwAAAMA=');
  });

  it('refuses malformed base64 with the position of the problem', () => {
    expect(() => decodeGenome('AACAPw=')).toThrow('not a multiple of 4');
    expect(() => decodeGenome('AAC!Pw==')).toThrow('invalid base64 character "!" at offset 3');
    expect(() => decodeGenome('AA=APw==')).toThrow('at offset 2');
    expect(() => decodeGenome('AACA')).toThrow('3 bytes is not a whole number of float32 values');
    expect(() => decodeGenome('AACAP', 'best[0].genome')).toThrow(RunFileError);
  });
});
