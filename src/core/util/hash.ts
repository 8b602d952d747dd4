/**
 * Small, fast, non-cryptographic 64-bit hash (two independent 32-bit lanes of a
 * murmur3-style mix) over 32-bit words. Integer-only arithmetic (`Math.imul`, shifts),
 * so it is bit-identical in every JS engine. Used for trajectory hashes (float bits of
 * body states) and genome hashes in run files.
 */
export class Hasher {
  private h1 = 0x9e3779b9 | 0;
  private h2 = 0x85ebca6b | 0;
  private readonly f32 = new Float32Array(1);
  private readonly u32 = new Uint32Array(this.f32.buffer);

  /** Mixes one 32-bit word. */
  word(w: number): this {
    let k = Math.imul(w | 0, 0xcc9e2d51);
    k = (k << 15) | (k >>> 17);
    k = Math.imul(k, 0x1b873593);
    this.h1 ^= k;
    this.h1 = (this.h1 << 13) | (this.h1 >>> 19);
    this.h1 = (Math.imul(this.h1, 5) + 0xe6546b64) | 0;
    let j = Math.imul(w | 0, 0x85ebca77);
    j = (j << 13) | (j >>> 19);
    j = Math.imul(j, 0xc2b2ae3d);
    this.h2 ^= j;
    this.h2 = (this.h2 << 17) | (this.h2 >>> 15);
    this.h2 = (Math.imul(this.h2, 9) + 0x165667b1) | 0;
    return this;
  }

  /** Mixes the float32 bit pattern of x (x is rounded to float32 first). */
  f32bits(x: number): this {
    this.f32[0] = x;
    return this.word(this.u32[0]);
  }

  /** Mixes every float32 of an array, by bit pattern. */
  floats(a: Float32Array): this {
    const u = new Uint32Array(a.buffer, a.byteOffset, a.length);
    for (let i = 0; i < u.length; i++) this.word(u[i]);
    return this.word(a.length);
  }

  /** Mixes the UTF-16 code units of a string. */
  string(s: string): this {
    for (let i = 0; i < s.length; i++) this.word(s.charCodeAt(i));
    return this.word(s.length);
  }

  /** 16 hex digits. */
  hex(): string {
    const fin = (h: number) => {
      h ^= h >>> 16;
      h = Math.imul(h, 0x85ebca6b);
      h ^= h >>> 13;
      h = Math.imul(h, 0xc2b2ae35);
      h ^= h >>> 16;
      return (h >>> 0).toString(16).padStart(8, '0');
    };
    return fin(this.h1 ^ this.h2) + fin(this.h2 + Math.imul(this.h1, 3));
  }
}

export function hashFloats(a: Float32Array): string {
  return new Hasher().floats(a).hex();
}

export function hashString(s: string): string {
  return new Hasher().string(s).hex();
}
