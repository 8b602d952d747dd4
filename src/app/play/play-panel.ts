/**
 * Play mode's overlay: the title and its "not a replay" label, the stage the 3D view is drawn in,
 * and the side panel (status, rates, push settings and buttons, target speed, reset, scenario,
 * how to play). Only the DOM: what the buttons do is the view's (play-view.ts), passed in.
 */
import type { TaskConfig } from '../../core/task.ts';
import type { PlayFrame } from '../../workers/play-api.ts';
import type { PlayClock } from '../model/play-clock.ts';
import { h } from '../ui/dom.ts';

/** The page's default push: SIMBICON's walkers took 350 N for 0.2 s; 150 N is the least asked of a walker. */
export const DEFAULT_PUSH_NEWTONS = 200;
export const DEFAULT_PUSH_SECONDS = 0.2;
/** A drag pushes with this many newtons per metre dragged, up to MAX_DRAG_NEWTONS. */
export const NEWTONS_PER_METRE = 400;
export const MAX_DRAG_NEWTONS = 1500;
/** An arrow key moves the flag this far (m). */
export const FLAG_STEP = 0.5;

export type PushSide = 'behind' | 'left' | 'right';

export interface PanelActions {
  leave(): void;
  pushFrom(side: PushSide): void;
  /** The target speed setting changed (speed(): its value). */
  speedChanged(): void;
  reset(): void;
  flagBack(): void;
  scenario(index: number): void;
}

export class PlayPanel {
  readonly el: HTMLElement;
  /** Where the 3D view's canvas goes. */
  readonly stage: HTMLElement;
  readonly status: HTMLElement;
  readonly rate: HTMLElement;
  readonly slow: HTMLElement;
  readonly error: HTMLElement;
  readonly noView: HTMLElement;
  /** The export buttons' row (export/play-export.ts fills it). */
  readonly tools: HTMLElement;
  private readonly title: HTMLElement;
  private readonly newtons: HTMLInputElement;
  private readonly seconds: HTMLInputElement;
  private readonly speedOn: HTMLInputElement;
  private readonly speedIn: HTMLInputElement;
  private readonly speedOut: HTMLElement;
  private readonly scenarioSel: HTMLSelectElement;
  private readonly scenarioLabel: HTMLElement;
  /** The help's list (set by help(); without a 3D view it names only the buttons and keys). */
  private helpList!: HTMLElement;
  private helpNote!: HTMLElement;

  constructor(
    private readonly doc: Document,
    act: PanelActions,
  ) {
    const d = doc;
    const button = (props: Record<string, string>, text: string, onClick: () => void) => {
      const b = h(d, 'button', { type: 'button', ...props }, text);
      b.addEventListener('click', onClick);
      return b;
    };
    const out = (cls: string, testid: string, role?: string) => {
      const p = h(d, 'p', { class: cls, 'data-testid': testid, role });
      return p;
    };
    this.title = h(d, 'h2', { class: 'replay-title' });
    this.status = out('play-status', 'play-status', 'status');
    this.rate = out('play-rate', 'play-rate');
    this.slow = out('play-slow', 'play-slow', 'alert');
    this.error = out('play-error', 'play-error', 'alert');
    this.noView = out('play-slow', 'play-no-view');
    this.slow.hidden = this.error.hidden = this.noView.hidden = true;

    const number = (min: string, max: string, step: string, value: number, testid: string, label: string) =>
      h(d, 'input', {
        type: 'number',
        min,
        max,
        step,
        value: String(value),
        'data-testid': testid,
        'aria-label': label,
      });
    this.newtons = number('10', '1500', '10', DEFAULT_PUSH_NEWTONS, 'play-newtons', 'Push force (N)');
    this.seconds = number('0.05', '1', '0.05', DEFAULT_PUSH_SECONDS, 'play-seconds', 'Push duration (s)');
    const pushBtn = (side: PushSide, text: string, title: string) =>
      button({ 'data-testid': `play-push-${side}`, title }, text, () => act.pushFrom(side));

    this.speedOn = h(d, 'input', { type: 'checkbox', 'data-testid': 'play-speed-on' });
    this.speedIn = h(d, 'input', {
      type: 'range',
      min: '0',
      max: '2',
      step: '0.05',
      value: '1',
      'data-testid': 'play-speed',
      'aria-label': 'Target speed (m/s)',
    });
    this.speedOut = h(d, 'output', { 'data-testid': 'play-speed-value' });
    const onSpeed = () => {
      this.showSpeed();
      act.speedChanged();
    };
    this.speedOn.addEventListener('change', onSpeed);
    this.speedIn.addEventListener('input', onSpeed);
    this.scenarioSel = h(d, 'select', { 'data-testid': 'play-scenario', 'aria-label': 'Scenario' });
    this.scenarioSel.addEventListener('change', () => act.scenario(Number(this.scenarioSel.value)));
    this.scenarioLabel = h(d, 'label', {}, 'Scenario ', this.scenarioSel);

    const leave = button(
      { 'data-testid': 'play-leave', title: 'Leave play mode and return to where you were (Esc)' },
      'Leave play mode',
      act.leave,
    );
    const reset = button(
      { 'data-testid': 'play-reset', title: "Back to the start: the spawn pose, the task's flag and speed (R)" },
      'Reset',
      act.reset,
    );
    const flagBack = button(
      { 'data-testid': 'play-flag-back', title: 'Put the flag back where the task has it' },
      'Flag back',
      act.flagBack,
    );
    const label = h(
      d,
      'span',
      {
        class: 'play-label',
        'data-testid': 'play-label',
        title:
          'Simulated now, in a worker of this page, from what you do: not a replay, not checked against any record, and never saved',
      },
      'LIVE · play mode · not a replay',
    );
    const row = (...children: Node[]) => h(d, 'div', { class: 'play-row' }, ...children);
    const side = h(
      d,
      'div',
      { class: 'replay-side play-side' },
      this.status,
      this.rate,
      this.noView,
      this.slow,
      this.error,
      this.scenarioLabel,
      h(d, 'h3', { text: 'Push the pelvis' }),
      row(h(d, 'label', {}, 'force ', this.newtons, ' N'), h(d, 'label', {}, 'for ', this.seconds, ' s')),
      row(
        pushBtn('behind', 'From behind (Space)', 'Push the pelvis forward, from behind'),
        pushBtn('left', 'From the left', 'Push the pelvis toward its right'),
        pushBtn('right', 'From the right', 'Push the pelvis toward its left'),
      ),
      h(d, 'h3', { text: 'Target speed' }),
      row(
        h(d, 'label', { title: "Off: the genome's own pace (no speed regulation)" }, this.speedOn, ' regulate'),
        this.speedIn,
        this.speedOut,
      ),
      row(reset, flagBack),
      (this.tools = h(d, 'div', { class: 'play-row play-tools' })),
      this.help(),
    );
    this.stage = h(d, 'div', { class: 'replay-stage' });
    this.el = h(
      d,
      'div',
      { class: 'replay-overlay play-overlay', 'data-testid': 'play-view', role: 'dialog', 'aria-label': 'Play mode' },
      h(d, 'div', { class: 'replay-head' }, h(d, 'div', { class: 'play-title' }, this.title, label), leave),
      h(d, 'div', { class: 'replay-body' }, this.stage, side),
    );
    this.el.hidden = true;
    d.body.append(this.el);
  }

  private help(): HTMLElement {
    const d = this.doc;
    const kbd = (text: string) => h(d, 'kbd', { text });
    const item = (head: string, ...rest: (Node | string)[]) => h(d, 'li', {}, h(d, 'b', { text: head }), ...rest);
    return h(
      d,
      'div',
      { class: 'play-help', 'data-testid': 'play-help' },
      h(d, 'h3', { text: 'How to play' }),
      (this.helpList = h(
        d,
        'ul',
        {},
        item(
          'Push: ',
          `drag from a body part; the push follows the drag (${NEWTONS_PER_METRE} N per metre, up to ${MAX_DRAG_NEWTONS} N) and acts for the duration below. A click on a part pushes it with the force below, away from you. `,
          kbd('Space'),
          ' pushes the pelvis from behind.',
        ),
        item(
          'Flag: ',
          'drag the flag (its pole or its disc), or move it with the ',
          kbd('←'),
          kbd('↑'),
          kbd('→'),
          kbd('↓'),
          ` keys (${FLAG_STEP} m a press, as seen from the camera): the controller turns and walks there.`,
        ),
        item('Camera: ', 'drag empty space to orbit, right-drag to pan, scroll to zoom; it follows the walker.'),
        h(d, 'li', {}, kbd('R'), ' resets, ', kbd('Esc'), ' leaves play mode.'),
      )),
      (this.helpNote = h(d, 'p', {
        class: 'note',
        text: 'Pushes are drawn as red arrows at the part while they act. What happens here is simulated live and is not recorded: the run is not changed.',
      })),
    );
  }

  /** Shows play mode on `label`, its scenarios listed (the picker only when there are several). */
  open(label: string, scenarios: readonly string[], scenario: number): void {
    this.el.hidden = false;
    this.title.textContent = `Play · ${label}`;
    this.scenarioLabel.hidden = scenarios.length < 2;
    this.scenarioSel.replaceChildren(
      ...scenarios.map((n, i) => h(this.doc, 'option', { value: String(i), text: `${i} · ${n}` })),
    );
    this.scenarioSel.value = String(scenario);
  }

  close(): void {
    this.el.hidden = true;
  }

  /** The push set below (out-of-range values: the defaults). */
  pushForce(): { newtons: number; seconds: number } {
    const n = Number(this.newtons.value),
      s = Number(this.seconds.value);
    return {
      newtons: n >= 10 && n <= MAX_DRAG_NEWTONS ? n : DEFAULT_PUSH_NEWTONS,
      seconds: s > 0 && s <= 1 ? s : DEFAULT_PUSH_SECONDS,
    };
  }

  /** The target speed (m/s), null: the genome's own pace. */
  speed(): number | null {
    return this.speedOn.checked ? Number(this.speedIn.value) : null;
  }

  /** Puts the target speed setting at a task's (undefined: unregulated). */
  setSpeed(v: number | undefined): void {
    this.speedOn.checked = v !== undefined;
    this.speedIn.value = String(v ?? 1);
    this.showSpeed();
  }

  private showSpeed(): void {
    this.speedIn.disabled = !this.speedOn.checked;
    this.speedOut.textContent = this.speedOn.checked ? `${Number(this.speedIn.value).toFixed(2)} m/s` : 'its own pace';
  }

  /** Play mode could not go on: says why. */
  fail(message: string): void {
    this.error.hidden = false;
    this.error.textContent = `Play mode could not go on: ${message}`;
    this.status.textContent = 'stopped';
  }

  /**
   * Without a 3D view: the stage says why there is nothing to see (not a black pane), and the help
   * names only what works without it (the buttons and keys; nothing to drag).
   */
  showNoView(why: string): void {
    this.noView.hidden = false;
    this.noView.textContent = `No 3D view: WebGL could not start here (${why}). The walker is still simulated live: push it with the buttons or Space, move its flag with the arrow keys (as seen from behind it); the status beside says where it is and whether it is up.`;
    if (this.noView.parentElement !== this.stage) {
      this.stage.classList.add('play-stage-no-view');
      this.stage.append(this.noView);
    }
    const d = this.doc;
    const kbd = (text: string) => h(d, 'kbd', { text });
    const item = (head: string, ...rest: (Node | string)[]) => h(d, 'li', {}, h(d, 'b', { text: head }), ...rest);
    this.helpList.replaceChildren(
      item(
        'Push: ',
        'the buttons above push the pelvis with the force and duration set there; ',
        kbd('Space'),
        ' pushes it from behind.',
      ),
      item(
        'Flag: ',
        kbd('←'),
        kbd('↑'),
        kbd('→'),
        kbd('↓'),
        ` move it ${FLAG_STEP} m a press, as seen from behind the walker; Flag back puts it where the task has it.`,
      ),
      h(d, 'li', {}, kbd('R'), ' resets, ', kbd('Esc'), ' leaves play mode.'),
    );
    this.helpNote.textContent = 'What happens here is simulated live and is not recorded: the run is not changed.';
  }

  /** Where the walker is: time, upright or fallen, the waypoint it heads for, the flag, the pushes. */
  showStatus(f: PlayFrame, t: TaskConfig, flag: { x: number; z: number }, pushes: number): void {
    const state = f.fallen ? 'fallen: press Reset (R)' : 'upright';
    const w = t.waypoints;
    const zone = w && f.zone < w.length ? ` · heading for waypoint ${f.zone + 1} of ${w.length}` : '';
    const at = `flag at (${flag.x.toFixed(1)}, ${flag.z.toFixed(1)})`;
    this.status.textContent = `t = ${(f.step / t.stepHz).toFixed(1)} s · ${state}${zone} · ${at} · ${pushes} push${pushes === 1 ? '' : 'es'}`;
    this.el.dataset.state = f.fallen ? 'fallen' : 'upright';
  }

  /** The drawing rate (`resolution` null: no 3D view), the share of real time, and whether the machine keeps up. */
  showRates(clock: PlayClock, resolution: string | null): void {
    const drawing = resolution === null ? '' : `drawing ${clock.fps.toFixed(0)} fps${resolution} · `;
    this.rate.textContent = `${drawing}simulating at ${(clock.realTime * 100).toFixed(0)} % of real time`;
    const slow = clock.slowText(performance.now(), resolution !== null);
    this.slow.hidden = slow === null;
    if (slow !== null) this.slow.textContent = slow;
  }
}
