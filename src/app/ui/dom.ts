/**
 * The views' one element builder: `h(doc, 'button', { class: 'x', text: 'Go' }, child, ...)`.
 * `class` sets the class name, `text` the text content, every other key an attribute; an
 * undefined value is left out, so optional attributes can be passed as they are.
 */
export type Props = Partial<Record<string, string>>;

export function h<K extends keyof HTMLElementTagNameMap>(
  doc: Document,
  tag: K,
  props: Props = {},
  ...children: (Node | string)[]
): HTMLElementTagNameMap[K] {
  const el = doc.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (v === undefined) continue;
    if (k === 'class') el.className = v;
    else if (k === 'text') el.textContent = v;
    else el.setAttribute(k, v);
  }
  el.append(...children);
  return el;
}

/** A button of a tools row (the replay's): its label, its tooltip and the test id the specs find it by. */
export function toolButton(doc: Document, text: string, title: string, testid: string): HTMLButtonElement {
  return h(doc, 'button', { type: 'button', text, title, 'data-testid': testid });
}
