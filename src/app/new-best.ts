/**
 * The "new best" moment in the live view: when a completed generation beats the run's record
 * (model/record-cue.ts), a banner over the view says so with the new figure for a few seconds.
 * It is a polite live region (read out without taking focus) and never blocks a click. The
 * region stays in the page and is emptied rather than hidden, so assistive technology keeps
 * watching it; the stylesheet hides it while empty.
 */
import { newBestOf, type NewBest } from './model/record-cue.ts';
import { fmtFitness } from './status.ts';

/** How long the banner stays (ms of wall time: a display matter, nothing is computed from it). */
const SHOW_MS = 4000;

export class NewBestCue {
  /** Cues given since the page loaded, latest last (the test hook reads them). */
  readonly given: NewBest[] = [];
  private timer: ReturnType<typeof setTimeout> | null = null;

  constructor(private readonly banner: HTMLElement) {}

  /** After a generation completes: the run's generations so far. */
  update(generations: readonly { stats: { best: number } }[]): void {
    const cue = newBestOf(generations);
    if (!cue) return;
    this.given.push(cue);
    this.banner.textContent = `New best: ${fmtFitness(cue.best)} in generation ${cue.generation} (the record was ${fmtFitness(cue.previous)})`;
    // Restart the fade-in for back-to-back records.
    this.banner.classList.remove('new-best-in');
    void this.banner.offsetWidth;
    this.banner.classList.add('new-best-in');
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = setTimeout(() => {
      this.banner.textContent = '';
      this.timer = null;
    }, SHOW_MS);
  }

  /** A new run: no banner from the previous one. */
  clear(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
    this.banner.textContent = '';
  }
}
