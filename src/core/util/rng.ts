/**
 * Seeded pseudo-random numbers: sfc32 (Chris Doty-Humphrey's Small Fast Counting generator),
 * integer arithmetic only, so every JS engine produces the same sequence. Streams are named:
 * `streams(seed).get('mutation')` is independent of how many numbers 'selection' consumed,
 * which keeps a run reproducible when one operator changes how much randomness it uses.
 */
import { Hasher } from './hash.ts';

export class Rng {
  private a: number;
  private b: number;
  private c: number;
  private d: number;

  constructor(a: number, b: number, c: number, d: number) {
    this.a = a | 0;
    this.b = b | 0;
    this.c = c | 0;
    this.d = d | 0;
    // Discard the first outputs: sfc32 mixes its state over a few rounds.
    for (let i = 0; i < 12; i++) this.u32();
  }

  /** Derives a generator from a seed and a stream name (both hashed). */
  static from(seed: number | string, stream = ''): Rng {
    const h = new Hasher().string(String(seed)).string(stream).hex();
    const w = (i: number) => parseInt(h.slice(i, i + 8), 16) | 0;
    const h2 = new Hasher().string(stream).string(String(seed)).hex();
    const v = (i: number) => parseInt(h2.slice(i, i + 8), 16) | 0;
    return new Rng(w(0), w(8), v(0), v(8) | 1);
  }

  /** Uniform unsigned 32-bit integer. */
  u32(): number {
    const t = (((this.a + this.b) | 0) + this.d) | 0;
    this.d = (this.d + 1) | 0;
    this.a = this.b ^ (this.b >>> 9);
    this.b = (this.c + (this.c << 3)) | 0;
    this.c = (this.c << 21) | (this.c >>> 11);
    this.c = (this.c + t) | 0;
    return t >>> 0;
  }

  /** Uniform in [0, 1), 32 bits of resolution; exact in every engine. */
  float(): number {
    return this.u32() / 4294967296;
  }

  /** Uniform in [lo, hi). */
  range(lo: number, hi: number): number {
    return lo + (hi - lo) * this.float();
  }

  /** Uniform integer in [0, n), n >= 1 (rejection sampling: no modulo bias). */
  int(n: number): number {
    if (!(n >= 1) || n > 4294967296 || !Number.isInteger(n))
      throw new RangeError(`Rng.int: n must be an integer in [1, 2^32], got ${n}`);
    const limit = 4294967296 - (4294967296 % n);
    for (;;) {
      const x = this.u32();
      if (x < limit) return x % n;
    }
  }

  /** True with probability p. */
  chance(p: number): boolean {
    return this.float() < p;
  }

  /**
   * Approximately standard normal (Irwin–Hall: sum of 12 uniforms minus 6; mean 0, variance 1,
   * tails cut at ±6). Box–Muller would need Math.log/Math.cos, which are not bit-identical
   * across JS engines.
   */
  gaussian(): number {
    let s = 0;
    for (let i = 0; i < 12; i++) s += this.float();
    return s - 6;
  }
}
