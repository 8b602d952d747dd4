/**
 * The import-cycle check that `npm run typecheck` runs (scripts/import-graph.ts): it finds cycles
 * on hand-made graphs, counts type-only imports, and src/ has none.
 */
import { describe, expect, it } from 'vitest';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { findCycles, importsOf, srcGraph } from '../scripts/import-graph.ts';

describe('import graph', () => {
  it('reads value, type-only, re-export, side-effect and dynamic imports, relative ones only', () => {
    const text = [
      "import { a } from './a.ts';",
      "import type { B } from '../b.ts';",
      "export { c } from './c.ts';",
      "export type { D } from './d.ts';",
      "import './e.ts';",
      "const f = await import('./f.ts');",
      "import { z } from 'zod';",
    ].join('\n');
    expect(importsOf(text)).toEqual(['./a.ts', '../b.ts', './c.ts', './d.ts', './e.ts', './f.ts']);
  });

  it('finds a cycle, a self-loop and none in a chain', () => {
    expect(
      findCycles(
        new Map([
          ['a', ['b']],
          ['b', ['c']],
          ['c', ['a']],
        ]),
      ),
    ).toEqual([['a', 'b', 'c']]);
    expect(findCycles(new Map([['a', ['a']]]))).toEqual([['a']]);
    expect(
      findCycles(
        new Map([
          ['a', ['b']],
          ['b', ['c']],
          ['c', []],
        ]),
      ),
    ).toEqual([]);
  });

  it('src/ has no import cycle, type-only imports included', () => {
    const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
    const g = srcGraph(root);
    expect(g.size).toBeGreaterThan(50);
    expect(findCycles(g).map((c) => c.join(' -> '))).toEqual([]);
  });
});
