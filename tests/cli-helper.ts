/** Runs `node --import tsx src/cli/headless.ts ...` in a child process, as a user would (scripts/lib/processes.ts). */
export { cli, ROOT, runEntry, startCli, tempDir, type CliResult } from '../scripts/lib/processes.ts';

/** Flags of the tiny runs every CLI test uses. */
export const TINY = ['--population', '4', '--episode-seconds', '1', '--seed', '1234'];
