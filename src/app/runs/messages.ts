/**
 * The runs panel's message area: one visible line for errors (which stay until replaced or
 * dismissed: a refused import or a storage error must not flash by), successes and questions.
 */
import { dismissButton } from '../dismiss.ts';

export type MessageKind = 'error' | 'info' | 'success';

export interface MessageArea {
  readonly el: HTMLElement;
  show(kind: MessageKind, text: string): void;
  /** Shows `text` with one button per choice; resolves with the chosen value. */
  ask<T>(text: string, choices: { label: string; value: T }[]): Promise<T>;
  clear(): void;
}

export function createMessageArea(doc: Document): MessageArea {
  const el = doc.createElement('div');
  el.className = 'runs-message';
  el.dataset.testid = 'runs-message';
  el.setAttribute('role', 'status');
  el.setAttribute('aria-live', 'polite');
  el.hidden = true;
  let pending: ((v: unknown) => void) | null = null;
  let pendingDefault: unknown = undefined;

  const settle = () => {
    if (pending) {
      const p = pending;
      pending = null;
      p(pendingDefault);
    }
  };
  const render = (kind: MessageKind, text: string) => {
    el.replaceChildren();
    el.hidden = false;
    el.dataset.kind = kind;
    el.setAttribute('role', kind === 'error' ? 'alert' : 'status');
    const span = doc.createElement('span');
    span.className = 'runs-message-text';
    span.textContent = text;
    el.append(span);
  };

  return {
    el,
    show(kind, text) {
      settle();
      render(kind, text);
      el.append(
        dismissButton(doc, 'runs-message-close', () => {
          el.hidden = true;
          el.replaceChildren();
        }),
      );
    },
    ask(text, choices) {
      settle();
      render('info', text);
      return new Promise((resolve) => {
        pending = resolve as (v: unknown) => void;
        // A question replaced by another message counts as the last (safest) choice.
        pendingDefault = choices[choices.length - 1].value;
        for (const c of choices) {
          const b = doc.createElement('button');
          b.type = 'button';
          b.textContent = c.label;
          b.addEventListener('click', () => {
            pending = null;
            el.hidden = true;
            el.replaceChildren();
            resolve(c.value);
          });
          el.append(b);
        }
      });
    },
    clear() {
      settle();
      el.hidden = true;
      el.replaceChildren();
    },
  };
}

export { errorText } from '../../core/util/error-text.ts';
