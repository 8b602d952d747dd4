/** Every config in examples/ stays valid as the config schema evolves. */
import { readdirSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { resolveRunConfig } from '../src/core/ga/config.ts';

const DIR = new URL('../examples/', import.meta.url);
const files = readdirSync(DIR).filter((f) => f.endsWith('.json'));

describe('example configs', () => {
  it('there is at least one', () => expect(files.length).toBeGreaterThan(0));
  for (const f of files) {
    it(`${f} resolves to a valid run config`, () => {
      const { task, ga } = JSON.parse(readFileSync(new URL(f, DIR), 'utf8')) as { task?: unknown; ga?: unknown };
      const config = resolveRunConfig({ task, ga });
      expect(config.task.fitness.terms.length).toBeGreaterThan(0);
    });
  }
});
