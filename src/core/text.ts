/**
 * Text from outside (a run file, a config file, Redis, the network) on its way to a terminal or
 * a page message: control characters escaped, so an ANSI sequence or a newline inside a key
 * name can neither clear the screen nor forge a line such as "match: bit-for-bit"; and cut to a
 * few hundred characters with a note of the full length, so a 200 MB field makes a short line.
 * Pure (no Node or DOM), so the CLI, the farm and the page share it.
 */

/** Characters of one untrusted field kept in a message. */
export const TEXT_LIMIT = 300;
/** Characters of one whole message line (many fields, each already bounded). */
export const LINE_LIMIT = 4000;

// C0 controls, DEL, C1 controls (0x9b is a one-byte CSI), the Unicode line and paragraph
// separators and the bidirectional overrides/isolates (which reorder what a person reads).
const UNSAFE = /[\u0000-\u001f\u007f-\u009f\u2028\u2029\u202a-\u202e\u2066-\u2069]/g;
const NAMED: Record<string, string> = { '\n': '\\n', '\r': '\\r', '\t': '\\t' };

/** `s` with every unsafe character written as an escape (\n, \t, \x1b, \u202e); nothing else changes. */
export function escapeControl(s: string): string {
  return s.replace(
    UNSAFE,
    (c) =>
      NAMED[c] ??
      (c.charCodeAt(0) < 0x100
        ? `\\x${c.charCodeAt(0).toString(16).padStart(2, '0')}`
        : `\\u${c.charCodeAt(0).toString(16).padStart(4, '0')}`),
  );
}

/**
 * One untrusted field for a message: escaped, then cut to `limit` characters with
 * "... (N characters)" naming the original length. Anything that is not a string is shown
 * through String() first.
 */
export function safeText(x: unknown, limit = TEXT_LIMIT): string {
  const s = typeof x === 'string' ? x : String(x);
  // Escape only what can be shown: a 200 MB string is cut before it is scanned.
  const head = escapeControl(s.length > limit ? s.slice(0, limit + 1) : s);
  if (head.length <= limit && s.length <= limit) return head;
  return `${cut(head, limit)}... (${s.length} characters)`;
}

/** JSON.stringify of a string (quotes, JSON escapes), bounded like safeText: for names quoted in messages. */
export function quoteText(s: string, limit = TEXT_LIMIT): string {
  if (s.length <= limit) return escapeControl(JSON.stringify(s));
  return `${escapeControl(JSON.stringify(cut(s, limit)))}... (${s.length} characters)`;
}

/**
 * A whole message line as it is printed: escaped (a line never contains a line break) and
 * bounded. The last guard at the output boundary; fields should be bounded where they are
 * interpolated, so that the note names the field's own length.
 */
export function safeLine(line: string, limit = LINE_LIMIT): string {
  return safeText(line, limit);
}

/** Every line of a multi-line message through safeLine, at most `maxLines` of them. */
export function safeLines(message: string, maxLines = 40): string[] {
  // Split only a bounded prefix: a message of millions of lines is not split in full.
  const text = message.length > maxLines * (LINE_LIMIT + 1) ? message.slice(0, maxLines * (LINE_LIMIT + 1)) : message;
  const lines = text.split('\n');
  const out = lines.slice(0, maxLines).map((l) => safeLine(l));
  if (lines.length > maxLines || text.length < message.length)
    out.push(`... (message cut: ${message.length} characters)`);
  return out;
}

/** `s` cut to at most `n` UTF-16 units without splitting a surrogate pair. */
function cut(s: string, n: number): string {
  if (s.length <= n) return s;
  const c = s.charCodeAt(n - 1);
  return s.slice(0, c >= 0xd800 && c <= 0xdbff ? n - 1 : n);
}
