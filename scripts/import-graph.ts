/**
 * The import graph of src/ (type-only imports included, as madge counts them) and its cycles.
 * `npm run typecheck` runs it (`tsx scripts/import-graph.ts`) and fails on any cycle; the unit
 * suite checks the same function on a hand-made graph so the detector itself can fail.
 */
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

/** Every relative module specifier of a source text: import/export ... from, import(), side-effect imports. */
export function importsOf(text: string): string[] {
  const out: string[] = [];
  const re =
    /(?:^|[\s;])(?:import|export)\s+(?:type\s+)?(?:[\w*{}\s,$]+?\s+from\s+)?['"](\.{1,2}\/[^'"]+)['"]|import\(\s*['"](\.{1,2}\/[^'"]+)['"]\s*\)/gm;
  for (const m of text.matchAll(re)) out.push(m[1] ?? m[2]);
  return out;
}

/** Elementary cycles found by depth-first search, each as the list of nodes from its first to its last (one per back edge). */
export function findCycles(graph: ReadonlyMap<string, readonly string[]>): string[][] {
  const cycles: string[][] = [];
  const state = new Map<string, 1 | 2>();
  const stack: string[] = [];
  const visit = (n: string): void => {
    state.set(n, 1);
    stack.push(n);
    for (const m of graph.get(n) ?? []) {
      const s = state.get(m);
      if (s === 1) cycles.push(stack.slice(stack.indexOf(m)));
      else if (s === undefined) visit(m);
    }
    stack.pop();
    state.set(n, 2);
  };
  for (const n of [...graph.keys()].sort()) if (!state.has(n)) visit(n);
  return cycles;
}

function sources(dir: string): string[] {
  return readdirSync(dir).flatMap((name) => {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) return sources(p);
    return /\.(ts|mts)$/.test(name) && !name.endsWith('.d.ts') ? [p] : [];
  });
}

export function srcGraph(root: string): Map<string, string[]> {
  const g = new Map<string, string[]>();
  for (const f of sources(join(root, 'src'))) {
    const deps = importsOf(readFileSync(f, 'utf8'))
      .map((s) => relative(root, resolve(dirname(f), s)))
      .filter((d) => /\.(ts|mts)$/.test(d));
    g.set(relative(root, f), deps);
  }
  return g;
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
  const cycles = findCycles(srcGraph(root));
  for (const c of cycles) console.error(`import cycle: ${[...c, c[0]].join(' -> ')}`);
  if (cycles.length > 0) {
    console.error(`${cycles.length} import cycle(s) in src/ (type-only imports count too)`);
    process.exit(1);
  }
  console.log('no import cycles in src/');
}
