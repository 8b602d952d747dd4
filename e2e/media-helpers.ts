// Reading exported media back in the tests: a PNG's size, a WebM's duration and first frame.
import { expect } from '@playwright/test';

/** A PNG's width and height (its IHDR chunk). */
export function pngSize(bytes: Buffer): { width: number; height: number } {
  expect(bytes.subarray(1, 4).toString('latin1')).toBe('PNG');
  return { width: bytes.readUInt32BE(16), height: bytes.readUInt32BE(20) };
}

/**
 * In the page: a WebM's duration as a <video> reads it (MediaRecorder writes none in the header,
 * so the video is seeked past its end first, which makes the browser find it), and its first frame as a PNG.
 */
export const READ_VIDEO = async (b64: string) => {
  const bytes = Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0));
  const v = document.createElement('video');
  v.muted = true;
  v.src = URL.createObjectURL(new Blob([bytes], { type: 'video/webm' }));
  await new Promise<void>((ok, bad) => {
    v.onloadedmetadata = () => ok();
    v.onerror = () => bad(new Error(`the video does not load: ${v.error?.message ?? v.error?.code}`));
  });
  if (!Number.isFinite(v.duration)) {
    await new Promise<void>((ok) => {
      v.ondurationchange = () => Number.isFinite(v.duration) && ok();
      v.currentTime = 1e9;
    });
  }
  const duration = v.duration;
  await new Promise<void>((ok) => {
    v.onseeked = () => ok();
    v.currentTime = 0.05;
  });
  const c = document.createElement('canvas');
  c.width = v.videoWidth;
  c.height = v.videoHeight;
  c.getContext('2d')!.drawImage(v, 0, 0);
  return { duration, width: v.videoWidth, height: v.videoHeight, firstFrame: c.toDataURL('image/png') };
};
