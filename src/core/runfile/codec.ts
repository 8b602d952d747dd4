/**
 * Genomes as text: base64 (RFC 4648, with padding) of their float32 values in little-endian
 * byte order. Written by hand because the pure core has neither Buffer nor btoa; the bytes go
 * through a DataView with explicit little-endian access, so the text is the same on every
 * machine, and through the 32-bit patterns, so every bit (even of -0) survives.
 */
import { RunFileError } from './types.ts';

const ALPHABET = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';
const DECODE = new Int16Array(128).fill(-1);
for (let i = 0; i < ALPHABET.length; i++) DECODE[ALPHABET.charCodeAt(i)] = i;

export function bytesToBase64(bytes: Uint8Array): string {
  const parts: string[] = [];
  const chunk: number[] = [];
  const n = bytes.length;
  for (let i = 0; i < n; i += 3) {
    const b0 = bytes[i],
      b1 = i + 1 < n ? bytes[i + 1] : 0,
      b2 = i + 2 < n ? bytes[i + 2] : 0;
    chunk.push(
      ALPHABET.charCodeAt(b0 >> 2),
      ALPHABET.charCodeAt(((b0 & 3) << 4) | (b1 >> 4)),
      i + 1 < n ? ALPHABET.charCodeAt(((b1 & 15) << 2) | (b2 >> 6)) : 61,
      i + 2 < n ? ALPHABET.charCodeAt(b2 & 63) : 61,
    );
    // Bounded chunks: String.fromCharCode with huge argument lists overflows the stack.
    if (chunk.length >= 8192) {
      parts.push(String.fromCharCode(...chunk));
      chunk.length = 0;
    }
  }
  parts.push(String.fromCharCode(...chunk));
  return parts.join('');
}

export function base64ToBytes(s: string, where = 'base64'): Uint8Array {
  if (typeof s !== 'string') throw new RunFileError(`${where}: expected a base64 string`);
  if (s.length % 4 !== 0)
    throw new RunFileError(`${where}: base64 length ${s.length} is not a multiple of 4 (truncated?)`);
  let pad = 0;
  if (s.length > 0 && s[s.length - 1] === '=') pad = s[s.length - 2] === '=' ? 2 : 1;
  const out = new Uint8Array((s.length / 4) * 3 - pad);
  let o = 0;
  for (let i = 0; i < s.length; i += 4) {
    let v = 0;
    for (let j = 0; j < 4; j++) {
      const pos = i + j;
      const c = s.charCodeAt(pos);
      let d = c < 128 ? DECODE[c] : -1;
      if (c === 61 && pos >= s.length - pad) d = 0;
      if (d < 0)
        throw new RunFileError(`${where}: invalid base64 character ${JSON.stringify(s[pos])} at offset ${pos}`);
      v = (v << 6) | d;
    }
    out[o++] = (v >> 16) & 255;
    if (o < out.length) out[o++] = (v >> 8) & 255;
    if (o < out.length) out[o++] = v & 255;
  }
  return out;
}

export function encodeGenome(g: Float32Array): string {
  const bits = new Uint32Array(g.buffer, g.byteOffset, g.length);
  const bytes = new Uint8Array(g.length * 4);
  const view = new DataView(bytes.buffer);
  for (let i = 0; i < bits.length; i++) view.setUint32(i * 4, bits[i], true);
  return bytesToBase64(bytes);
}

export function decodeGenome(s: string, where = 'genome'): Float32Array {
  const bytes = base64ToBytes(s, where);
  if (bytes.length % 4 !== 0)
    throw new RunFileError(`${where}: ${bytes.length} bytes is not a whole number of float32 values`);
  const out = new Float32Array(bytes.length / 4);
  const bits = new Uint32Array(out.buffer);
  const view = new DataView(bytes.buffer);
  for (let i = 0; i < bits.length; i++) bits[i] = view.getUint32(i * 4, true);
  return out;
}
