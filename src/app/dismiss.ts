/** The "×" button that closes a message, shared by the page's and the runs panel's messages. */
export function dismissButton(doc: Document, className: string, onDismiss: () => void): HTMLButtonElement {
  const close = doc.createElement('button');
  close.type = 'button';
  close.className = className;
  close.textContent = '×';
  close.title = 'Dismiss';
  close.setAttribute('aria-label', 'Dismiss message');
  close.addEventListener('click', onDismiss);
  return close;
}
