/**
 * The "Play" toggle the replay and the live view show: enabled for a balance-controller
 * candidate whose genome is at hand, it pauses the view underneath, opens the page's play mode
 * (play-view.ts) on that genome, and resumes the view when play mode is left.
 */
import { STEERABLE_ENCODINGS } from '../../core/control/encodings.ts';
import { h } from '../ui/dom.ts';
import type { PlayRequest, PlayView } from './play-view.ts';

export interface PlayEntry {
  readonly button: HTMLButtonElement;
  /** The candidate Play would run (null: none yet, with why for the tooltip). */
  set(req: PlayRequest | null, why?: string): void;
}

const TITLE =
  'Play mode: run this genome live, with no end: push it, move its flag, set its speed (not a replay: nothing is recorded)';

export function playEntry(doc: Document, play: PlayView, hooks: { pause(): void; resume(): void }): PlayEntry {
  const button = h(doc, 'button', {
    type: 'button',
    class: 'play-entry',
    'data-testid': 'play-toggle',
    title: 'Play mode: waiting for the candidate',
    text: '▶ Play live',
  });
  button.disabled = true;
  let req: PlayRequest | null = null;
  button.addEventListener('click', () => {
    if (!req) return;
    hooks.pause();
    button.setAttribute('aria-pressed', 'true');
    void play.open(req, () => {
      button.setAttribute('aria-pressed', 'false');
      hooks.resume();
    });
  });
  return {
    button,
    set(r, why) {
      const ok = !!r && STEERABLE_ENCODINGS.includes(r.task.encoding.name);
      req = ok ? r : null;
      button.disabled = !ok;
      button.title = ok
        ? TITLE
        : r
          ? `Play mode needs the ${STEERABLE_ENCODINGS.join(' or ')} controller (this run uses "${r.task.encoding.name}")`
          : `Play mode: ${why ?? 'waiting for the candidate'}`;
    },
  };
}
