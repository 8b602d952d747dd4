/**
 * Pictures and videos of a 3D view, straight from its canvas: a PNG of the frame on screen, and
 * a WebM of a replay from its start to its end, recorded by the browser's MediaRecorder from
 * canvas.captureStream while the replay plays at the speed and with the camera it has on screen
 * (so the video lasts the replay's length / speed, in real time). Nothing here simulates: what is
 * recorded is what is drawn.
 */
import type { Playback } from '../model/playback.ts';

/** What is recorded: a canvas that a clock draws into every animation frame. */
export interface Recordable {
  readonly canvas: HTMLCanvasElement;
  readonly playback: Playback;
  /** Back to the first frame, playing. */
  restart(): void;
}

/** WebM types in the order tried (VP9 is sharper at the same size; every WebM player reads VP8). */
const WEBM_TYPES = ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm'];

/** The WebM type this browser records, or null when it records none (no MediaRecorder, no captureStream). */
export function webmType(canvas: HTMLCanvasElement): string | null {
  if (typeof MediaRecorder === 'undefined' || typeof canvas.captureStream !== 'function') return null;
  return WEBM_TYPES.find((t) => MediaRecorder.isTypeSupported(t)) ?? null;
}

/**
 * A MediaRecorder of the canvas's stream as WebM (`type`), not started; `done` gets the video once it
 * stops (or the browser's error), the stream's tracks stopped either way.
 */
function webmRecorder(
  canvas: HTMLCanvasElement,
  type: string,
  fps: number | undefined,
  done: (blob: Blob | null, error: Error | null) => void,
): MediaRecorder {
  const stream = canvas.captureStream(fps ?? 30);
  const recorder = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: 5_000_000 });
  const chunks: Blob[] = [];
  const stopTracks = () => {
    for (const t of stream.getTracks()) t.stop();
  };
  recorder.ondataavailable = (e) => {
    if (e.data.size > 0) chunks.push(e.data);
  };
  recorder.onstop = () => {
    stopTracks();
    done(new Blob(chunks, { type: 'video/webm' }), null);
  };
  recorder.onerror = (e) => {
    stopTracks();
    done(null, new Error(`the browser stopped the recording: ${String((e as ErrorEvent).message ?? e.type)}`));
  };
  return recorder;
}

/** Seconds of the replay from the start to its last frame at its speed: the video's length. */
export function recordingSeconds(pb: Playback): number {
  return (pb.lastFrame * pb.stepSeconds) / pb.speed;
}

/**
 * Records `target` from its first frame to its last as WebM, calling `progress` with the share
 * done (0-1) a few times a second. Rejects when the browser cannot record, or with an AbortError
 * when `signal` aborts (nothing is kept then).
 */
export function recordWebm(
  target: Recordable,
  opts: { fps?: number; progress?(done: number): void; signal?: AbortSignal } = {},
): Promise<Blob> {
  const type = webmType(target.canvas);
  if (!type)
    return Promise.reject(new Error('this browser cannot record a video of the view (no MediaRecorder for WebM)'));
  const pb = target.playback;
  return new Promise<Blob>((resolve, reject) => {
    let timer = 0;
    let aborted = false;
    // The video's frames carry wall-clock times: the replay's clock keeps wall time while it records.
    const maxRealDt = pb.maxRealDt;
    pb.maxRealDt = Infinity;
    const finish = () => {
      pb.maxRealDt = maxRealDt;
      clearInterval(timer);
    };
    const recorder = webmRecorder(target.canvas, type, opts.fps, (blob, error) => {
      finish();
      if (error) reject(error);
      else if (aborted) reject(new DOMException('the recording was cancelled', 'AbortError'));
      else resolve(blob!);
    });
    opts.signal?.addEventListener(
      'abort',
      () => {
        aborted = true;
        if (recorder.state !== 'inactive') recorder.stop();
        else {
          finish();
          for (const t of recorder.stream.getTracks()) t.stop();
          reject(new DOMException('the recording was cancelled', 'AbortError'));
        }
      },
      { once: true },
    );
    // The first frame at rest, drawn before the recording starts: the clock then runs from the
    // recording's own start (a first step would otherwise carry the wait since the last frame).
    target.restart();
    pb.paused = true;
    // (This callback begins after the view's own in the next frame, which draws the first pose.)
    requestAnimationFrame(() => {
      if (aborted) return;
      pb.paused = false;
      recorder.start(500);
      startWatch();
    });
    // The clock's end: its last frame drawn, then one more animation frame so it is in the video.
    const startWatch = () =>
      (timer = window.setInterval(() => {
        opts.progress?.(pb.lastFrame > 0 ? Math.min(1, pb.frame / pb.lastFrame) : 1);
        if (pb.frame >= pb.lastFrame && recorder.state === 'recording') {
          clearInterval(timer);
          requestAnimationFrame(() => recorder.state !== 'inactive' && recorder.stop());
        }
      }, 100));
  });
}

/**
 * A PNG of the canvas as the next frame draws it: taken in an animation frame that begins after
 * the view's own (which registered its callback first), so the drawing buffer holds the frame
 * (a WebGL canvas keeps no copy of it once it is on screen).
 */
export function snapshotPng(canvas: HTMLCanvasElement): Promise<Blob> {
  return snapshotSized(canvas).then((s) => s.blob);
}

/** snapshotPng, with the drawing buffer's size when it was taken (a view may change its resolution meanwhile). */
export function snapshotSized(canvas: HTMLCanvasElement): Promise<{ blob: Blob; width: number; height: number }> {
  return new Promise((resolve, reject) =>
    requestAnimationFrame(() => {
      const width = canvas.width,
        height = canvas.height;
      canvas.toBlob(
        (b) => (b ? resolve({ blob: b, width, height }) : reject(new Error('the browser gave no picture of the view'))),
        'image/png',
      );
    }),
  );
}

/** Hands `blob` to the browser as a download named `file`. */
export function download(doc: Document, blob: Blob, file: string): void {
  const url = URL.createObjectURL(blob);
  const a = doc.createElement('a');
  a.href = url;
  a.download = file;
  a.hidden = true;
  doc.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 60_000);
}

/** A file name part from free text: lower case letters, digits and dashes. */
export function slug(text: string): string {
  return (
    text
      .normalize('NFKD')
      .toLowerCase()
      .replace(/[^a-z0-9]+/g, '-')
      .replace(/^-+|-+$/g, '')
      .slice(0, 60) || 'ragdoll'
  );
}

/**
 * Records `canvas` as WebM from now until `stop` aborts (then it resolves with what was recorded)
 * or `maxSeconds` have passed: for a view with no end, such as play mode. `cancel` aborting
 * rejects with an AbortError and keeps nothing. `progress` gets the seconds recorded, a few
 * times a second. Real time: the video lasts as long as it was recorded.
 */
export function recordLiveWebm(
  canvas: HTMLCanvasElement,
  opts: { stop: AbortSignal; cancel?: AbortSignal; maxSeconds?: number; fps?: number; progress?(s: number): void },
): Promise<Blob> {
  const type = webmType(canvas);
  if (!type)
    return Promise.reject(new Error('this browser cannot record a video of the view (no MediaRecorder for WebM)'));
  const max = opts.maxSeconds ?? 120;
  return new Promise<Blob>((resolve, reject) => {
    let cancelled = false;
    const t0 = performance.now();
    const timer = window.setInterval(() => {
      const s = (performance.now() - t0) / 1000;
      opts.progress?.(s);
      if (s >= max && recorder.state === 'recording') recorder.stop();
    }, 250);
    const recorder = webmRecorder(canvas, type, opts.fps, (blob, error) => {
      clearInterval(timer);
      if (error) reject(error);
      else if (cancelled) reject(new DOMException('the recording was cancelled', 'AbortError'));
      else resolve(blob!);
    });
    const end = (cancel: boolean) => {
      cancelled ||= cancel;
      if (recorder.state !== 'inactive') recorder.stop();
    };
    opts.stop.addEventListener('abort', () => end(false), { once: true });
    opts.cancel?.addEventListener('abort', () => end(true), { once: true });
    recorder.start(500);
  });
}
