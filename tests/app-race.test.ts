/** The replay's race (src/app/replay/race.ts): which generations race, from what is typed. */
import { describe, expect, it } from 'vitest';
import { MAX_RACE_LANES, defaultRaceGenerations, parseRaceGenerations } from '../src/app/replay/race.ts';

describe('race generations', () => {
  it('none typed: the first, the last and two evenly between, without repeats', () => {
    expect(defaultRaceGenerations(41)).toEqual([0, 13, 27, 40]);
    expect(defaultRaceGenerations(3)).toEqual([0, 1, 2]);
    expect(defaultRaceGenerations(1)).toEqual([0]);
    expect(defaultRaceGenerations(0)).toEqual([]);
    expect(parseRaceGenerations('  ', 41)).toEqual([0, 13, 27, 40]);
  });

  it('typed: commas or spaces, "last", ascending, each once', () => {
    expect(parseRaceGenerations('20, 0 last', 41)).toEqual([0, 20, 40]);
    expect(parseRaceGenerations('5,5,last,LAST', 41)).toEqual([5, 40]);
  });

  it('refused with the reason: outside the run, not a number, one only, too many', () => {
    expect(parseRaceGenerations('0, 41', 41)).toBe('"41" is not a generation of this run (0 to 40, or "last")');
    expect(parseRaceGenerations('0, 1.5', 41)).toMatch(/"1.5" is not a generation/);
    expect(parseRaceGenerations('x', 41)).toMatch(/"x" is not a generation/);
    expect(parseRaceGenerations('3, 3', 41)).toBe('a race needs at least two generations');
    expect(parseRaceGenerations('0 1 2 3 4 5 6', 41)).toBe(`at most ${MAX_RACE_LANES} generations race at once`);
  });
});
