/**
 * A full-window overlay that behaves as a modal dialog for the keyboard and for assistive
 * technology: opening it moves the focus into it, the page behind it becomes `inert` (not
 * focusable, not clickable, hidden from screen readers), Tab and Shift+Tab wrap inside it, and
 * closing it gives the focus back to what opened it.
 *
 * Other overlays (`.replay-overlay`, e.g. play mode opened from the replay) are left alone: they
 * stack above this one and manage their own focus, so the wrap only acts on focus inside `el`.
 */

const TABBABLE = 'a[href], button, input, select, textarea, [tabindex]';

export interface ModalFocus {
  opened(): void;
  closed(): void;
}

/** The elements Tab reaches inside `root`, in document order (tabindex > 0 is not used on this page). */
function tabbables(root: HTMLElement): HTMLElement[] {
  return Array.from(root.querySelectorAll<HTMLElement>(TABBABLE)).filter(
    (e) =>
      e.tabIndex >= 0 &&
      !(e as HTMLButtonElement).disabled &&
      !e.closest('[hidden], [inert]') &&
      e.getClientRects().length > 0,
  );
}

export function modalFocus(el: HTMLElement): ModalFocus {
  const doc = el.ownerDocument;
  /** The parts of the page this overlay made inert (and only those are given back). */
  let madeInert: HTMLElement[] = [];
  /** What had the focus when the overlay opened, and how to find it again if it was re-rendered. */
  let opener: HTMLElement | null = null;
  let openerKey: { runId: string; text: string } | null = null;
  let open = false;

  // The dialog itself takes the focus (not its first button: Space and the arrow keys then act
  // on the replay, as its keyboard help says); programmatic focus only, no ring around the window.
  if (!el.hasAttribute('tabindex')) el.tabIndex = -1;
  el.setAttribute('aria-modal', 'true');

  el.addEventListener('keydown', (e) => {
    if (!open || e.key !== 'Tab' || e.altKey || e.ctrlKey || e.metaKey) return;
    const list = tabbables(el);
    if (list.length === 0) {
      e.preventDefault();
      el.focus();
      return;
    }
    const first = list[0],
      last = list[list.length - 1];
    const at = doc.activeElement;
    if (e.shiftKey && (at === first || at === el)) {
      e.preventDefault();
      last.focus();
    } else if (!e.shiftKey && at === last) {
      e.preventDefault();
      first.focus();
    }
  });

  return {
    opened() {
      if (open) return;
      open = true;
      const a = doc.activeElement;
      opener = a instanceof HTMLElement && a !== doc.body && !el.contains(a) ? a : null;
      const card = opener?.closest<HTMLElement>('[data-run-id]');
      openerKey = card && opener ? { runId: card.dataset.runId!, text: opener.textContent ?? '' } : null;
      madeInert = Array.from(doc.body.children).filter(
        (c): c is HTMLElement =>
          c instanceof HTMLElement &&
          c !== el &&
          !c.classList.contains('replay-overlay') &&
          c.tagName !== 'SCRIPT' &&
          !c.inert,
      );
      for (const c of madeInert) c.inert = true;
      el.focus({ preventScroll: true });
    },
    closed() {
      if (!open) return;
      open = false;
      for (const c of madeInert) c.inert = false;
      madeInert = [];
      let back = opener;
      // A run card is re-rendered whenever the list refreshes: its button then is a new element.
      if (back && !back.isConnected && openerKey) {
        const card = Array.from(doc.querySelectorAll<HTMLElement>('[data-run-id]')).find(
          (c) => c.dataset.runId === openerKey!.runId,
        );
        back = card
          ? (Array.from(card.querySelectorAll<HTMLElement>('button')).find((b) => b.textContent === openerKey!.text) ??
            null)
          : null;
      }
      opener = null;
      openerKey = null;
      if (back?.isConnected) back.focus({ preventScroll: true });
    },
  };
}
