/**
 * "Save picture" and "Record video" in play mode: a PNG of the frame on screen, and a WebM of the
 * live view from the click until "Stop recording" (or leaving play mode, which stops and saves
 * it; two minutes at most), as the replay's export does (canvas-export.ts). Play mode has no end,
 * so the video is as long as it was recorded, in real time. The file names say what is in them:
 * play mode, the walker, the simulated time (picture) or the video's length. Without a 3D view
 * (no WebGL) there is nothing to export and the buttons are not shown.
 */
import { errorText } from '../../core/util/error-text.ts';
import { h, toolButton } from '../ui/dom.ts';
import { download, recordLiveWebm, slug, snapshotSized, webmType } from './canvas-export.ts';

/** What play mode gives the export (structural: play-view.ts imports this module). */
export interface LiveSource {
  /** The drawn canvas, null without a 3D view. */
  canvas(): HTMLCanvasElement | null;
  /** What is played ("Watch a course · generation 26, candidate 21"). */
  label(): string;
  /** Simulated seconds of the episode on screen. */
  seconds(): number;
}

export interface PlayExport {
  /** Shows or hides the buttons (no 3D view: hidden). */
  setAvailable(on: boolean): void;
  /** Ends a recording under way and saves it (play mode is left). */
  stop(): void;
}

/** Longest video (s): a forgotten recording does not fill the memory. */
export const MAX_PLAY_VIDEO_SECONDS = 120;

export function mountPlayExport(doc: Document, row: HTMLElement, src: LiveSource): PlayExport {
  const still = toolButton(doc, 'Save picture', 'Download the frame on screen as a PNG picture', 'play-save-picture');
  const video = toolButton(
    doc,
    'Record video',
    `Record the view as a WebM video from now until you press Stop recording or leave play mode (${MAX_PLAY_VIDEO_SECONDS / 60} minutes at most)`,
    'play-record-video',
  );
  const status = h(doc, 'p', { class: 'play-export-status', 'data-testid': 'play-export-status', role: 'status' });
  row.append(still, video);
  row.after(status);
  const base = () => `play-${slug(src.label())}`;
  const say = (text: string) => (status.textContent = text);

  still.addEventListener('click', () => {
    const canvas = src.canvas();
    if (!canvas) return;
    const t = src.seconds().toFixed(2);
    // The size as taken: play mode lowers its resolution when it draws slowly.
    void snapshotSized(canvas).then(
      ({ blob, width, height }) => {
        const file = `${base()}-t${t}s.png`;
        download(doc, blob, file);
        say(`Saved the picture ${file} (${width} × ${height}).`);
      },
      (e) => say(`No picture: ${errorText(e)}.`),
    );
  });

  let recording: AbortController | null = null;
  const stop = () => recording?.abort();
  video.addEventListener('click', () => {
    if (recording) {
      stop();
      return;
    }
    const canvas = src.canvas();
    if (!canvas) return;
    if (!webmType(canvas)) {
      say('This browser cannot record a video of the view (it has no WebM MediaRecorder).');
      return;
    }
    const ctl = new AbortController();
    recording = ctl;
    const name = base();
    const t0 = performance.now();
    video.textContent = 'Stop recording';
    video.dataset.state = 'recording';
    say('Recording … 0 s');
    recordLiveWebm(canvas, {
      stop: ctl.signal,
      maxSeconds: MAX_PLAY_VIDEO_SECONDS,
      progress: (s) => {
        say(`Recording … ${s.toFixed(0)} s (press Stop recording to save it)`);
      },
    })
      .then(
        (blob) => {
          const seconds = (performance.now() - t0) / 1000;
          const file = `${name}-${seconds.toFixed(0)}s.webm`;
          download(doc, blob, file);
          say(`Saved the video ${file} (${seconds.toFixed(1)} s, ${(blob.size / 1e6).toFixed(1)} MB).`);
        },
        (e) => say(`No video: ${errorText(e)}.`),
      )
      .finally(() => {
        if (recording === ctl) recording = null;
        video.textContent = 'Record video';
        video.dataset.state = 'idle';
      });
  });

  return {
    setAvailable(on) {
      still.hidden = video.hidden = !on;
      if (!on) status.textContent = '';
    },
    stop,
  };
}
