/**
 * "Save picture" and "Record video" in the replay's tools row: a PNG of the frame on screen and a
 * WebM of the candidate from its start to its end at the replay's speed, with its camera as it
 * moves on screen (canvas-export.ts). The file names say what is in them: the run, generation,
 * candidate, and the speed (video) or time (picture). A new selection or closing the replay
 * cancels a recording under way.
 */
import type { ReplayView } from '../replay/replay-view.ts';
import type { Notice } from '../share/notice.ts';
import { errorText } from '../runs/messages.ts';
import { toolButton } from '../ui/dom.ts';
import { download, recordingSeconds, recordWebm, slug, snapshotPng, webmType } from './canvas-export.ts';

export function mountReplayExport(view: ReplayView, notice: Notice): void {
  const doc = view.el.ownerDocument;
  const still = toolButton(doc, 'Save picture', 'Download the frame on screen as a PNG picture', 'save-picture');
  const video = toolButton(
    doc,
    'Record video',
    "Record this candidate from start to end as a WebM video, at the replay's speed and with its camera as on screen (it takes the replay's length / speed)",
    'record-video',
  );
  const bar = doc.createElement('progress');
  bar.max = 1;
  bar.value = 0;
  bar.hidden = true;
  bar.dataset.testid = 'video-progress';
  bar.setAttribute('aria-label', 'Recording');
  view.tools.append(still, video, bar);

  /** What the files are named after: "<run>-gen<g>-cand<c>". */
  const base = () => {
    const s = view.shown;
    return s ? `${slug(s.run.name)}-gen${s.generation}-cand${s.candidate}` : 'ragdoll-replay';
  };

  still.addEventListener('click', () => {
    const scene = view.scene;
    if (!scene) return;
    const t = scene.playback.time.toFixed(2);
    void snapshotPng(scene.canvas).then(
      (blob) => {
        const file = `${base()}-t${t}s.png`;
        download(doc, blob, file);
        notice.show('success', `Saved the picture ${file} (${scene.canvas.width} × ${scene.canvas.height}).`, view);
      },
      (e) => notice.show('error', `No picture: ${errorText(e)}.`, view),
    );
  });

  let recording: AbortController | null = null;
  const cancel = () => recording?.abort();
  view.el.addEventListener('replay-select', cancel);
  view.el.addEventListener('replay-close', cancel);
  video.addEventListener('click', () => {
    if (recording) {
      cancel();
      return;
    }
    const scene = view.scene;
    if (!scene || !view.shown) return;
    if (!webmType(scene.canvas)) {
      notice.show('error', 'This browser cannot record a video of the view (it has no WebM MediaRecorder).', view);
      return;
    }
    const pb = scene.playback;
    const speed = pb.speed;
    const seconds = recordingSeconds(pb);
    const file = `${base()}-${speed}x.webm`;
    const abort = new AbortController();
    recording = abort;
    video.textContent = 'Stop recording';
    video.dataset.state = 'recording';
    bar.hidden = false;
    bar.value = 0;
    notice.show('info', `Recording ${file}: ${seconds.toFixed(1)} s at ${speed}x …`, view);
    recordWebm(
      { canvas: scene.canvas, playback: pb, restart: () => scene.restart() },
      { signal: abort.signal, progress: (d) => (bar.value = d) },
    )
      .then(
        (blob) => {
          download(doc, blob, file);
          notice.show(
            'success',
            `Saved the video ${file} (${seconds.toFixed(1)} s, ${(blob.size / 1e6).toFixed(1)} MB).`,
            view,
          );
        },
        (e) => {
          if ((e as Error).name !== 'AbortError') notice.show('error', `No video: ${errorText(e)}.`, view);
          else if (!view.el.hidden) notice.show('info', 'Recording cancelled: nothing was saved.', view);
        },
      )
      .finally(() => {
        if (recording === abort) recording = null;
        video.textContent = 'Record video';
        video.dataset.state = 'idle';
        bar.hidden = true;
      });
  });
}
