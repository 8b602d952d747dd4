/**
 * The page's entry (src/app/main.ts) and mountPage (src/app/mount-page.ts) run top to bottom once. A handler that names a top-level
 * `const`/`let` declared further down works only as long as nothing calls it before that line
 * runs (a temporal-dead-zone error otherwise), so the file declares everything before the code
 * that uses it. Checked with the TypeScript checker (real scopes, shadowing respected).
 */
import { fileURLToPath } from 'node:url';
import ts from 'typescript';
import { describe, expect, it } from 'vitest';

/** Every use of a top-level const/let/class of `file` (or of the body of its function `fn`) that comes before its declaration. */
export function usesBeforeDeclaration(file: string, fn?: string): string[] {
  const program = ts.createProgram([file], {
    noResolve: true,
    noLib: true,
    allowImportingTsExtensions: true,
    noEmit: true,
  });
  const checker = program.getTypeChecker();
  const source = program.getSourceFile(file)!;
  const declaredAt = new Map<ts.Symbol, { name: string; pos: number }>();
  const body =
    fn === undefined
      ? source.statements
      : source.statements.find(
          (st): st is ts.FunctionDeclaration => ts.isFunctionDeclaration(st) && st.name?.text === fn,
        )?.body?.statements;
  if (!body) throw new Error(`${file}: no function ${fn}`);
  for (const st of body) {
    const names: ts.Identifier[] = [];
    if (ts.isVariableStatement(st) && st.declarationList.flags & (ts.NodeFlags.Const | ts.NodeFlags.Let)) {
      for (const d of st.declarationList.declarations) if (ts.isIdentifier(d.name)) names.push(d.name);
    } else if (ts.isClassDeclaration(st) && st.name) names.push(st.name);
    for (const n of names) {
      const sym = checker.getSymbolAtLocation(n);
      if (sym) declaredAt.set(sym, { name: n.text, pos: n.getStart(source) });
    }
  }
  const found: string[] = [];
  const visit = (node: ts.Node) => {
    if (ts.isIdentifier(node)) {
      const sym = checker.getSymbolAtLocation(node);
      const d = sym && declaredAt.get(sym);
      const at = node.getStart(source);
      if (d && at < d.pos) {
        const { line } = source.getLineAndCharacterOfPosition(at);
        found.push(
          `${d.name} used on line ${line + 1} before its declaration on line ${source.getLineAndCharacterOfPosition(d.pos).line + 1}`,
        );
      }
    }
    ts.forEachChild(node, visit);
  };
  visit(source);
  return found;
}

describe('src/app/main.ts', () => {
  it('uses no top-level const, let or class before its declaration', () => {
    expect(usesBeforeDeclaration(fileURLToPath(new URL('../src/app/main.ts', import.meta.url)))).toEqual([]);
  });
  it('mountPage builds its parts in order: no const, let or class of its body used before its declaration', () => {
    const file = fileURLToPath(new URL('../src/app/mount-page.ts', import.meta.url));
    expect(usesBeforeDeclaration(file)).toEqual([]);
    expect(usesBeforeDeclaration(file, 'mountPage')).toEqual([]);
  });
});
