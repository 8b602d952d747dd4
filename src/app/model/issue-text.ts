/**
 * A schema's message as a person reads it next to a field: "Too small: expected number to be
 * >=2" says "must be at least 2". The validator's wording is for logs and run files (the CLI keeps
 * it, with the path); the page names the field already, so only the rule is said. A message of
 * the project's own (already plain) goes through unchanged.
 */
const RULES: readonly [RegExp, (m: RegExpMatchArray) => string][] = [
  [/^Too small: expected \w+ to be >=(.+)$/, (m) => `must be at least ${m[1]}`],
  [/^Too small: expected \w+ to be >(.+)$/, (m) => `must be more than ${m[1]}`],
  [/^Too big: expected \w+ to be <=(.+)$/, (m) => `must be at most ${m[1]}`],
  [/^Too big: expected \w+ to be <(.+)$/, (m) => `must be less than ${m[1]}`],
  [/^Too small: expected \w+ to have >=(\d+) (\w+)$/, (m) => `needs at least ${m[1]} ${m[2]}`],
  [/^Too small: expected \w+ to have >(\d+) (\w+)$/, (m) => `needs more than ${m[1]} ${m[2]}`],
  [/^Too big: expected \w+ to have <=(\d+) (\w+)$/, (m) => `takes at most ${m[1]} ${m[2]}`],
  [/^Too big: expected \w+ to have <(\d+) (\w+)$/, (m) => `takes fewer than ${m[1]} ${m[2]}`],
  [/^Invalid input: expected int, received \w+$/, () => 'must be a whole number'],
  [/^Invalid input: expected number, received \w+$/, () => 'must be a number'],
  [/^Invalid input: expected (\w+), received undefined$/, () => 'required'],
  [/^Invalid option: expected one of (.+)$/, (m) => `must be one of ${m[1].replace(/"/g, '').split('|').join(', ')}`],
  [/^Invalid number: must be a multiple of (.+)$/, (m) => `must be a multiple of ${m[1]}`],
];

export function humanIssue(message: string): string {
  for (const [re, say] of RULES) {
    const m = message.match(re);
    if (m) return say(m);
  }
  return message;
}
