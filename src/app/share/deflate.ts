/**
 * deflate-raw through the platform's CompressionStream (every current browser, Node 20): the
 * compression walker links use (model/walker-link.ts takes it as its `Deflate`).
 */
import type { Deflate } from '../model/walker-link.ts';

async function through(bytes: Uint8Array, stream: CompressionStream | DecompressionStream): Promise<Uint8Array> {
  const out = new Response(new Blob([bytes as BlobPart]).stream().pipeThrough(stream)).arrayBuffer();
  return new Uint8Array(await out);
}

export const deflateRaw: Deflate = {
  deflate: (bytes) => through(bytes, new CompressionStream('deflate-raw')),
  inflate: (bytes) => through(bytes, new DecompressionStream('deflate-raw')),
};
