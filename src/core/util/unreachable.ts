/**
 * The end of an exhaustive switch over a union: the compiler refuses the call while any member
 * is left unhandled (a new ground kind, a new state), and at run time a value from outside the
 * union (an unchecked input) fails naming what it was.
 */
export function unreachable(value: never, what: string): never {
  throw new Error(`unexpected ${what}: ${JSON.stringify(value)}`);
}
