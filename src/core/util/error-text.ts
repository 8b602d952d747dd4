/** What an error says, for a message: an Error's message, anything else thrown as text. */
export function errorText(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}
