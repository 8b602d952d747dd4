/**
 * Reading a run file for the tools that judge or draw one (`npm run judge`, `npm run filmstrip`):
 * a missing file, a folder, a device or an oversized file is named as such, a file that does not
 * parse or whose log, best list or stats do not agree is refused (as `npm run headless -- --replay`
 * refuses it), each an ArgvError (exit 2) of one line.
 */
import { readFileSync, statSync } from 'node:fs';
import { parseRunFile, RunFileError, type RunFile } from '../../src/core/runfile/index.ts';
import { consistencyProblems } from '../../src/core/runfile/consistency.ts';
import { ArgvError } from '../../src/core/util/argv.ts';

/** The largest run file read (the page's limit): a device or a huge file is refused, not read. */
const MAX_FILE_BYTES = 50 * 1024 * 1024;

/** Reads and checks the run file: a missing file, a folder, a device or an oversized file named as such. */
export function loadRun(file: string, what = 'judge'): RunFile {
  let st;
  try {
    st = statSync(file);
  } catch (e) {
    const code = (e as NodeJS.ErrnoException).code;
    throw new ArgvError(
      `${file}: ${code === 'ENOENT' ? 'no such file' : `cannot read the file (${code ?? (e as Error).message})`}`,
    );
  }
  if (st.isDirectory()) throw new ArgvError(`${file}: is a folder, not a run file`);
  if (!st.isFile()) throw new ArgvError(`${file}: not a regular file (a device or a pipe), not a run file`);
  if (st.size > MAX_FILE_BYTES)
    throw new ArgvError(`${file}: ${(st.size / 1024 / 1024).toFixed(1)} MB, larger than a run file may be (50 MB)`);
  let text: string;
  try {
    text = readFileSync(file, 'utf8');
  } catch (e) {
    throw new ArgvError(`${file}: cannot read the file (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
  let run: RunFile;
  try {
    run = parseRunFile(text, file);
  } catch (e) {
    if (e instanceof RunFileError) throw new ArgvError(e.message);
    throw e;
  }
  if (run.generations.length === 0) throw new ArgvError(`${file}: the run has no completed generation to ${what} yet`);
  // What the log implies (elites, best list, stats, terms, status), as --replay checks it.
  const problems = consistencyProblems(run, { allowUnrebuilt: true });
  if (problems.length)
    throw new ArgvError(
      `${file}: refused, inconsistent: ${problems[0]}${problems.length > 1 ? ` (and ${problems.length - 1} more problem${problems.length > 2 ? 's' : ''})` : ''}`,
    );
  return run;
}
