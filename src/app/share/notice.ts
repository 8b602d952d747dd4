/**
 * What a link did (imported, opened from the library, refused), said at the top: of the replay
 * when one is open (right under its title, so it is the first thing read), of the page otherwise
 * (under the header, above the form). One line, kept until dismissed or replaced; a link to copy
 * is shown in a field that selects itself.
 */
import { dismissButton } from '../dismiss.ts';
import type { ReplayView } from '../replay/replay-view.ts';

export type NoticeKind = 'info' | 'success' | 'error';

export interface Notice {
  readonly el: HTMLElement;
  show(kind: NoticeKind, text: string, over?: ReplayView): void;
  /** `text`, then `url` in a read-only field (selected, so Ctrl+C copies it). */
  showLink(text: string, url: string, over?: ReplayView): void;
  hide(): void;
}

export function createNotice(doc: Document): Notice {
  const el = doc.createElement('div');
  el.className = 'link-notice';
  el.dataset.testid = 'link-notice';
  el.hidden = true;
  const place = (over?: ReplayView) => {
    const head = over && !over.el.hidden ? over.tools.parentElement : null;
    if (head) {
      if (el.previousElementSibling !== head) head.after(el);
    } else {
      const top = doc.querySelector('.topbar');
      if (top && el.previousElementSibling !== top) top.after(el);
      else if (!top && el.parentElement !== doc.body) doc.body.prepend(el);
    }
  };
  const render = (kind: NoticeKind, ...children: (Node | string)[]) => {
    el.dataset.kind = kind;
    el.setAttribute('role', kind === 'error' ? 'alert' : 'status');
    const text = doc.createElement('span');
    text.className = 'link-notice-text';
    text.append(...children);
    el.replaceChildren(
      text,
      dismissButton(doc, 'link-notice-close', () => (el.hidden = true)),
    );
    el.hidden = false;
  };
  return {
    el,
    show(kind, text, over) {
      place(over);
      render(kind, text);
    },
    showLink(text, url, over) {
      place(over);
      const field = doc.createElement('input');
      field.readOnly = true;
      field.value = url;
      field.className = 'link-notice-url';
      field.dataset.testid = 'share-link';
      field.setAttribute('aria-label', 'The link');
      field.addEventListener('focus', () => field.select());
      render('success', `${text} `, field);
      field.focus();
      field.select();
    },
    hide() {
      el.hidden = true;
    },
  };
}
